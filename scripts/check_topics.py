#!/usr/bin/env python3
"""Checks ARCHITECTURE.md's "names once" rule: topic and service names are spelled only in
`snn_msgs::topics` (msgs/src/topics.rs).

The names are read from that file (every `Topic::new("…")` and `ServiceName::new("…")`).
Every other tracked Rust source that is not a test (a folder of its path named `tests`, a
file `tests.rs` or `*_tests.rs`, or the lines after a `#[cfg(test)]`) is searched for a
string literal equal to one of them, with or without a leading `/`. Comments are skipped. A
literal that is the same word but not a topic (a TF frame id such as `"odom"` or `"ps0"`)
says so on its line or the line above with `// names-once: <why>`.

Prints one line per literal found and a summary; exits 1 if there is one.
Usage: scripts/check_topics.py [--self-test]  (from anywhere in the repository)
"""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOPICS = "msgs/src/topics.rs"
DECLARED = re.compile(r'(?:Topic|ServiceName)::new\(\s*"([^"]+)"')
LITERAL = re.compile(r'"/?([A-Za-z0-9_/]+)"')
ALLOW = "// names-once:"


def is_test(path):
    parts = Path(path).parts
    name = parts[-1]
    return "tests" in parts[:-1] or name == "tests.rs" or name.endswith("_tests.rs")


def code_part(line):
    """The line without a trailing `//` comment (string contents kept)."""
    in_string = False
    i = 0
    while i < len(line):
        c = line[i]
        if c == "\\" and in_string:
            i += 2
            continue
        if c == '"':
            in_string = not in_string
        elif not in_string and line.startswith("//", i):
            return line[:i]
        i += 1
    return line


def offences(text, names):
    """(line number, line) of each literal of `names` in the non-test code of `text`."""
    found = []
    previous = ""
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if stripped.startswith("#[cfg(test)]"):
            break
        if not stripped.startswith("//") and ALLOW not in line and ALLOW not in previous:
            for m in LITERAL.finditer(code_part(line)):
                if m.group(1) in names:
                    found.append((number, stripped))
                    break
        previous = line
    return found


def self_test():
    names = {"cmd_vel", "odom"}
    text = "\n".join([
        'let a = "cmd_vel";',  # 1: found
        '// "cmd_vel" in a comment',
        'let b = "/odom"; // absolute',  # 3: found
        'let c = "odom"; // names-once: the TF frame, not the topic',
        "// names-once: frame ids",
        'const F: &str = "odom";',
        'let d = "cmd_velocity";',
        'log("x"); // "odom"',
        "#[cfg(test)]",
        'let e = "cmd_vel";',
    ])
    got = [n for n, _ in offences(text, names)]
    assert got == [1, 3], got
    print("topics self-test: ok")
    return 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    names = set(DECLARED.findall((ROOT / TOPICS).read_text(encoding="utf-8")))
    if not names:
        print(f"{TOPICS}: no Topic::new or ServiceName::new found")
        return 1
    files = subprocess.run(
        ["git", "ls-files", "*.rs"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    checked, found = 0, []
    for f in files:
        if f == TOPICS or is_test(f):
            continue
        checked += 1
        for number, line in offences((ROOT / f).read_text(encoding="utf-8"), names):
            found.append(f"{f}:{number}: {line}")
    for line in found:
        print(f"{line}  (a topic or service name: use snn_msgs::topics)")
    print(f"topics: {len(names)} names, {checked} source files checked, {len(found)} literals")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())

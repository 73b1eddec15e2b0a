#!/usr/bin/env python3
"""Checks the repository's relative Markdown links, and the docs/model-notes names the code cites.

1. Every relative link `[text](target)` in docs/**/*.md, README.md, ARCHITECTURE.md,
   bags/README.md, results/*.md and scripts/**/README.md must name an existing file or folder;
   a `#anchor` must be a heading of the target (GitHub's slugs: lower case, punctuation
   dropped, spaces to hyphens, repeats numbered -1, -2, ...). Links in code blocks and inline
   code are not links and are skipped, as are absolute URLs.
2. Every `docs/model-notes/<name>.md` written anywhere in the tracked text files (code
   comments, generator strings, scripts) must exist.

Prints one line per problem and a summary; exits 1 if there is a problem.
Usage: scripts/check_links.py  (from anywhere in the repository)
"""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LINK = re.compile(r"(?<!\!)\[(?:[^\[\]]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
NOTE_NAME = re.compile(r"docs/model-notes/([A-Za-z0-9_.-]+\.md)")


def markdown_files():
    files = [ROOT / "README.md", ROOT / "ARCHITECTURE.md", ROOT / "bags" / "README.md"]
    files += sorted((ROOT / "docs").rglob("*.md"))
    files += sorted((ROOT / "results").glob("*.md"))
    files += sorted((ROOT / "scripts").rglob("README.md"))
    return [f for f in files if f.is_file()]


def strip_code(text):
    """The text with fenced code blocks blanked (line numbers kept) and inline code removed."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.lstrip().startswith(("```", "~~~")):
            fenced = not fenced
            out.append("")
            continue
        out.append("" if fenced else re.sub(r"`[^`]*`", "", line))
    return out


def slug(heading):
    text = re.sub(r"`([^`]*)`", r"\1", heading)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link's text only
    text = re.sub(r"[*_]{1,3}([^*_]+)[*_]{1,3}", r"\1", text)
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        seen, found = {}, set()
        for line in strip_code(path.read_text(encoding="utf-8")):
            m = HEADING.match(line)
            if not m:
                continue
            s = slug(m.group(2))
            n = seen.get(s, 0)
            seen[s] = n + 1
            found.add(s if n == 0 else f"{s}-{n}")
        cache[path] = found
    return cache[path]


def check_links():
    problems, count = [], 0
    for md in markdown_files():
        lines = strip_code(md.read_text(encoding="utf-8"))
        for number, line in enumerate(lines, 1):
            for m in list(LINK.finditer(line)) + list(IMAGE.finditer(line)):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                    continue
                count += 1
                where = f"{md.relative_to(ROOT)}:{number}"
                file_part, _, anchor = target.partition("#")
                dest = (md.parent / file_part).resolve() if file_part else md
                if not dest.exists():
                    problems.append(f"{where}: {target}: no such file")
                    continue
                if anchor:
                    if dest.is_dir() or dest.suffix != ".md":
                        problems.append(f"{where}: {target}: anchor on a non-Markdown target")
                    elif anchor not in anchors(dest):
                        problems.append(f"{where}: {target}: no heading #{anchor} in {dest.relative_to(ROOT)}")
    return problems, count


def check_note_names():
    tracked = subprocess.run(
        ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True
    ).stdout.decode().split("\0")
    problems, count = [], 0
    notes = ROOT / "docs" / "model-notes"
    for rel in tracked:
        path = ROOT / rel
        if not rel or not path.is_file() or path.stat().st_size > 2_000_000:
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except (UnicodeDecodeError, OSError):
            continue
        for number, line in enumerate(text.split("\n"), 1):
            for m in NOTE_NAME.finditer(line):
                count += 1
                if not (notes / m.group(1)).is_file():
                    problems.append(f"{rel}:{number}: docs/model-notes/{m.group(1)}: no such note")
    return problems, count


def main():
    link_problems, links = check_links()
    name_problems, names = check_note_names()
    for p in link_problems + name_problems:
        print(p)
    print(
        f"{links} relative links in {len(markdown_files())} Markdown files, "
        f"{names} docs/model-notes names in tracked files: "
        f"{len(link_problems) + len(name_problems)} problems"
    )
    return 1 if link_problems or name_problems else 0


if __name__ == "__main__":
    sys.exit(main())

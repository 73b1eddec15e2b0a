#!/usr/bin/env python3
"""Checks ARCHITECTURE.md's size rule: no Rust source file over 500 lines apart from tests.

A file is a test when a folder of its path is named `tests` (integration tests, and unit
tests kept in `<module>/tests/`) or its name is `tests.rs` or ends in `_tests.rs` (unit tests
kept beside their module). Every other tracked `.rs` file (libraries, binaries, benches,
examples) must have at most LIMIT lines; a module that grows past it is split into child
modules (as `snn_controller_node/network/src/network/step.rs` keeps its plasticity rules in
`step/plasticity.rs`).

Prints one line per file over the limit and a summary; exits 1 if there is one.
Usage: scripts/check_sizes.py  (from anywhere in the repository)
"""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LIMIT = 500


def is_test(path):
    parts = Path(path).parts
    name = parts[-1]
    return "tests" in parts[:-1] or name == "tests.rs" or name.endswith("_tests.rs")


def main():
    files = subprocess.run(
        ["git", "ls-files", "*.rs"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    checked, over = 0, []
    for f in files:
        if is_test(f):
            continue
        checked += 1
        with open(ROOT / f, encoding="utf-8") as text:
            lines = sum(1 for _ in text)
        if lines > LIMIT:
            over.append((f, lines))
    for f, lines in over:
        print(f"{f}: {lines} lines (over {LIMIT}; split it into child modules)")
    print(f"sizes: {checked} source files checked, {len(over)} over {LIMIT} lines")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())

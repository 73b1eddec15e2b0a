#!/usr/bin/env python3
"""Checks that no two source files of a crate use each other, directly or round a loop.

Each `.rs` file under a crate's `src/` is a module (`a/b.rs` and `a/b/mod.rs` are `a::b`;
`lib.rs` and `main.rs` the crate root). File A uses file B when A's code (comments and its
inline `#[cfg(test)] mod tests` left out) names a path `crate::…` or `super::…` that resolves
into B. A module and the modules it contains may use each other (a parent re-exports, a child
takes its parent's types), so edges between a module and its ancestors do not count; every
other loop is a circle (ARCHITECTURE.md: "no circle between files"). Files named `tests.rs`
and the binaries under `src/bin/` are left out.

Prints one line per circle and a summary; exits 1 if there is one.
Usage: scripts/check_circles.py  (from anywhere in the repository)
"""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PATH = re.compile(r"\b(crate|super(?:::super)*)((?:::[a-z_][a-z0-9_]*)+)")
TESTS = re.compile(r"#\[cfg\(test\)\]\s*mod tests \{")


def module_of(src, file):
    parts = list(file.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("mod", "lib", "main"):
        parts = parts[:-1]
    return tuple(parts)


def code_of(file):
    text = TESTS.split(file.read_text(encoding="utf-8"))[0]
    return "\n".join(line.split("//")[0] for line in text.splitlines())


def uses(src, files):
    """module -> the file modules its code names."""
    def resolve(path):
        for k in range(len(path), -1, -1):
            if tuple(path[:k]) in files:
                return tuple(path[:k])
        return None

    edges = {}
    for module, file in files.items():
        found = set()
        for m in PATH.finditer(code_of(file)):
            head, rest = m.group(1), m.group(2).split("::")[1:]
            if head == "crate":
                base = []
            else:
                base = list(module[: max(len(module) - head.count("super"), 0)])
            target = resolve(base + rest)
            if target is not None and target != module:
                found.add(target)
        edges[module] = found
    return edges


def related(a, b):
    return a[: len(b)] == b or b[: len(a)] == a


def circles(edges):
    """Loops of the graph without module-ancestor edges, each reported once."""
    graph = {a: {b for b in bs if not related(a, b)} for a, bs in edges.items()}
    found, state = [], {}

    def visit(node, stack):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                found.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, stack)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    return found


def main():
    problems, crates = 0, 0
    # every crate of the workspace: top-level folders and the pure models inside the node
    # folders (snn_controller_node/network/, arena_sim_node/arena/)
    for manifest in sorted([*ROOT.glob("*/Cargo.toml"), *ROOT.glob("*/*/Cargo.toml")]):
        src = manifest.parent / "src"
        if not src.is_dir():
            continue
        crates += 1
        files = {
            module_of(src, f): f
            for f in sorted(src.rglob("*.rs"))
            if f.name != "tests.rs" and "bin" not in f.relative_to(src).parts[:-1]
        }
        for loop in circles(uses(src, files)):
            problems += 1
            names = " -> ".join("/".join(m) or "(root)" for m in loop)
            print(f"{manifest.parent.relative_to(ROOT)}: circle {names}")
    print(f"check_circles: {crates} crates, {problems} circle(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

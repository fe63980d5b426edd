#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Checks the layer rules of the source tree and reports long functions.

Rules (DESIGN.md, Layout): lib/ includes nothing from stream/, tools/ or eval/; stream/ nothing from
tools/ or eval/; the folders of lib/include/motif/ include each other without a cycle. Exit 1 when
a rule is broken. Functions longer than --max-lines (80) in lib/ and stream/ are listed (a report:
the restructure of the long ones is open work), and --strict makes them an error too.
"""
import argparse
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def sources(folder):
    for base, _, files in os.walk(os.path.join(ROOT, folder)):
        for f in files:
            if f.endswith((".h", ".cc")):
                yield os.path.join(base, f)


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = INCLUDE.match(line)
            if m:
                yield m.group(1)


def layer_errors():
    errors = []
    forbidden = {"lib": ("motif/stream/", "motif/eval/", "motif/cli/"), "stream": ("motif/eval/",)}
    for layer, bad in forbidden.items():
        for path in sources(layer):
            for inc in includes(path):
                if inc.startswith(bad) or inc.startswith(("tools/", "../tools")):
                    errors.append(f"{os.path.relpath(path, ROOT)}: includes {inc} (a higher layer)")
    # Folder graph of lib's public headers and sources.
    graph = {}
    for path in sources("lib"):
        rel = os.path.relpath(path, ROOT)
        m = re.match(r"lib/include/motif/([^/]+)/", rel)
        if not m:
            continue
        src = m.group(1)
        for inc in includes(path):
            n = re.match(r"motif/([^/]+)/", inc)
            if n and n.group(1) != src:
                graph.setdefault(src, set()).add(n.group(1))
    state = {}

    def visit(node, stack):
        state[node] = 1
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == 1:
                errors.append("include cycle between lib folders: " + " -> ".join(stack + [node, nxt]))
            elif nxt not in state:
                visit(nxt, stack + [node])
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    return errors


FUNC_START = re.compile(r"^[A-Za-z_].*\)\s*(const\s*)?(noexcept\s*)?(override\s*)?\{\s*$")


def long_functions(folder, limit):
    out = []
    for path in sources(folder):
        if not path.endswith(".cc"):
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
        i = 0
        while i < len(lines):
            line = lines[i]
            if FUNC_START.match(line) and not line.startswith(("namespace", "struct", "class", "enum")):
                depth, j = 0, i
                while j < len(lines):
                    depth += lines[j].count("{") - lines[j].count("}")
                    if depth <= 0 and j > i:
                        break
                    j += 1
                n = j - i + 1
                if n > limit:
                    name = line.strip()[:90]
                    out.append((n, f"{os.path.relpath(path, ROOT)}:{i + 1}: {n} lines: {name}"))
                i = j + 1
            else:
                i += 1
    return sorted(out, reverse=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--max-lines", type=int, default=80)
    ap.add_argument("--strict", action="store_true", help="long functions are errors too")
    args = ap.parse_args()
    errors = layer_errors()
    for e in errors:
        print("error: " + e)
    longs = long_functions("lib", args.max_lines) + long_functions("stream", args.max_lines)
    for _, text in sorted(longs, reverse=True):
        print(("error: " if args.strict else "long: ") + text)
    print(f"check-layers: {len(errors)} layer error(s), {len(longs)} function(s) over {args.max_lines} lines")
    return 1 if errors or (args.strict and longs) else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The code's structure against docs/architecture.md's module map.

Three checks over every C++ file under modules/ and apps/:
- a module includes only its own headers and those of the modules it links, as the
  table of docs/architecture.md section 1 says (its "links (public)" column, taken
  transitively): no module includes one above it in the map, and no module includes
  an application;
- the files' includes have no cycle (a header that includes, through others, itself);
- no source (C++, Python, JavaScript; tests and benchmarks too) cites an issue number: a
  test says what behaviour it pins, not where it was asked for.

Usage: check_structure.py SOURCE_DIR, or --self-test (a made-up tree with one upward
include and one cycle, both of which must be found). Exit 0 when the tree is sound,
1 with one line per problem otherwise.
"""
import os
import re
import sys
import tempfile

ISSUE = re.compile(r"(?<!its )\bissues? #?[0-9]+", re.I)  # not "yaml-cpp's: its issue #1040"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
ROW = re.compile(r'^\|\s*`([a-z_]+)`\s*\|[^|]*\|\s*([^|]*)\|')


def module_map(architecture):
    """{module: set of modules it links directly}, from the table of section 1."""
    links = {}
    in_table = False
    with open(architecture, encoding="utf-8") as f:
        for line in f:
            if line.startswith("| module |"):
                in_table = True
                continue
            if in_table and not line.startswith("|"):
                break
            m = ROW.match(line) if in_table else None
            if m:
                names = re.findall(r"\b([a-z_]+)\b", m.group(2))
                links[m.group(1)] = set(names)
    for name in links:  # third-party names (Eigen, yaml-cpp) are not modules
        links[name] &= set(links)
    return links


def closure(links):
    out = {}
    for name in links:
        seen, pending = set(), list(links[name])
        while pending:
            n = pending.pop()
            if n not in seen:
                seen.add(n)
                pending.extend(links.get(n, ()))
        out[name] = seen
    return out


def sources(root):
    for top in ("modules", "apps"):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames[:] = [d for d in dirnames if d not in ("node_modules", "web")]
            for f in filenames:
                if f.endswith((".h", ".cc", ".inc")):
                    yield os.path.join(dirpath, f)


def owner(root, path):
    """('module', name) or ('app', name) of a file."""
    rel = os.path.relpath(path, root).split(os.sep)
    return ("module" if rel[0] == "modules" else "app", rel[1])


def resolve(root, path, inc):
    """The file an include names, when it is one of ours."""
    m = re.match(r"rtlplan/([a-z_]+)/", inc)
    if m:
        for top in ("modules", "apps"):
            cand = os.path.join(root, top, m.group(1), "include", inc)
            if os.path.exists(cand):
                return cand
        return None
    here = os.path.join(os.path.dirname(path), inc)
    return os.path.normpath(here) if os.path.exists(here) else None


def check(root):
    root = os.path.abspath(root)  # the graph's keys and the resolved includes alike
    problems = []
    arch = os.path.join(root, "docs", "architecture.md")
    links = module_map(arch)
    if len(links) < 3:
        return ["docs/architecture.md: the module table of section 1 was not found"]
    allowed = closure(links)
    graph = {}
    for path in sorted(sources(root)):
        kind, name = owner(root, path)
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        rel = os.path.relpath(path, root)
        if kind == "module" and name not in links:
            problems.append(f"{rel}: module '{name}' is not in docs/architecture.md's table")
        edges = []
        for m in INCLUDE.finditer(text):
            inc = m.group(1)
            line = text.count("\n", 0, m.start()) + 1
            target = resolve(root, path, inc)
            if target is None:
                continue  # generated (idlc) or a test helper outside these trees
            edges.append(target)
            tkind, tname = owner(root, target)
            if kind != "module" or tname == name:
                continue
            if tkind == "app":
                problems.append(f"{rel}:{line}: module '{name}' includes the application "
                                f"'{tname}' ({inc})")
            elif tname not in allowed.get(name, ()):
                problems.append(f"{rel}:{line}: module '{name}' includes '{tname}' ({inc}), "
                                f"which it does not link in docs/architecture.md's map")
        graph[path] = edges
    for top in ("modules", "apps", "python", "tests", "benchmarks", "fuzz", "examples",
                "scripts"):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames[:] = [d for d in dirnames if d not in ("node_modules", "dist")]
            for f in filenames:
                if not (f.endswith((".h", ".cc", ".inc", ".py", ".js", ".mjs", ".pyi", ".cmake",
                                    ".yaml", ".cmd", ".sh")) or f == "CMakeLists.txt"):
                    continue
                p = os.path.join(dirpath, f)
                if os.path.abspath(p) == os.path.abspath(__file__):
                    continue
                with open(p, encoding="utf-8", errors="replace") as fh:
                    for n, line in enumerate(fh, 1):
                        if ISSUE.search(line):
                            problems.append(f"{os.path.relpath(p, root)}:{n}: cites an issue "
                                            "number; say what the code or test pins instead")
    # Cycles: an iterative depth-first search, each cycle reported once.
    state, reported = {}, set()
    for start in graph:
        if state.get(start):
            continue
        stack = [(start, iter(graph.get(start, ())))]
        state[start] = 1
        path = [start]
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                state[node] = 2
                stack.pop()
                path.pop()
                continue
            s = state.get(nxt, 0)
            if s == 1:
                cyc = path[path.index(nxt):] + [nxt]
                key = frozenset(cyc)
                if key not in reported:
                    reported.add(key)
                    problems.append("include cycle: " +
                                    " -> ".join(os.path.relpath(c, root) for c in cyc))
            elif s == 0:
                state[nxt] = 1
                path.append(nxt)
                stack.append((nxt, iter(graph.get(nxt, ()))))
    return problems


def self_test():
    """A tree with one upward include and one cycle: both must be found, and nothing else."""
    with tempfile.TemporaryDirectory() as root:
        def write(rel, text):
            p = os.path.join(root, rel)
            os.makedirs(os.path.dirname(p), exist_ok=True)
            with open(p, "w", encoding="utf-8") as f:
                f.write(text)
        write("docs/architecture.md",
              "| module | responsibility | links (public) | private |\n|---|---|---|---|\n"
              "| `core` | x | Eigen | — |\n| `low` | x | core | — |\n| `high` | x | low, core | — |\n")
        write("modules/core/include/rtlplan/core/a.h", "#pragma once\n")
        write("modules/low/include/rtlplan/low/b.h", '#include "rtlplan/high/c.h"\n')
        write("modules/high/include/rtlplan/high/c.h", '#include "rtlplan/low/b.h"\n')
        write("modules/high/src/d.cc", '#include "rtlplan/core/a.h"\n#include "e.h"\n')
        write("modules/high/src/e.h", '#include "rtlplan/low/b.h"\n#include "f.h"\n')
        write("modules/high/src/f.h", '#include "e.h"\n')
        write("modules/high/test/t.cc", "// The behaviour of issue 12.\n")
        here = os.getcwd()
        os.chdir(root)
        try:
            found = check(".")
        finally:
            os.chdir(here)
        upward = [p for p in found if "module 'low' includes 'high'" in p]
        cycles = [p for p in found if p.startswith("include cycle")]
        cited = [p for p in found if "cites an issue number" in p]
        ok = len(upward) == 1 and len(cycles) == 2 and len(cited) == 1 and len(found) == 4
        print("\n".join(found))
        return ok


def main():
    if sys.argv[1:] == ["--self-test"]:
        ok = self_test()
        print("self-test: " + ("the four problems found" if ok else "FAILED"))
        return 0 if ok else 1
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    problems = check(sys.argv[1])
    for p in problems:
        print(p)
    print(f"{len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

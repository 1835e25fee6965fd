#!/usr/bin/env python3
"""Report import cycles between the source files (modules) of Rust crates.

Usage: module_cycles.py [--strict] [CRATE_DIR ...]   (default: every crate under crates/)

For each `.rs` file under CRATE_DIR/src it finds every path that starts with `crate::`,
`super::`, `self::` or the name of a child module (in `use` trees, braces expanded, and inline in
code), resolves it to the file that defines the named module, follows `pub use` re-exports to
the file that defines the item, and records an edge "this file uses that file". Code in inline
modules (`mod tests { use super::*; }`) counts for its file. A cycle is a strongly connected
component of two or more files; each is printed with the edges that close it. Comments and
string literals are ignored. Exit status: 1 if any cycle remains, else 0.

By default a parent module's use of its own descendants (`mod.rs` re-exporting or calling
`child::x`) is the module tree, not an import, and is not counted: a cycle is then a circle among
sibling or unrelated files (such as `a.rs` -> `b.rs` -> `a.rs`, or a child that reaches back to
its parent through another file). `--strict` counts those edges too, so that every child that
uses an item defined in its parent's `mod.rs` closes a parent<->child circle.
"""
import os
import re
import sys

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"


def strip(src):
    """Source with comments, string and char literals blanked (newlines kept)."""
    out, i, n = [], 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            j = n if j < 0 else j
            i = j
        elif src.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if src.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif src.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append("\n" * src.count("\n", i, j))
            i = j
        elif c == "r" and re.match(r'r#*"', src[i:i + 8]) and (i == 0 or not src[i - 1].isalnum()):
            m = re.match(r'r(#*)"', src[i:])
            end = src.find('"' + m.group(1), i + len(m.group(0)))
            end = n if end < 0 else end + 1 + len(m.group(1))
            out.append('""' + "\n" * src.count("\n", i, end))
            i = end
        elif c == '"':
            j = i + 1
            while j < n and src[j] != '"':
                j += 2 if src[j] == "\\" else 1
            out.append('""' + "\n" * src.count("\n", i, j))
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'])'", src[i:i + 4]) or src.startswith("'\\u{", i):
            j = src.find("'", i + 2)
            out.append("' '")
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def expand_use(tree):
    """All paths of a use tree `a::{b, c::{d as e, f}}` -> [[a,b],[a,c,d],[a,c,f]]."""
    tree = re.sub(r"\s+", "", tree)

    def parse(s, i):
        # returns (list of paths, next index); s[i:] starts a tree
        prefix = []
        while True:
            if i < len(s) and s[i] == "{":
                i += 1
                paths = []
                while s[i] != "}":
                    sub, i = parse(s, i)
                    paths += sub
                    if s[i] == ",":
                        i += 1
                return [prefix + p for p in paths], i + 1
            m = re.compile(r"(" + IDENT + r"|\*)").match(s, i)
            if not m:
                return [prefix], i
            prefix.append(m.group(1))
            i = m.end()
            if s.startswith("::", i):
                i += 2
                continue
            a = re.compile(r"as" + IDENT).match(s, i)  # `xasy` after whitespace removal
            if s.startswith("as", i) and a:
                i = a.end()
            return [prefix], i

    paths, _ = parse(tree, 0)
    return [p for p in paths if p]


class Crate:
    def __init__(self, root):
        self.root = root
        self.src = os.path.join(root, "src")
        self.files = {}  # module path tuple -> file path
        for d, _, fs in os.walk(self.src):
            for f in fs:
                if not f.endswith(".rs"):
                    continue
                p = os.path.join(d, f)
                rel = os.path.relpath(p, self.src)[:-3].split(os.sep)
                if rel[-1] in ("lib", "main", "mod"):
                    rel = rel[:-1]
                if rel and rel[0] == "bin":
                    continue
                self.files[tuple(rel)] = p
        self.text = {m: strip(open(p, encoding="utf-8").read()) for m, p in self.files.items()}
        self.reexports = {m: self.find_reexports(m) for m in self.files}

    def children(self, mod):
        return {k[-1] for k in self.files if len(k) == len(mod) + 1 and k[:-1] == mod}

    def absolute(self, mod, path):
        """Absolute module path of `path` written inside module `mod` (None if external)."""
        head = path[0]
        if head == "crate":
            base, rest = [], path[1:]
        elif head in ("self", "super"):
            base, rest = list(mod), path
            while rest and rest[0] in ("self", "super"):
                if rest[0] == "super":
                    base = base[:-1]
                rest = rest[1:]
        elif head in self.children(tuple(mod)):
            base, rest = list(mod), path
        else:
            return None
        return base + list(rest)

    def find_reexports(self, mod):
        out = {}
        for m in re.finditer(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);", self.text[mod]):
            for p in expand_use(m.group(1)):
                name = p[-1]
                alias = re.search(r"\b" + re.escape(name) + r"\s+as\s+(" + IDENT + ")", m.group(1))
                ab = self.absolute(mod, p)
                if ab is not None and name != "*":
                    out[alias.group(1) if alias else name] = ab
        return out

    def resolve(self, ab, depth=0):
        """File module that defines absolute path `ab` (longest module prefix, re-exports followed)."""
        for k in range(len(ab), -1, -1):
            if tuple(ab[:k]) in self.files:
                mod = tuple(ab[:k])
                break
        item = ab[k] if k < len(ab) else None
        if item and depth < 8 and item in self.reexports[mod]:
            return self.resolve(self.reexports[mod][item], depth + 1)
        return mod

    def edges(self, strict):
        """{file module: {used file module: first line}}."""
        out = {}
        for mod, text in self.text.items():
            found = {}
            # Inline-module nesting by brace depth, so `super` in `mod tests {}` is this file.
            inline = []  # (name, depth at which its body opened)
            depth = 0
            line = 1
            starts = []  # (offset, path segments)
            for m in re.finditer(r"\buse\s+([^;]+);", text):
                for p in expand_use(m.group(1)):
                    starts.append((m.start(), p))
            used = set(s for s, _ in starts)
            spans = [(m.start(), m.end()) for m in re.finditer(r"\buse\s+[^;]+;", text)]
            for m in re.finditer(r"(?<![:\w])(" + IDENT + r"(?:::" + IDENT + r")+)", text):
                if any(a <= m.start() < b for a, b in spans):
                    continue
                starts.append((m.start(), m.group(1).split("::")))
            starts.sort(key=lambda s: s[0])
            events = [(m.start(), "mod", m.group(1)) for m in re.finditer(r"\bmod\s+(" + IDENT + r")\s*\{", text)]
            events += [(i, c, None) for i, c in enumerate(text) if c in "{}\n"]
            events += [(s, "path", p) for s, p in starts]
            events.sort(key=lambda e: (e[0], e[1] != "path"))
            pending = None
            for pos, kind, val in events:
                if kind == "\n":
                    line += 1
                elif kind == "mod":
                    pending = val
                elif kind == "{":
                    depth += 1
                    if pending:
                        inline.append((pending, depth))
                        pending = None
                elif kind == "}":
                    if inline and inline[-1][1] == depth:
                        inline.pop()
                    depth -= 1
                elif kind == "path":
                    here = list(mod) + [n for n, _ in inline]
                    ab = self.absolute(here, val)
                    if ab is None:
                        continue
                    target = self.resolve(ab)
                    below = target[: len(mod)] == mod
                    if target != mod and target in self.files and (strict or not below):
                        found.setdefault(target, (line, "::".join(val)))
            out[mod] = found
        return out


def sccs(graph):
    index, low, stack, on, res, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            res.append(comp)

    sys.setrecursionlimit(10000)
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return [sorted(c) for c in res if len(c) > 1]


def main():
    args = sys.argv[1:]
    strict = "--strict" in args
    args = [a for a in args if a != "--strict"]
    roots = args or ["crates/" + c for c in sorted(os.listdir("crates"))]
    total = 0
    for root in roots:
        crate = Crate(root)
        graph = crate.edges(strict)
        name = lambda m: os.path.relpath(crate.files[m], root)
        cycles = sccs(graph)
        print(f"{root}: {len(crate.files)} files, {sum(len(e) for e in graph.values())} file-to-file uses, "
              f"{len(cycles)} cycle(s)")
        for comp in cycles:
            total += 1
            members = set(comp)
            print(f"  cycle of {len(comp)} files:")
            for m in comp:
                for t, (line, path) in sorted(graph[m].items()):
                    if t in members:
                        print(f"    {name(m)}:{line} -> {name(t)}  ({path})")
    print(f"total: {total} cycle(s){' (strict)' if strict else ''}")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())

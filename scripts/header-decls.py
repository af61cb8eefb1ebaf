#!/usr/bin/env python3
"""Prints the declarations of a C header, one per line, sorted, without
comments and with whitespace normalised: what a change of the header changes
for a compiler, whatever the order cbindgen emits things in.

    diff <(git show HEAD~1:include/lepp.h | scripts/header-decls.py) \
         <(scripts/header-decls.py include/lepp.h)

A `#if`/`#ifdef` condition is kept on each declaration inside it (so moving
a declaration under a guard shows in the diff); include guards, the
`extern "C"` block and includes are left out.
"""
import re
import sys


def guards(conds):
    """The conditions a declaration is under, less the include guard."""
    return [c for c in conds if c != "#ifndef LEPP_H"]


def declarations(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    conds, decls, current = [], [], []
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("#"):
            d = s[1:].split(None, 1) + [""]
            if d[0] in ("if", "ifdef", "ifndef"):
                conds.append("#" + " ".join(d).strip())
            elif d[0] == "endif":
                conds.pop()
            elif d[0] == "define" and d[1].split()[0] != "LEPP_H":
                decls.append(" ".join(guards(conds) + [re.sub(r"\s+", " ", s)]))
            continue
        if s in ('extern "C" {', "}") and conds and "__cplusplus" in conds[-1]:
            continue
        current.append(s)
        joined = " ".join(current)
        # A declaration ends with `;` outside braces.
        if joined.endswith(";") and joined.count("{") == joined.count("}"):
            body = re.sub(r"\s+", " ", joined).strip()
            body = re.sub(r"\s*([(),;{}*])\s*", r"\1", body)
            decls.append(" ".join(guards(conds) + [body]))
            current = []
    return sorted(d.strip() for d in decls if d.strip())


if __name__ == "__main__":
    src = open(sys.argv[1]).read() if len(sys.argv) > 1 else sys.stdin.read()
    for d in declarations(src):
        print(d)

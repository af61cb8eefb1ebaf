#!/usr/bin/env bash
# Makes the liblepp.a that is installed: one prelinked object whose only
# global symbols are the lepp_* functions, so it can be linked next to other
# Rust static libraries (each with its own copy of std), with or without
# --whole-archive, and into a plugin .so that exports nothing but lepp_*.
#
#   scripts/embed-static.sh IN.a OUT.a
#
# IN.a is cargo's staticlib (target/release/liblepp.a): lepp, its crates and
# Rust's standard library as ~350 objects with ~3,700 global symbols
# (std's, core's, alloc's, __rust_*, rust_eh_personality, ...), which clash
# with another Rust library's under --whole-archive. The steps:
#
# 1. `ld -r --whole-archive IN.a`: every object into one relocatable object,
#    so calls between them are resolved inside it, not by the final link.
#    `--force-group-allocation` dissolves the COMDAT groups: a surviving
#    group (e.g. the one of DW.ref.rust_eh_personality) would make the final
#    link discard another Rust library's copy of the same group as a duplicate
#    of ours, whose symbols are local after step 2, and leave that library's
#    references undefined.
# 2. `objcopy --wildcard --keep-global-symbol='lepp_*'`: every other symbol
#    becomes local. Undefined references (libc, libgcc_s, libm) stay as
#    they are. Also remove the LLVM bitcode sections (.llvmbc, .llvmcmd) that
#    the standard library's objects carry: GNU nm and ar on some systems load
#    LLVM's gold plugin, which fails on them ("LLVM ERROR: Invalid encoding",
#    or an object listed with "no symbols"), and nothing needs them.
# 3. `ar rcs OUT.a`, then check that every defined global is lepp_* (with
#    readelf, which loads no plugin).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 IN.a OUT.a" >&2; exit 2; }
in=$1
out=$2
LD=${LD:-ld}
OBJCOPY=${OBJCOPY:-objcopy}
AR=${AR:-ar}
READELF=${READELF:-readelf}
[ -f "$in" ] || { echo "$0: $in not found" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$LD" -r --force-group-allocation -o "$tmp/whole.o" --whole-archive "$in" --no-whole-archive
"$OBJCOPY" --wildcard --keep-global-symbol='lepp_*' \
  --remove-section=.llvmbc --remove-section=.llvmcmd \
  "$tmp/whole.o" "$tmp/lepp-prelinked.o"
rm -f "$tmp/out.a"
"$AR" rcs "$tmp/out.a" "$tmp/lepp-prelinked.o"
# Every defined global or weak symbol must be lepp_*, and there must be some.
"$READELF" -sW "$tmp/lepp-prelinked.o" |
  awk '($5 == "GLOBAL" || $5 == "WEAK") && $7 != "UND" { n++; if ($8 !~ /^lepp_/) { bad++; print "not lepp_*: " $8 } }
       END { if (n == 0) { print "no lepp_* symbol defined"; exit 1 } if (bad) exit 1 }' >&2
"$READELF" -SW "$tmp/lepp-prelinked.o" | grep -qE ' \.(llvmbc|llvmcmd) ' && {
  echo "$0: bitcode sections left in $out" >&2
  exit 1
}
"$READELF" -gW "$tmp/lepp-prelinked.o" | grep -q 'There are no section groups' || {
  echo "$0: COMDAT groups left in $out" >&2
  exit 1
}
mv "$tmp/out.a" "$out"

#!/bin/sh
# clang-tidy on the given C++ files, or on those changed against origin/main (or HEAD~1).
# Debian 12's clang-tidy 14 neither knows -std=c++23 nor enables libstdc++ 12's <expected> (it
# reports __cpp_concepts 201907); the extra arguments below make it parse our code, but it then
# takes std::expected's conditionally trivial copies for deleted ones. Those compiler errors
# (clang-diagnostic-error) are false and filtered out; the checks' own warnings are what counts.
set -eu
cd "$(dirname "$0")/.."
[ -f build/compile_commands.json ] || cmake -S . -B build -G Ninja >/dev/null
if [ "$#" -eq 0 ]; then
  base="$(git rev-parse --verify -q origin/main || git rev-parse HEAD~1)"
  set -- $(git diff --name-only --diff-filter=AM "$base" -- '*.cpp' | grep -v '^tests/data/' || true)
fi
[ "$#" -eq 0 ] && { echo "tidy: nothing to check"; exit 0; }
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
for f in "$@"; do
  clang-tidy -p build --quiet --extra-arg=-std=c++2b --extra-arg=-Wno-builtin-macro-redefined \
    --extra-arg=-U__cpp_concepts --extra-arg=-D__cpp_concepts=202002L "$f" 2>/dev/null |
    grep -A3 -E 'warning: .*\[[a-z]+-' >>"$out" || true
done
if [ -s "$out" ]; then cat "$out"; exit 1; fi
echo "tidy: no findings in $# files"

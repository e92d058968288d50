#!/bin/sh
# All tests: install what is missing, build (Release, with benchmarks compiled) and run every test;
# then build again with AddressSanitizer + UndefinedBehaviorSanitizer and run every test there.
# Any failure or sanitizer report fails the script.
set -eu
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
JOBS="$(nproc)"

cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$JOBS"
ctest --test-dir build --output-on-failure -j "$JOBS"

# -O1 -g1 (line tables: sanitizer reports keep file:line) compiles in about half the time of
# RelWithDebInfo's -O2 -g; the tests run ~20 % slower under it, a net ~10 minutes less on CI.
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DPROBECAL_SANITIZERS="address;undefined" -DPROBECAL_BUILD_BENCHMARKS=OFF
cmake --build build-sanitize -j "$JOBS"
ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:strict_string_checks=1" \
UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1" \
  ctest --test-dir build-sanitize --output-on-failure -j "$JOBS"
echo "run-tests: all tests passed (Release and address;undefined sanitizers)"

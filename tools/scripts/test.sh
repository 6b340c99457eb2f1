#!/usr/bin/env bash
# Quick start, command 2: build and run every test.
#  1. format check (clang-format, the repository's .clang-format)
#  2. release build, all ctest tests
#  3. ASan+UBSan build, all ctest tests
#  4. clang libFuzzer build, each fuzz target for a short fixed time (label fuzz)
# Tests labelled `data` read ../shared/data and report skipped when it is absent.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
tools/scripts/install-deps.sh build fuzz
jobs=$(nproc)

step() { printf '\n=== %s ===\n' "$*"; }

step "format check"
tools/scripts/check-format.sh

for preset in release asan; do
  step "build $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs"
  step "test $preset"
  ctest --preset "$preset" -j"$jobs"
done

step "fuzz (clang, libFuzzer)"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j"$jobs"
ctest --preset fuzz -j"$jobs"

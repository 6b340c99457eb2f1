#!/usr/bin/env bash
# Quick start, command 2: build and run every test.
#  1. format check (clang-format, the repository's .clang-format); clang-tidy and the docs
#     check (tools/scripts/check-docs.sh) after the release build
#  2. release build, all ctest tests
#  3. ASan+UBSan build, all ctest tests
#  4. clang libFuzzer build, each fuzz target for a short fixed time (label fuzz)
#  5. aarch64 cross build (the ECU), unit tests through qemu-aarch64, VM tests in the arm64 VM
# Tests labelled `vm` boot the bench VM (tools/benchvm: real kernel CAN, GPIO, UART) and run
# inside it; in steps 2 and 3 they are ordinary ctest tests. Its cache (kernel packages,
# gpio-sim.ko, initramfs) is kept in TERRASTAT_BENCHVM_CACHE (/var/cache/terrastat-benchvm).
# Tests labelled `data` read ../shared/data and report skipped when it is absent.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
tools/scripts/install-deps.sh build fuzz
tools/scripts/install-deps.sh vm vm-arm64 cross
jobs=$(nproc)
# ccache keeps object files between runs on the same machine (CI clones into a new folder
# each time, so paths are made relative to the checkout).
if command -v ccache >/dev/null; then
  export CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache
  export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}
fi

step() { printf '\n=== %s ===\n' "$*"; }

step "format check"
tools/scripts/check-format.sh

for preset in release asan; do
  step "build $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j"$jobs"
  if [ "$preset" = release ]; then
    step "clang-tidy (first-party sources, the repository's .clang-tidy)"
    tools/scripts/check-tidy.sh build/release
    step "docs check (commands, options, binaries and paths the docs name)"
    tools/scripts/check-docs.sh build/release
  fi
  step "test $preset"
  ctest --preset "$preset" -j"$jobs"
done

step "tsan: sched tests (lock-free primitives, executive) under ThreadSanitizer"
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j"$jobs" --target sched_tests sched_rt_tests
ctest --preset tsan -j"$jobs" -L sched

step "aarch64: cross build, unit tests under qemu-aarch64, vm tests in the arm64 bench VM"
cmake --preset aarch64 >/dev/null
cmake --build --preset aarch64 -j"$jobs"
ctest --preset aarch64 -j"$jobs"

step "fuzz (clang, libFuzzer)"
# Only the fuzz targets (and the libraries they link): the other tests ran above.
cmake --preset fuzz -DTERRASTAT_TEST_AREAS=fuzz >/dev/null
cmake --build --preset fuzz -j"$jobs"
ctest --preset fuzz -j"$jobs"

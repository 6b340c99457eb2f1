#!/usr/bin/env bash
# Fails when clang-tidy (the repository's .clang-tidy, warnings as errors) reports anything
# in the first-party sources of the product layers and the test rigs, or in the first-party
# headers they include (.clang-tidy's HeaderFilterRegex). Needs a configured build folder for its
# compile_commands.json (default build/release). About 10 minutes on the build VM's two cores
# (product layers and test rigs, 269 files).
#
# Before the real run it proves the header filter works: a probe header with a deliberate
# finding in a first-party-shaped folder (…/core/…) must be reported, and the same header in
# a third-party-shaped folder (…/third_party/include/…) must not. A filter that never matches
# (as once happened: it was anchored to relative paths, and clang-tidy sees absolute ones)
# would otherwise pass silently while checking no header at all.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build=${1:-build/release}
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json" >&2; exit 2; }

probe=$(mktemp -d)
report=$(mktemp)
trap 'rm -rf "$probe" "$report"' EXIT

# The probe: a class with a destructor and no copy/move declarations
# (cppcoreguidelines-special-member-functions), included from a .cpp.
probe_finding() {  # $1: folder of the header, relative to $probe; prints the findings in it
  mkdir -p "$probe/$1"
  printf '#pragma once\nclass TidyProbe {\n public:\n  ~TidyProbe();\n};\n' >"$probe/$1/tidy_probe.hpp"
  printf '#include "%s/tidy_probe.hpp"\nTidyProbe* tidy_probe_use();\n' "$1" >"$probe/probe.cpp"
  clang-tidy --quiet --config-file="$root/.clang-tidy" "$probe/probe.cpp" -- -std=c++20 \
    -I"$probe" 2>&1 | grep -F "$probe/$1/tidy_probe.hpp" || true
}
if [ -z "$(probe_finding core/common)" ]; then
  echo "tidy: HeaderFilterRegex does not match a first-party header (probe core/common/tidy_probe.hpp not reported)" >&2
  exit 1
fi
if [ -n "$(probe_finding third_party/include)" ]; then
  echo "tidy: HeaderFilterRegex matches a third-party header (probe third_party/include/tidy_probe.hpp reported)" >&2
  exit 1
fi

# The test rigs too (support, the process and live tests, the bench VM's, the CLI driver):
# they fork, exec, time and parse like product code (a child built its argv with malloc
# after fork, found this way). The other test files, assertions on Catch2, were checked clean
# by hand on 2026-12-18 (all 172 took 14 minutes on two cores, which CI's budget cannot
# carry); `TIDY_ALL_TESTS=1` takes them in again.
test_globs=('test/support/*.cpp' 'test/firmware/*.cpp' 'test/vm/*.cpp' 'test/cli/*.cpp')
if [ "${TIDY_ALL_TESTS:-0}" = 1 ]; then
  test_globs=('test/*.cpp')
fi
mapfile -t files < <(git ls-files -- 'core/*.cpp' 'config/*.cpp' 'sched/*.cpp' 'hal/*.cpp' 'firmware/*.cpp' 'pipeline/*.cpp' 'tools/*.cpp' "${test_globs[@]}")
status=0
printf '%s\n' "${files[@]}" | xargs -P"$(nproc)" -n4 clang-tidy -p "$build" --quiet >"$report" 2>&1 || status=1
# A header's finding is reported once per translation unit that includes it: list it once.
if grep -E "(warning|error):" "$report" | sort -u | grep .; then
  headers=$(grep -E "(warning|error):" "$report" | grep -E '^[^:]+\.hpp:' | cut -d: -f1 | sort -u | wc -l)
  echo "tidy: findings above (in $headers headers and the sources)" >&2
  exit 1
fi
[ "$status" -eq 0 ] || { cat "$report" >&2; exit 1; }
echo "tidy: ${#files[@]} files and the first-party headers they include clean (header filter probed)"

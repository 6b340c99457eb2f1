#!/usr/bin/env bash
# Fails when clang-tidy (the repository's .clang-tidy, warnings as errors) reports anything
# in the first-party sources of the product layers. Needs a configured build folder for its
# compile_commands.json (default build/release). About 1.5 minutes on 2 cores.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build=${1:-build/release}
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json" >&2; exit 2; }
mapfile -t files < <(git ls-files -- 'core/*.cpp' 'config/*.cpp' 'sched/*.cpp' 'hal/*.cpp' 'firmware/*.cpp' 'tools/*.cpp')
report=$(mktemp)
trap 'rm -f "$report"' EXIT
status=0
printf '%s\n' "${files[@]}" | xargs -P"$(nproc)" -n4 clang-tidy -p "$build" --quiet >"$report" 2>&1 || status=1
if grep -E "(warning|error):" "$report"; then
  echo "tidy: findings above" >&2
  exit 1
fi
[ "$status" -eq 0 ] || { cat "$report" >&2; exit 1; }
echo "tidy: ${#files[@]} files clean"

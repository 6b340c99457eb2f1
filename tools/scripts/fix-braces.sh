#!/usr/bin/env bash
# Braces around every if/else/for/while/do body in the first-party sources and headers
# (clang-tidy's readability-braces-around-statements with --fix, then clang-format on what
# changed), and the check enabled in .clang-tidy so that no unbraced body comes back.
# Mechanical and idempotent: meant to be run once on the merged tree, and again after any
# merge that brings in unbraced bodies. Needs a configured build folder (default
# build/release) for compile_commands.json. Files are fixed one at a time: a header fixed
# while its first includer is processed is already braced for the next, so no fix is applied
# twice. Exits 1 if a finding is left after the fix. Run tools/scripts/check-tidy.sh after
# it: braces add lines, and a function near readability-function-size's 60-line limit may
# then need splitting.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build=${1:-build/release}
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "braces: no $db" >&2; exit 2; }
check=readability-braces-around-statements
headers='/(core|sched|hal|pipeline|firmware|config|tools|test)/[a-z0-9_/]+\.hpp$'

# Every first-party .cpp the build compiles (fuzz targets only in the fuzz build are skipped).
mapfile -t files < <(git ls-files -- 'core/*.cpp' 'config/*.cpp' 'sched/*.cpp' 'hal/*.cpp' 'pipeline/*.cpp' \
  'firmware/*.cpp' 'tools/*.cpp' 'test/*.cpp' | while read -r f; do
    grep -qF "\"file\": \"$root/$f\"" "$db" && echo "$f"
  done)

tidy() { clang-tidy -p "$build" --quiet --checks="-*,$check" --warnings-as-errors='-*' \
  --header-filter="$headers" "$@"; }

for f in "${files[@]}"; do
  tidy --fix "$f" >/dev/null 2>&1 || { echo "braces: clang-tidy failed on $f" >&2; exit 1; }
done
mapfile -t changed < <(git diff --name-only -- '*.cpp' '*.hpp')
[ ${#changed[@]} -eq 0 ] || clang-format -i "${changed[@]}"

# Enable the check (once) so tools/scripts/check-tidy.sh keeps it true.
if ! grep -q "^  $check,\$" .clang-tidy; then
  sed -i "s/^  readability-function-size\$/  $check,\n  readability-function-size/" .clang-tidy
fi

left=$(printf '%s\n' "${files[@]}" | xargs -P"$(nproc)" -n8 clang-tidy -p "$build" --quiet \
  --checks="-*,$check" --header-filter="$headers" 2>&1 | grep -E "warning:|error:" | sort -u || true)
if [ -n "$left" ]; then
  echo "$left" >&2
  echo "braces: findings left after the fix" >&2
  exit 1
fi
echo "braces: ${#changed[@]} files braced, ${#files[@]} sources (and their headers) clean; $check enabled"

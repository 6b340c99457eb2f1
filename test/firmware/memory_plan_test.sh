#!/usr/bin/env bash
# terrastatd's start-up memory plan (pipeline/memory_plan.hpp, firmware/pipeline_setup.hpp):
# a configuration that validates but cannot be held here is refused before anything is
# allocated, with its figures, exit 1 and no output folder left behind, instead of dying of
# std::bad_alloc (abort, core dump) or the OOM killer half-way through the start.
# The machine is made small with prlimit --as (RLIMIT_AS, which available_memory_bytes reads).
# Controls: the shipped configuration runs under the same limit (the check does not refuse
# everything, and the limit leaves room for a normal run), and --check-config says the plan
# (8 GiB of terrain tiles) and that it does not fit, but exits 0 (the file may be checked on
# another machine than the one it is for).
# Usage: memory_plan_test.sh TERRASTAT TERRASTATD CONFIG
set -euo pipefail
tool=$1 daemon=$2 shipped=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
say_fail() { echo "FAIL: $*"; fail=1; }
limit=$((4 << 30))  # 4 GiB of address space

"$tool" simulate --pcap "$dir/s.pcap" --ins "$dir/s.bin" --length 1 --quiet
# 4096 terrain tiles of 2 MiB in RAM, within a raised budget: valid, and 8 GiB.
sed -e 's/^terrain_pool_tiles = .*/terrain_pool_tiles = 4096/' \
    -e 's/^terrain_memory_budget_mib = .*/terrain_memory_budget_mib = 9000/' "$shipped" \
    > "$dir/big.toml"
grep -q '^terrain_pool_tiles = 4096' "$dir/big.toml" || say_fail "the shipped file's key moved"

got=0
prlimit --as=$limit "$daemon" --config "$dir/big.toml" --check-config > "$dir/check" 2>&1 || got=$?
[ "$got" -eq 0 ] || say_fail "--check-config exit $got: $(cat "$dir/check")"
grep -qE 'needs about [0-9]{4} MiB at start-up \(.*global tile pools [0-9]{4}' "$dir/check" ||
  say_fail "--check-config plan: $(cat "$dir/check")"
grep -qF 'more than this machine has available now' "$dir/check" ||
  say_fail "--check-config did not say it does not fit: $(cat "$dir/check")"

got=0
prlimit --as=$limit "$daemon" --replay "$dir/s.pcap" --ins "$dir/s.bin" --config "$dir/big.toml" \
  --virtual-clock --no-progress --out "$dir/big" > "$dir/big.log" 2>&1 || got=$?
[ "$got" -eq 1 ] || say_fail "too large: exit $got (want 1): $(cat "$dir/big.log")"
grep -qE 'the pipeline needs about [0-9]+ MiB \(.*\), only [0-9]+ MiB are available' \
  "$dir/big.log" || say_fail "too large: message: $(cat "$dir/big.log")"
[ ! -e "$dir/big" ] || say_fail "too large: the output folder was left behind"

got=0
prlimit --as=$limit "$daemon" --replay "$dir/s.pcap" --ins "$dir/s.bin" --config "$shipped" \
  --virtual-clock --no-progress --out "$dir/ok" > "$dir/ok.log" 2>&1 || got=$?
[ "$got" -eq 0 ] || say_fail "control: the shipped file under the limit: exit $got: $(cat "$dir/ok.log")"
grep -qE '^  memory: .* peak resident; planned about [0-9]+ MiB at start-up' "$dir/ok/summary.txt" ||
  say_fail "control: the summary's memory line: $(grep memory "$dir/ok/summary.txt")"
[ "$fail" -eq 0 ] && echo "ok: refused $(grep -oE 'needs about [0-9]+ MiB' "$dir/big.log"), shipped ran"
exit $fail

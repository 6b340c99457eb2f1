#!/usr/bin/env bash
# terrastatd runs an HDL-64E from its configuration alone (issue 10): a simulated HDL-64E S3
# capture in dual return (terrastat simulate --sensor hdl64e --return dual), the calibration
# it was encoded with written beside it (--calibration-out) and named by [lidar] calibration
# relative to the configuration file, return_mode = "dual". Checked: --print-config shows
# both, the virtual-clock replay exits 0 having ingested scans, mapped about as many returns
# as the simulator wrote (less those outside the map) and published valid snapshots, with no
# allocation after init, and `terrastat replay` from the same configuration writes the same
# maps byte for byte. Controls: the same capture read as "strongest" maps each second
# echo as a firing of its own (far more returns: the key is what decides it), and a missing
# file, a 16-laser table and no table at all are refused with exit 2 and file:line.
# Usage: hdl64e_config_test.sh TERRASTAT TERRASTATD CONFIG
set -euo pipefail
tool=$1 daemon=$2 shipped=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
say_fail() { echo "FAIL: $*"; fail=1; }

mkdir -p "$dir/cal" "$dir/etc"
"$tool" simulate --pcap "$dir/h.pcap" --ins "$dir/h.bin" --sensor hdl64e --return dual \
  --length 1 --calibration-out "$dir/cal/unit.yaml" --quiet
# The shipped file with the HDL-64E's keys (the rest as shipped).
config() {  # config FILE CALIBRATION RETURN_MODE
  sed -e 's/^\[lidar\].*/&\nmodel = "HDL-64E"\nscan_capacity_points = 32768/' \
      -e "s|^calibration = \"\"|calibration = \"$2\"|" \
      -e "s|^return_mode = \"strongest\"|return_mode = \"$3\"|" "$shipped" > "$1"
}
config "$dir/etc/dual.toml" ../cal/unit.yaml dual
config "$dir/etc/strongest.toml" ../cal/unit.yaml strongest

"$daemon" --config "$dir/etc/dual.toml" --print-config > "$dir/print"
grep -qF "lidar.calibration = \"$dir/cal/unit.yaml\" (64 lasers, from the file)" "$dir/print" ||
  say_fail "--print-config: $(grep calibration "$dir/print")"
grep -qF 'lidar.return_mode = "dual"' "$dir/print" || say_fail "--print-config: return_mode"

# mapped returns and valid snapshots from a summary
mapped() { sed -n 's/.* scans ingested, .* \([0-9][0-9]*\) returns mapped.*/\1/p' "$1"; }
scans() { sed -n 's/^  map: *\([0-9][0-9]*\) scans ingested.*/\1/p' "$1"; }
valid() { sed -n 's/.* snapshots to the publisher: \([0-9][0-9]*\) valid.*/\1/p' "$1"; }

run() {  # run NAME CONFIG
  "$daemon" --replay "$dir/h.pcap" --ins "$dir/h.bin" --config "$2" --virtual-clock \
    --no-progress --out "$dir/$1" > "$dir/$1.log" 2>&1 || { cat "$dir/$1.log"; return 1; }
}
run dual "$dir/etc/dual.toml" || say_fail "dual replay exit"
run strongest "$dir/etc/strongest.toml" || say_fail "strongest replay exit"
s="$dir/dual/summary.txt"
# About half a second of lidar (a 1 m drive) at 100 sectors/s: ~50 scans.
[ "$(scans "$s")" -gt 25 ] || say_fail "scans ingested: $(scans "$s")"
[ "$(valid "$s")" -gt 5 ] || say_fail "valid snapshots: $(valid "$s")"
grep -q "0 heap allocations after init complete" "$s" || say_fail "allocations after init"
dual=$(mapped "$s")
strongest=$(mapped "$dir/strongest/summary.txt")
# The simulator's returns (first and second echoes) less those outside the 60 m map: a 1 s
# HDL-64E drive writes ~430 k; the decoder keeps one of two identical echoes.
[ "$dual" -gt 300000 ] || say_fail "returns mapped in dual: $dual"
# Read as strongest, each block pair counts as two firings: nearly twice as many returns.
[ "$strongest" -gt $((dual * 3 / 2)) ] || say_fail "strongest ($strongest) vs dual ($dual)"
# terrastat replay from the same configuration: the same maps, byte for byte.
"$tool" replay --pcap "$dir/h.pcap" --ins "$dir/h.bin" --config "$dir/etc/dual.toml" \
  --out "$dir/offline" --quiet || say_fail "terrastat replay exit"
for m in terrain.tstat traversability.tstat; do
  cmp -s "$dir/offline/$m" "$dir/dual/$m" || say_fail "terrastat replay's $m differs"
done
echo "ok: dual $dual returns mapped, strongest $strongest; $(scans "$s") scans, $(valid "$s") valid"

refused() {  # refused CALIBRATION TEXT
  config "$dir/etc/bad.toml" "$1" dual
  local got=0
  "$daemon" --config "$dir/etc/bad.toml" --check-config > "$dir/out" 2> "$dir/err" || got=$?
  if [ "$got" -ne 2 ] || ! grep -qF -- "$2" "$dir/err"; then
    say_fail "calibration '$1': exit $got, $(cat "$dir/err")"
  else
    echo "ok: calibration '$1' refused: $(head -1 "$dir/err")"
  fi
}
line=$(grep -n '^calibration = ' "$dir/etc/dual.toml" | cut -d: -f1)
refused ../cal/none.yaml "$dir/etc/bad.toml: line $line: [lidar] calibration '$dir/cal/none.yaml'"
sed 's/^num_lasers: 64/num_lasers: 16/' "$dir/cal/unit.yaml" > "$dir/cal/sixteen.yaml"
refused ../cal/sixteen.yaml "describes 16 lasers, model \"HDL-64E\" has 64"
refused "" "[lidar] model \"HDL-64E\" has no built-in calibration"
exit $fail

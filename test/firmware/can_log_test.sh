#!/usr/bin/env bash
# terrastatd's CAN cost output, read back as the vehicle controller would (terrastat
# can-decode, the protocol's receiver library): complete snapshots, no E2E failure; and a
# negative control: one flipped data byte in the log must show up as a CRC failure.
# Usage: can_log_test.sh TERRASTAT TERRASTATD CONFIG
set -euo pipefail
cli=$1 daemon=$2 config=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$cli" simulate --pcap "$dir/d.pcap" --ins "$dir/d.bin" --length 3 >/dev/null 2>&1
"$daemon" --replay "$dir/d.pcap" --ins "$dir/d.bin" --config "$config" --virtual-clock \
  --out "$dir/out" --no-progress >/dev/null 2>&1
"$cli" can-decode "$dir/out/cost.candump" --config "$config" > "$dir/decode.txt"
cat "$dir/decode.txt"
complete=$(sed -n 's/^snapshots: *\([0-9]*\) complete.*/\1/p' "$dir/decode.txt")
[ "${complete:-0}" -ge 5 ] || { echo "FAIL: only ${complete:-0} complete snapshots"; exit 1; }
grep -q "^E2E failures: *0 CRC, 0 repeated, 0 out of order, 0 lost" "$dir/decode.txt" ||
  { echo "FAIL: E2E failures in terrastatd's log"; exit 1; }
# Negative control: change the last data byte of the 100th frame.
awk 'NR == 100 { n = split($3, a, "#"); d = a[2]; last = substr(d, length(d), 1);
                 sub(/.$/, (last == "0" ? "1" : "0"), d); $3 = a[1] "#" d } { print }' \
  "$dir/out/cost.candump" > "$dir/bad.candump"
"$cli" can-decode "$dir/bad.candump" --config "$config" > "$dir/bad.txt" || true
if grep -q "^E2E failures: *0 CRC" "$dir/bad.txt"; then
  echo "FAIL: a corrupted frame went unnoticed"; cat "$dir/bad.txt"; exit 1
fi
echo "can_log_test: ok ($complete complete snapshots; the corrupted copy is refused)"

#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build (release), and run the main job on
# data the repository generates itself. A simulated 40 m drive of a VLP-16-equipped vehicle
# is written in the sensors' real wire formats (a Velodyne pcap and a NovAtel INSPVAX
# stream); terrastatd replays them on the real-time executive at 1x through the whole
# pipeline and writes the global maps and the CAN cost output (a candump log); then their
# images, the decoded CAN log, the timing audit report and the run's one-page summary.
# Everything lands in out/.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
tools/scripts/install-deps.sh build
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)" --target terrastat terrastatd
out="$root/out"
mkdir -p "$out"
cli=build/release/tools/terrastat/terrastat
daemon=build/release/firmware/terrastatd
length=${TERRASTAT_DRIVE_M:-40}

echo "setup-and-run: simulating a ${length} m drive (wire formats)"
"$cli" simulate --pcap "$out/drive.pcap" --ins "$out/drive-ins.bin" --length "$length"

# Real-time threads need SCHED_FIFO and mlockall; without root the executive says so
# loudly and runs at SCHED_OTHER.
rt=()
[ "$(id -u)" -eq 0 ] || rt=(--allow-non-rt)
echo "setup-and-run: terrastatd replays it at 1x on the executive"
# A new drive: its tiled global maps start in an empty map folder (terrastatd refuses to
# start fresh over a checkpoint; --resume would continue it).
rm -rf "$out/maps"
"$daemon" --replay "$out/drive.pcap" --ins "$out/drive-ins.bin" --config config/terrastat.toml \
  --out "$out" --summary "$out/summary.txt" "${rt[@]}"

"$cli" can-decode "$out/cost.candump" --config config/terrastat.toml > "$out/can-decode.txt"
"$cli" render "$out/terrain.tstat" --out "$out/terrain"
"$cli" render "$out/traversability.tstat" --out "$out/trav-global"
# The audit's exit status is its verdict; the report is written either way.
audit_status=0
audit_log=$(ls -t "$out"/audit-*.tslog | head -1)
"$cli" audit "$audit_log" > "$out/audit-report.txt" || audit_status=$?
[ "$audit_status" -le 1 ] || { echo "setup-and-run: audit failed to read the log" >&2; exit 1; }

echo
echo "setup-and-run: in $out:"
echo "  summary.txt            what ran, rates, misses, health"
echo "  cost.candump, can-decode.txt   the CAN cost cells as the vehicle bus carried them, decoded"
echo "  maps/                  the tiled global maps: tiles and checkpoint manifests"
echo "  terrain.tstat, traversability.tstat   the global maps' known tiles as single files"
echo "  terrain-elevation.png, terrain-sigma.png, trav-global-cost.png   their images"
echo "  $(basename "$audit_log"), audit-report.txt   the timing audit (verdict: $([ "$audit_status" -eq 0 ] && echo schedulable || echo 'see report'))"

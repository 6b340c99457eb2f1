#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build (release), and run the main job on
# data the repository generates itself: a simulated drive through a scene with obstacles is
# written as a point/pose sequence, replayed into the terrain maps, and rendered to PNG.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
tools/scripts/install-deps.sh build
cmake --preset release >/dev/null
cmake --build --preset release -j"$(nproc)"
out="$root/out"
mkdir -p "$out"
build/release/tools/terrastat/terrastat simulate --out "$out/demo.tsq"
build/release/tools/terrastat/terrastat replay "$out/demo.tsq" --config config/terrastat.toml --out "$out"
echo "setup-and-run: images and maps are in $out"

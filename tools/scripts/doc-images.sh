#!/usr/bin/env bash
# Regenerates the committed images in docs/img/ that come from the map renderers
# (terrain-*.png, trav-*.png): the demo drive (`terrastat simulate`, 40 m, default seed and
# 0.5 deg attitude noise) replayed with the shipped configuration. Deterministic: the same
# build writes the same bytes. The reproduction's figures (repro-*.png) come from
# `terrastat reproduce` instead (docs/reproduction.md). Run after the release build.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
cli=${1:-build/release}/tools/terrastat/terrastat
[ -x "$cli" ] || { echo "doc-images: no $cli (build the release preset first)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cli" simulate --out "$work/drive.tsq" --quiet
"$cli" replay "$work/drive.tsq" --config config/terrastat.toml --out "$work/out" --quiet
for name in terrain-elevation terrain-sigma trav-trinary trav-cost trav-hybrid trav-global \
  trav-compare; do
  cp "$work/out/$name.png" "docs/img/$name.png"
done
echo "doc-images: docs/img/{terrain-elevation,terrain-sigma,trav-*}.png written"

#!/usr/bin/env bash
# Installs the Debian 12 packages terrastat needs, only those that are missing.
# Usage: tools/scripts/install-deps.sh [group ...]   groups: build (default), bench, vm, cross
# Needs root (or sudo) only when something is missing.
set -euo pipefail

declare -A GROUPS_PKGS=(
  [build]="build-essential cmake ninja-build pkg-config libeigen3-dev liblapacke-dev libopenblas-dev catch2 libgpiod-dev libtomlplusplus-dev libpng-dev libpcap-dev clang-format clang-tidy"
  [bench]="rt-tests"
  [fuzz]="clang libclang-rt-14-dev"
)

groups=("$@")
[ ${#groups[@]} -eq 0 ] && groups=(build)

missing=()
for g in "${groups[@]}"; do
  [ -n "${GROUPS_PKGS[$g]+x}" ] || { echo "install-deps: unknown group '$g'" >&2; exit 2; }
  for p in ${GROUPS_PKGS[$g]}; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$p")
    fi
  done
done

[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian 12 packages terrastat needs, only those that are missing.
# Usage: tools/scripts/install-deps.sh [group ...]   groups: build (default), bench, vm, cross
# Needs root (or sudo) only when something is missing.
set -euo pipefail

declare -A GROUPS_PKGS=(
  [build]="build-essential cmake ninja-build ccache pkg-config libeigen3-dev liblapacke-dev libopenblas-dev catch2 libgpiod-dev libtomlplusplus-dev libpng-dev libpcap-dev zlib1g-dev libgeotiff-dev libtiff-dev clang-format clang-tidy python3-canmatrix gdal-bin"
  [bench]="rt-tests"
  [fuzz]="clang libclang-rt-14-dev python3"
  # Bench VM (tools/benchvm): QEMU, the initramfs tools and what an out-of-tree module build needs.
  [vm]="qemu-system-x86 busybox-static lz4 cpio xz-utils kmod make gcc can-utils iproute2"
  [vm-arm64]="qemu-system-arm"
  # aarch64 cross build: the cross compiler, qemu-user for the tests, arm64 -dev packages.
  [cross]="crossbuild-essential-arm64 qemu-user liblapacke-dev:arm64 libopenblas-dev:arm64 libgpiod-dev:arm64 libtomlplusplus-dev:arm64 libpng-dev:arm64 libpcap-dev:arm64 zlib1g-dev:arm64"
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
extra=()
if printf '%s\n' "${missing[@]}" | grep -q ':arm64$'; then
  # Foreign-architecture packages: libc6:arm64 is pinned to the host's libc version, or apt
  # would upgrade the host's glibc in lockstep with it.
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    $SUDO dpkg --add-architecture arm64
  fi
  extra=(--no-remove)
  for p in libc6 libc6-dev; do
    v=$(dpkg-query -W -f='${Version}' "$p:amd64" 2>/dev/null || true)
    [ -n "$v" ] && extra+=("$p:arm64=$v")
  done
fi
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${extra[@]}" "${missing[@]}"

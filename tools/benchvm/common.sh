# Shared settings of the bench VM scripts (sourced, not run).
# TERRASTAT_BENCHVM_CACHE: where downloads and built images live, outside the repository.
# TERRASTAT_BENCHVM_ARCH:  amd64 (default) or arm64 (the ECU's architecture).
set -euo pipefail

BENCHVM_DIR=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
BENCHVM_CACHE=${TERRASTAT_BENCHVM_CACHE:-/var/cache/terrastat-benchvm}
BENCHVM_ARCH=${TERRASTAT_BENCHVM_ARCH:-amd64}

die() {
  echo "benchvm: $*" >&2
  exit 1
}

# need CMD PACKAGE GROUP: fail naming what is missing and how to get it.
need() {
  command -v "$1" >/dev/null 2>&1 ||
    die "missing '$1' (Debian package $2): run tools/scripts/install-deps.sh $3"
}

case "$BENCHVM_ARCH" in
  amd64)
    BENCHVM_QEMU=qemu-system-x86_64
    BENCHVM_QEMU_PKG=qemu-system-x86
    BENCHVM_CONSOLE=ttyS0
    BENCHVM_UART=ttyS1
    ;;
  arm64)
    BENCHVM_QEMU=qemu-system-aarch64
    BENCHVM_QEMU_PKG=qemu-system-arm
    BENCHVM_CONSOLE=ttyAMA0
    BENCHVM_UART=ttyS0
    ;;
  *) die "TERRASTAT_BENCHVM_ARCH must be amd64 or arm64, not '$BENCHVM_ARCH'" ;;
esac

# The current Debian kernel ABI for the architecture, e.g. 6.1.0-58-amd64: discovered from
# the linux-image metapackage every time, so security updates move it.
benchvm_kernel_version() {
  local dep
  dep=$(apt-cache depends "linux-image-$BENCHVM_ARCH:$BENCHVM_ARCH" 2>/dev/null |
    awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
  dep=${dep%%:*}
  [ -n "$dep" ] || die "apt-cache finds no linux-image-$BENCHVM_ARCH (run apt-get update$(
    [ "$BENCHVM_ARCH" = arm64 ] && echo '; arm64 needs dpkg --add-architecture arm64'))"
  echo "${dep#linux-image-}"
}

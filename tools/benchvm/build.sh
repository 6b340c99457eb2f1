#!/usr/bin/env bash
# Builds (or finds cached) everything the bench VM boots: the current Debian kernel, an
# out-of-tree gpio-sim.ko, and a busybox initramfs with the CAN, GPIO and 9p modules.
# Nothing is installed on the host: packages are downloaded and unpacked into the cache.
# Prints the image folder on stdout. Usage: tools/benchvm/build.sh   (see common.sh for env)
source "$(dirname "$0")/common.sh"

need apt-get apt vm
need dpkg-deb dpkg vm
need lz4 lz4 vm
need cpio cpio vm
need xz xz-utils vm
need make make vm
need "$BENCHVM_QEMU" "$BENCHVM_QEMU_PKG" "vm$([ "$BENCHVM_ARCH" = arm64 ] && echo ' vm-arm64')"
[ -x /bin/busybox ] || die "missing /bin/busybox (Debian package busybox-static): run tools/scripts/install-deps.sh vm"
if [ "$BENCHVM_ARCH" = amd64 ]; then
  need gcc gcc vm
else
  need aarch64-linux-gnu-gcc crossbuild-essential-arm64 cross
fi

KVER=$(benchvm_kernel_version)
OUT=$BENCHVM_CACHE/$KVER
mkdir -p "$OUT" || die "cannot create the cache folder $OUT (set TERRASTAT_BENCHVM_CACHE)"
exec 9>"$OUT/.lock"
flock 9  # one builder at a time per kernel; the others wait and then find it done

# The initramfs is rebuilt when the scripts that make it change; the kernel, the packages
# and gpio-sim.ko stay keyed by the kernel version alone.
INIT_KEY=$(cat "$BENCHVM_DIR/build.sh" "$BENCHVM_DIR/build-initramfs.sh" "$BENCHVM_DIR/init.sh" \
  "$BENCHVM_DIR/build-gpio-sim.sh" |
  sha256sum | cut -c1-16)
if [ -f "$OUT/ready" ] && [ "$(cat "$OUT/ready")" = "$INIT_KEY" ]; then
  echo "$OUT"
  exit 0
fi

log() { echo "benchvm: $*" >&2; }
FLAVOUR=${KVER##*-}     # amd64 / arm64
ABI=${KVER%-"$FLAVOUR"} # 6.1.0-58
IMG_PKG=linux-image-$KVER
VERSION=$(apt-cache show "$IMG_PKG:$BENCHVM_ARCH" | awk '/^Version:/ {print $2; exit}')
SERIES=$(echo "$ABI" | cut -d. -f1-2) # 6.1
[ -n "$VERSION" ] || die "no version for $IMG_PKG"

fetch() { # fetch PKG[:ARCH]=VERSION ...: apt-get download into the cache, once
  mkdir -p "$OUT/debs"
  (cd "$OUT/debs" && for spec in "$@"; do
    local name=${spec%%=*}
    name=${name%%:*}
    ls "${name}"_*.deb >/dev/null 2>&1 && continue
    log "downloading $spec"
    # A stale package list names versions the mirror no longer has: refresh it once.
    apt-get download -q "$spec" >/dev/null 2>"$OUT/debs/apt.err" ||
      { apt-get update -qq >/dev/null 2>&1 && apt-get download -q "$spec" >/dev/null 2>"$OUT/debs/apt.err"; } ||
      die "apt-get download $spec failed: $(tail -1 "$OUT/debs/apt.err")"
  done)
}

if [ ! -f "$OUT/kernel.done" ]; then
  fetch "$IMG_PKG:$BENCHVM_ARCH=$VERSION" "linux-headers-$KVER:$BENCHVM_ARCH=$VERSION" \
    "linux-headers-$ABI-common=$VERSION" "linux-kbuild-$SERIES:amd64=$VERSION" \
    "linux-source-$SERIES=$VERSION"
  if [ "$BENCHVM_ARCH" = arm64 ]; then
    fetch "busybox-static:arm64" # the guest's shell and tools; the host's are x86-64
  fi
  rm -rf "$OUT/root" "$OUT/src" "$OUT/busybox"
  for d in "$OUT"/debs/linux-{image,headers,kbuild}-*.deb; do dpkg-deb -x "$d" "$OUT/root"; done
  if [ "$BENCHVM_ARCH" = arm64 ]; then
    dpkg-deb -x "$OUT"/debs/busybox-static_*.deb "$OUT/busybox"
  fi
  log "extracting gpio-sim, irq_sim and extract-vmlinux from linux-source-$SERIES"
  mkdir -p "$OUT/src"
  dpkg-deb --fsys-tarfile "$OUT"/debs/linux-source-*.deb |
    tar -xO "./usr/src/linux-source-$SERIES.tar.xz" | xz -dc -T2 |
    tar -x -C "$OUT/src" --strip-components=1 \
      "linux-source-$SERIES/drivers/gpio/gpio-sim.c" "linux-source-$SERIES/drivers/gpio/gpiolib.h" \
      "linux-source-$SERIES/kernel/irq/irq_sim.c" "linux-source-$SERIES/scripts/extract-vmlinux"
  busybox depmod -b "$OUT/root" "$KVER"
  touch "$OUT/kernel.done"
fi

GPIO_KEY=$(sha256sum <"$BENCHVM_DIR/build-gpio-sim.sh" | cut -c1-16)
if [ ! -f "$OUT/gpio-sim/gpio-sim.ko" ] || [ "$(cat "$OUT/gpio-sim/key" 2>/dev/null)" != "$GPIO_KEY" ]; then
  log "building gpio-sim.ko for $KVER"
  "$BENCHVM_DIR/build-gpio-sim.sh" "$OUT" "$KVER" >"$OUT/gpio-sim.log" 2>&1 ||
    die "gpio-sim build failed, see $OUT/gpio-sim.log: $(tail -3 "$OUT/gpio-sim.log")"
  echo "$GPIO_KEY" >"$OUT/gpio-sim/key"
fi

if [ "$BENCHVM_ARCH" = amd64 ] && [ ! -f "$OUT/vmlinux" ]; then
  # The uncompressed kernel boots through the PVH entry point, about 2 s faster than bzImage.
  sh "$OUT/src/scripts/extract-vmlinux" "$OUT/root/boot/vmlinuz-$KVER" >"$OUT/vmlinux.tmp" ||
    die "extract-vmlinux failed on vmlinuz-$KVER"
  mv "$OUT/vmlinux.tmp" "$OUT/vmlinux"
fi

log "building the initramfs"
"$BENCHVM_DIR/build-initramfs.sh" "$OUT" "$KVER" || die "initramfs build failed"
echo "$INIT_KEY" >"$OUT/ready"
echo "$OUT"

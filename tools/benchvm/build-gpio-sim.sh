#!/usr/bin/env bash
# Builds gpio-sim.ko out of tree against the unpacked Debian headers: Debian's kernel has
# GPIO_SIM unset. irq_sim is linked into the module, and since irq_to_desc is not exported
# its one call becomes generic_handle_irq (same effect for the simulated interrupts).
# Usage: build-gpio-sim.sh CACHE_DIR KERNEL_VERSION
set -euo pipefail
out=$1
kver=$2
arch=${kver##*-}
hdr=$out/root/usr/src/linux-headers-$kver
[ -f "$hdr/Makefile" ] || { echo "no headers at $hdr" >&2; exit 1; }
# The headers' Makefile includes the common tree by its installed path: point it here.
sed -i "s|^include /usr/src/|include $out/root/usr/src/|" "$hdr/Makefile"
b=$out/gpio-sim
rm -rf "$b" && mkdir -p "$b"
cp "$out/src/drivers/gpio/gpio-sim.c" "$b/gpio-sim-main.c"
cp "$out/src/drivers/gpio/gpiolib.h" "$b/"
sed 's/handle_simple_irq(irq_to_desc(\([a-z_]*\)));/generic_handle_irq(\1);/' \
  "$out/src/kernel/irq/irq_sim.c" >"$b/irq_sim.c"
grep -q 'generic_handle_irq(' "$b/irq_sim.c" || { echo "irq_sim.c: the irq_to_desc call changed" >&2; exit 1; }
printf 'obj-m := gpio-sim.o\ngpio-sim-y := gpio-sim-main.o irq_sim.o\n' >"$b/Kbuild"
if [ "$arch" = arm64 ]; then
  make -C "$hdr" M="$b" ARCH=arm64 CROSS_COMPILE=aarch64-linux-gnu- \
    DEB_BUILD_ARCH=amd64 DEB_HOST_ARCH=arm64 DEB_HOST_GNU_TYPE=aarch64-linux-gnu modules
else
  make -C "$hdr" M="$b" modules
fi
test -f "$b/gpio-sim.ko"

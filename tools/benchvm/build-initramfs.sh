#!/usr/bin/env bash
# Packs the bench VM's initramfs: busybox, /init, the kernel modules the tests need (with
# their dependencies from modules.dep) and gpio-sim.ko. The tests themselves are not in it:
# they come from the host's root over 9p. Usage: build-initramfs.sh CACHE_DIR KERNEL_VERSION
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=$1
kver=$2
mods=$out/root/lib/modules/$kver
busybox=/bin/busybox
[ -x "$out/busybox/bin/busybox" ] && busybox=$out/busybox/bin/busybox
WANT="can can-raw can-bcm can-gw can-dev vcan vxcan veth configfs sch_tbf 9p 9pnet_virtio virtio_pci"

ir=$out/initramfs
rm -rf "$ir"
mkdir -p "$ir"/{bin,sbin,dev,proc,sys,host,tmp,run,etc} "$ir/lib/modules/$kver/extra"
cp "$busybox" "$ir/bin/busybox"
cp "$here/init.sh" "$ir/init"
chmod 755 "$ir/init" "$ir/bin/busybox"

# Transitive closure over modules.dep, bounded by the number of modules asked for.
declare -A have=()
queue=()
for m in $WANT; do
  path=$(grep -E "(^|/)${m}\.ko:" "$mods/modules.dep" | head -1 | cut -d: -f1)
  [ -n "$path" ] || { echo "module $m not in $kver" >&2; exit 1; }
  queue+=("$path")
done
while [ ${#queue[@]} -gt 0 ]; do
  p=${queue[0]}
  queue=("${queue[@]:1}")
  [ -n "${have[$p]+x}" ] && continue
  have[$p]=1
  for d in $(grep -E "^${p}:" "$mods/modules.dep" | cut -d: -f2); do queue+=("$d"); done
done
for p in "${!have[@]}"; do
  mkdir -p "$ir/lib/modules/$kver/$(dirname "$p")"
  cp "$mods/$p" "$ir/lib/modules/$kver/$p"
done
cp "$out/gpio-sim/gpio-sim.ko" "$ir/lib/modules/$kver/extra/"
cp "$mods/modules.builtin" "$mods/modules.order" "$ir/lib/modules/$kver/"
"$busybox" depmod -b "$ir" "$kver" 2>/dev/null || /bin/busybox depmod -b "$ir" "$kver"

(cd "$ir" && find . | cpio -o -H newc --quiet) | lz4 -l -q -f - "$out/initrd.cpio.lz4.tmp"
mv "$out/initrd.cpio.lz4.tmp" "$out/initrd.cpio.lz4"

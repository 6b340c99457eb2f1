#!/bin/busybox sh
# /init of the bench VM. Sets up what the hardware tests need, runs the host's command in
# a chroot of the host root (9p, read-only) and prints one verdict line, then powers off:
#   vcan0   CAN FD virtual bus (mtu 72)
#   vcan1   CAN FD virtual bus for queue tests (the CAN test puts a tbf qdisc on it)
#   vcan2   classic CAN virtual bus (mtu 16)
#   gpio-sim chip labelled terrastat-sim, lines named after the product's GPIO roles
#   a second 8250 UART (x86-64: ttyS1; arm64: ttyS0 on PCI), connected to the host by QEMU
# Kernel command line: tsvm.cmd=HOST_PATH_OF_SCRIPT
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
mkdir -p /dev/pts && mount -t devpts -o ptmxmode=0666 devpts /dev/pts # ptys for serial tests
ip link set lo up # loopback UDP/TCP for replay tests

verdict() {
  echo "VM-RESULT rc=$1"
  sync
  poweroff -f
  sleep 5
}
setup_fail() {
  echo "VM-SETUP-ERROR: $*"
  verdict 125
}

cmd=$(sed -n 's/.*tsvm\.cmd=\([^ ]*\).*/\1/p' /proc/cmdline)
for m in can-raw can-bcm can-gw vcan vxcan veth configfs sch_tbf 9pnet_virtio 9p virtio_pci \
  gpio-sim; do
  modprobe "$m" || setup_fail "modprobe $m"
done

for i in 0 1; do
  ip link add dev vcan$i type vcan && ip link set vcan$i mtu 72 && ip link set up vcan$i ||
    setup_fail "vcan$i"
done
ip link add dev vcan2 type vcan && ip link set vcan2 mtu 16 && ip link set up vcan2 ||
  setup_fail "vcan2"

mount -t configfs none /sys/kernel/config || setup_fail "configfs"
sim=/sys/kernel/config/gpio-sim/terrastat
mkdir "$sim" "$sim/bank0" || setup_fail "gpio-sim configfs"
echo terrastat-sim >"$sim/bank0/label"
i=0
for name in estop_in pps_in heartbeat_out ready_out brake_ok_in horn_out spare6 spare7; do
  mkdir "$sim/bank0/line$i" && echo "$name" >"$sim/bank0/line$i/name"
  i=$((i + 1))
done
echo $i >"$sim/bank0/num_lines"
echo 1 >"$sim/live" || setup_fail "gpio-sim live"

mount -t 9p -o trans=virtio,version=9p2000.L,ro,cache=loose hostroot /host ||
  setup_fail "9p host root"
mount -o rbind /dev /host/dev && mount -t proc proc /host/proc && mount -o rbind /sys /host/sys ||
  setup_fail "chroot mounts"
mount -t tmpfs tmpfs /host/run || setup_fail "tmpfs /host/run"

[ -n "$cmd" ] || setup_fail "no tsvm.cmd= on the kernel command line"
echo "VM-READY $(uname -r) $(cat $sim/dev_name)/$(cat $sim/bank0/chip_name)"
cp /bin/busybox /host/run/busybox || setup_fail "busybox into /host/run"
mkdir -p /host/run/tmp # the host root is read-only: temporary files go to the guest's RAM
uart=/dev/ttyS1                         # x86-64: the second ISA 8250
[ "$(uname -m)" = aarch64 ] && uart=/dev/ttyS0 # arm64 virt: a PCI 16550 (console is PL011)
chroot /host /run/busybox env -i PATH=/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin HOME=/root \
  TMPDIR=/run/tmp TERRASTAT_IN_BENCHVM=1 TERRASTAT_BENCHVM_UART_DEV=$uart /run/busybox sh "$cmd"
verdict $?

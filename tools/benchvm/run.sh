#!/usr/bin/env bash
# Boots the bench VM (building it first if needed) and runs one host command inside it,
# against the guest's kernel: the host root is the guest's /host (9p, read-only) and the
# command runs chrooted there, in the current directory. Prints the guest console, then the
# verdict line `VM-RESULT rc=N`, and exits with N (124: no verdict before the timeout).
# Usage: tools/benchvm/run.sh [--timeout SECONDS] [--] COMMAND [ARG...]
# Env: TERRASTAT_BENCHVM_TIMEOUT (default 120), TERRASTAT_BENCHVM_UART (QEMU chardev for the
# second UART; default: UDP to itself on 127.0.0.1, so the guest reads back what it sends),
# TERRASTAT_BENCHVM_SMP (guest CPUs, default 1; the HIL test takes 2: one for the firmware's
# real-time tasks, one for the harness that stands for the sensors). The guest also has a
# lossless null-modem pair of 8250s, named to the command in TERRASTAT_BENCHVM_PAIR (A:B).
source "$(dirname "$0")/common.sh"

timeout_s=${TERRASTAT_BENCHVM_TIMEOUT:-120}
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s=$2; shift 2 ;;
    --) shift; break ;;
    -h | --help) sed -n '2,11p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || die "usage: run.sh [--timeout S] [--] COMMAND [ARG...]"

img=$("$BENCHVM_DIR/build.sh") || exit 1
work=$(mktemp -d "${TMPDIR:-/tmp}/benchvm.XXXXXX")
trap 'rm -rf "$work"' EXIT
chmod 755 "$work"

quote() { printf "'%s' " "${1//\'/\'\\\'\'}"; }
{
  printf 'cd %s || exit 126\n' "$(quote "$PWD")"
  echo "export OPENBLAS_NUM_THREADS=1"
  # The null-modem pair's two ends, as the guest names them (the PCI 16550s come after the
  # ISA ports on x86-64 and after the first PCI one on arm64): bytes written to one arrive
  # at the other, none dropped.
  if [ "$BENCHVM_ARCH" = amd64 ]; then
    echo "export TERRASTAT_BENCHVM_PAIR=/dev/ttyS2:/dev/ttyS3"
  else
    echo "export TERRASTAT_BENCHVM_PAIR=/dev/ttyS1:/dev/ttyS2"
  fi
  for v in TERRASTAT_SHARED_DATA CATCH_CONFIG_COLOUR; do
    [ -n "${!v:-}" ] && printf 'export %s=%s\n' "$v" "$(quote "${!v}")"
  done
  for a in "$@"; do quote "$a"; done
  echo
} >"$work/cmd.sh"

# boot_once PORT: one boot with the second UART looped through UDP port PORT.
boot_once() {
  local port=$1 uart
  uart=${TERRASTAT_BENCHVM_UART:-udp:127.0.0.1:$port@127.0.0.1:$port}
  local append="console=$BENCHVM_CONSOLE panic=-1 quiet tsvm.cmd=$work/cmd.sh"
  local common=(-m 512 -smp "${TERRASTAT_BENCHVM_SMP:-1}" -nographic -no-reboot -nodefaults -no-user-config
    -initrd "$img/initrd.cpio.lz4" -append "$append"
    -virtfs local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap)
  # A null-modem pair of PCI 16550s joined by a TCP socket inside QEMU: unlike the UDP
  # loop, a stream chardev only takes what the receiving FIFO has room for and holds the
  # rest in the socket, so nothing is dropped while the guest is slow to drain (the HIL's
  # INS line, docs/benchvm.md).
  local pair=(-chardev "socket,id=nm0,host=127.0.0.1,port=$((port + 1)),server=on,wait=off"
    -device pci-serial,chardev=nm0
    -chardev "socket,id=nm1,host=127.0.0.1,port=$((port + 1)),reconnect=1"
    -device pci-serial,chardev=nm1)
  local qemu
  if [ "$BENCHVM_ARCH" = amd64 ]; then
    qemu=(qemu-system-x86_64 -M pc -accel tcg -cpu max -kernel "$img/vmlinux"
      -serial stdio -serial "$uart" "${pair[@]}")
  else
    # virt has one PL011 (the console); the second UART is a PCI 16550, a real 8250 (ttyS0).
    # TERRASTAT_BENCHVM_UART here is a -chardev backend without id (e.g. pty, file,path=X).
    uart=${TERRASTAT_BENCHVM_UART:-udp,host=127.0.0.1,port=$port,localaddr=127.0.0.1,localport=$port}
    qemu=(qemu-system-aarch64 -M virt -accel tcg -cpu cortex-a57 -kernel "$img/root/boot/vmlinuz-"*
      -serial stdio -chardev "$uart,id=uart1" -device pci-serial,chardev=uart1 "${pair[@]}")
  fi
  set +e
  timeout -k 5 "$timeout_s" "${qemu[@]}" "${common[@]}" </dev/null 2>"$work/qemu.err" |
    tr -d '\r' | tee "$work/console.log"
  qrc=${PIPESTATUS[0]}
  set -e
}

start=$(date +%s%N)
# A random UDP port can be taken by another VM booting at the same moment: try another.
for attempt in 1 2 3; do
  boot_once $((20000 + RANDOM % 40000))
  grep -q 'Address already in use' "$work/qemu.err" && [ ! -s "$work/console.log" ] || break
  echo "benchvm: UART port taken, retrying (attempt $attempt)" >&2
done
ms=$((($(date +%s%N) - start) / 1000000))
rc=$(sed -n 's/^VM-RESULT rc=\([0-9]*\).*/\1/p' "$work/console.log" | tail -1)
if [ -z "$rc" ]; then
  [ -s "$work/qemu.err" ] && sed 's/^/qemu: /' "$work/qemu.err" >&2
  if [ "$qrc" -eq 124 ]; then
    echo "benchvm: no verdict within ${timeout_s}s: the VM hung (timeout)" >&2
    rc=124
  else
    echo "benchvm: the VM stopped without a verdict (qemu exit $qrc)" >&2
    rc=125
  fi
  echo "VM-RESULT rc=$rc"
fi
echo "benchvm: $BENCHVM_ARCH guest, $((ms / 1000)).$(printf %03d $((ms % 1000)))s, rc=$rc" >&2
exit "$rc"

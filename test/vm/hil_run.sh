#!/usr/bin/env bash
# The HIL test (docs/hil.md): the simulated drives written on the host (hil_drive, at the
# present time: a 6 m one for every scenario, an 18 m one for the 5 s INS silence), then
# one bench-VM boot running vm_hil_tests against them. The drive goes next
# to the test binary, where the guest (the host root over 9p) reads it.
# Usage: hil_run.sh HIL_DRIVE VM_HIL_TESTS BENCHVM_DIR [CATCH ARGS...]
set -euo pipefail
gen=$1 tests=$2 benchvm=$3
shift 3
dir=$(dirname "$tests")/hil-drive
# A cross build (test/vm/CMakeLists.txt): the drive is input, not the system under test, so
# a native hil_drive writes it where one is built (TERRASTAT_HIL_HOST_DRIVE: seconds);
# otherwise the cross-built one runs through the build's emulator
# (TERRASTAT_HIL_DRIVE_EMULATOR, e.g. qemu-aarch64 -L ...: about 2.5 min on the 2-core host).
if [ -n "${TERRASTAT_HIL_HOST_DRIVE:-}" ] && [ -x "$TERRASTAT_HIL_HOST_DRIVE" ]; then
  echo "hil_run: the drive from the build host's $TERRASTAT_HIL_HOST_DRIVE"
  "$TERRASTAT_HIL_HOST_DRIVE" "$dir" 6.0 50
  "$TERRASTAT_HIL_HOST_DRIVE" "$dir-long" 18.0 50
else
  # shellcheck disable=SC2086 # a command and its arguments, split on purpose
  ${TERRASTAT_HIL_DRIVE_EMULATOR:-} "$gen" "$dir" 6.0 50
  # shellcheck disable=SC2086
  ${TERRASTAT_HIL_DRIVE_EMULATOR:-} "$gen" "$dir-long" 18.0 50
fi
# Two guest CPUs: terrastatd's real-time tasks pinned to CPU 0, the harness (the sensors and
# the bus's other nodes, their own hardware on a bench) free on CPU 1.
export TERRASTAT_BENCHVM_SMP=2
exec "$benchvm/run.sh" --timeout 420 -- "$tests" --use-colour no "$@"

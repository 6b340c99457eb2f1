#!/usr/bin/env bash
# The HIL test (docs/hil.md): the simulated drive written on the host (hil_drive, at the
# present time), then one bench-VM boot running vm_hil_tests against it. The drive goes next
# to the test binary, where the guest (the host root over 9p) reads it.
# Usage: hil_run.sh HIL_DRIVE VM_HIL_TESTS BENCHVM_DIR [CATCH ARGS...]
set -euo pipefail
gen=$1 tests=$2 benchvm=$3
shift 3
dir=$(dirname "$tests")/hil-drive
"$gen" "$dir" 6.0 50
# Two guest CPUs: terrastatd's real-time tasks pinned to CPU 0, the harness (the sensors and
# the bus's other nodes, their own hardware on a bench) free on CPU 1.
export TERRASTAT_BENCHVM_SMP=2
exec "$benchvm/run.sh" --timeout 420 -- "$tests" --use-colour no "$@"

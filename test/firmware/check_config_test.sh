#!/usr/bin/env bash
# terrastatd --check-config on the [lidar] receive keys and the [ins] transport keys: every
# bad address, port, interface name or INS source is refused with exit 2 and the key's name
# on stderr, before anything runs; the shipped file and a valid ECU-style section pass (the controls: a checker that
# refused everything would fail them).
# Usage: check_config_test.sh TERRASTATD CONFIG
set -euo pipefail
daemon=$1 shipped=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0

# The shipped file with its [$section] section (lidar unless set) replaced by the lines given.
section=lidar
with_lidar() {
  sed "/^\\[$section\\]/,/^\\[/{/^\\[$section\\]/d;/^\\[/!d}" "$shipped" > "$dir/c.toml"
  printf '\n[%s]\n' "$section" >> "$dir/c.toml"
  printf '%s\n' "$@" >> "$dir/c.toml"
}

expect() {  # expect STATUS TEXT LINE...
  local want=$1 text=$2 got=0
  shift 2
  with_lidar "$@"
  "$daemon" --config "$dir/c.toml" --check-config > "$dir/out" 2> "$dir/err" || got=$?
  if [ "$got" -ne "$want" ] || ! grep -qF -- "$text" "$dir/err" "$dir/out"; then
    echo "FAIL: [$*]: exit $got (want $want), output:"; cat "$dir/out" "$dir/err"
    fail=1
  else
    echo "ok: [$*] -> $got"
  fi
}

"$daemon" --config "$shipped" --check-config > /dev/null || { echo "FAIL: shipped file"; fail=1; }
expect 0 "configuration valid" 'address = "192.168.1.77"' 'interface = "eth1"' \
  'sensor_address = "192.168.1.201"' 'data_port = 2368' 'position_port = 8308'
expect 0 "configuration valid" 'data_port = 1' 'position_port = 65535'
expect 2 "lidar.data_port must be in 1..65535" 'data_port = 0'
expect 2 "lidar.data_port must be in 1..65535" 'data_port = 65536'
expect 2 "lidar.position_port must be in 1..65535" 'position_port = 100000'
expect 2 "must differ" 'data_port = 2368' 'position_port = 2368'
expect 2 "'192.168.1.300' is not an IPv4 address" 'address = "192.168.1.300"'
expect 2 "sensor_address 'sensor' is not an IPv4 address" 'sensor_address = "sensor"'
expect 2 "lidar.interface must be" 'interface = "eth0:1"'
expect 2 "lidar.interface must be" 'interface = "a-name-of-16-byt"'
expect 2 "unknown key 'bind_ip'" 'bind_ip = "10.0.0.1"'
section=ins
expect 0 "configuration valid" 'source = "can"' 'can_interface = "vcan0"'
expect 0 "configuration valid" 'source = "serial"' 'device = "/dev/ttyUSB0"'
expect 2 "ins.source must be" 'source = "usb"'
expect 2 "ins.can_interface must be" 'source = "can"' 'can_interface = ""'
expect 2 "ins.can_interface must be" 'can_interface = "can0:1"'
expect 2 "ins.can_interface must be" 'can_interface = "a-name-of-16-byt"'
exit $fail

#!/bin/sh
# terrastat audit on good and bad logs and options: exit codes, messages, and that
# outputs stay inside --png and never harm an existing file.
# usage: audit_cli_test.sh TERRASTAT FIXTURES_BINARY WORKDIR
set -u
T=$1
FIX=$2
W=$3
rm -rf "$W"
mkdir -p "$W/logs" || exit 1
"$FIX" "$W/logs" || { echo "fixtures failed"; exit 1; }
fails=0
# expect CODE PATTERN -- ARGS...: runs terrastat audit ARGS, checks the exit code and that
# PATTERN (grep -E) occurs in stdout+stderr; PATTERN '!X' means X must not occur.
expect() {
  code=$1
  pat=$2
  shift 3
  out=$("$T" audit "$@" 2>&1)
  got=$?
  ok=1
  [ "$got" -eq "$code" ] || ok=0
  case $pat in
    !*) printf '%s' "$out" | grep -Eq -- "${pat#!}" && ok=0 ;;
    *) printf '%s' "$out" | grep -Eq -- "$pat" || ok=0 ;;
  esac
  if [ $ok -eq 1 ]; then
    echo "ok   [$got] audit $*"
  else
    echo "FAIL [$got, want $code, pattern '$pat'] audit $*"
    printf '%s\n' "$out" | sed 's/^/    /'
    fails=$((fails + 1))
  fi
}
L=$W/logs
expect 0 'verdict: PASS' -- "$L/good.tslog"
expect 0 'Liu-Layland: U = 0.2000, bound' -- "$L/good.tslog"
expect 0 'the test does not apply \(task b has D < T\)' -- "$L/dlt.tslog"
expect 0 '!Liu-Layland.*: schedulable' -- "$L/dlt.tslog"
expect 0 'does not apply \(blocking B > 0\)' -- "$L/good.tslog" --blocking-us 10
expect 1 'task late never ran' -- "$L/never.tslog"
expect 1 'budget overruns observed' -- "$L/overrun.tslog"
# Bad input: exit 1 with a clear message, no crash (it used to throw std::__ios_failure).
expect 1 'is a directory, not an audit log' -- "$L"
expect 1 'cannot open: No such file' -- "$L/missing.tslog"
# The first 4 KiB of an executable (the whole binary outgrows the size bound under ASan).
head -c 4096 "$FIX" > "$W/elf.bin"
expect 1 'not a terrastat audit log \(bad magic\)' -- "$W/elf.bin"
expect 1 'file too short' -- /etc/hostname
# Usage errors: exit 2, the option named.
expect 2 '--blocking-us expects microseconds' -- "$L/good.tslog" --blocking-us 1e308
expect 2 '--blocking-us expects microseconds' -- "$L/good.tslog" --blocking-us -1
expect 2 '--blocking-us expects microseconds' -- "$L/good.tslog" --blocking-us nan
expect 2 '--blocking-us expects microseconds' -- "$L/good.tslog" --blocking-us 5x
expect 2 'expected exactly one LOG' --
# PNG names from task names cannot escape --png, and are written whole.
mkdir -p "$W/png"
expect 0 'wrote .*/png/00-___escaped.png' -- "$L/escape.tslog" --png "$W/png"
if [ -e "$W/escaped.png" ] || [ -e "$W/escaped" ] || [ "$(ls -A "$W/png")" != "00-___escaped.png" ]; then
  echo "FAIL: --png wrote outside its folder or left other files:"; ls -la "$W" "$W/png"
  fails=$((fails + 1))
fi
tail -c 8 "$W/png/00-___escaped.png" | od -An -c | grep -q 'E   N   D' ||
  { echo "FAIL: PNG not complete"; fails=$((fails + 1)); }
# --png onto an existing regular file: exit 1, the file untouched.
echo keep > "$W/file"
expect 1 'cannot create the folder' -- "$L/good.tslog" --png "$W/file"
[ "$(cat "$W/file")" = keep ] || { echo "FAIL: existing file harmed"; fails=$((fails + 1)); }
# A FIFO where a PNG goes: refused (rename would replace it), the FIFO left as it was.
mkdir -p "$W/fifo" && mkfifo "$W/fifo/00-a.png"
expect 1 'is a FIFO, not a regular file' -- "$L/good.tslog" --png "$W/fifo"
[ -p "$W/fifo/00-a.png" ] || { echo "FAIL: the FIFO was replaced"; fails=$((fails + 1)); }
# An unwritable folder (not for root, who may write anywhere): exit 1, nothing left.
if [ "$(id -u)" -ne 0 ]; then
  mkdir -p "$W/ro" && chmod 500 "$W/ro"
  expect 1 'cannot write' -- "$L/good.tslog" --png "$W/ro"
  chmod 700 "$W/ro"
fi
# A full disk: nothing partial renamed into place (a prior good PNG is kept whole).
if [ -w /dev/full ] && command -v prlimit >/dev/null 2>&1; then
  mkdir -p "$W/full"
  "$T" audit "$L/good.tslog" --png "$W/full" >/dev/null 2>&1
  cp "$W/full/00-a.png" "$W/a.before"
  # SIGXFSZ ignored (inherited through exec), so the write fails with EFBIG as on a full
  # disk instead of killing the process.
  sh -c 'trap "" XFSZ; exec prlimit --fsize=1000 "$@"' sh "$T" audit "$L/good.tslog" \
    --png "$W/full" >/dev/null 2>&1
  code=$?
  if [ $code -eq 0 ] || ! cmp -s "$W/full/00-a.png" "$W/a.before" ||
     ls -A "$W/full" | grep -q tmp; then
    echo "FAIL: file-size limit: exit $code, existing PNG changed or temporary left"
    ls -la "$W/full"
    fails=$((fails + 1))
  else
    echo "ok   [$code] audit --png under a 1000-byte file-size limit: existing PNG kept"
  fi
  # A temporary left by a killed run (a PID that cannot exist) is cleaned on the next run.
  : > "$W/full/00-a.png.tmp.99999999"
  "$T" audit "$L/good.tslog" --png "$W/full" >/dev/null 2>&1
  if [ -e "$W/full/00-a.png.tmp.99999999" ]; then
    echo "FAIL: stale temporary not removed"; fails=$((fails + 1))
  else
    echo "ok   stale temporary from a killed run removed"
  fi
fi
rm -rf "$W"
echo "$fails failures"
[ $fails -eq 0 ]

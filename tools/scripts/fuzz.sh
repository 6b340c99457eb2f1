#!/usr/bin/env bash
# Runs every libFuzzer target (fuzz preset: clang, ASan + UBSan) on seed corpora built from
# ../shared/data at run time (tools/scripts/fuzz-seeds.py), for a time or a number of
# executions each, niced, one after another. Findings go to build/fuzz/findings/<target>/;
# each target's last lines of libFuzzer statistics go to build/fuzz/findings/summary.txt.
# Inputs a run adds are kept in build/fuzz/campaign/<target>/, so the next run continues
# the campaign from them (delete that folder to start over, e.g. after a format change).
#
#   tools/scripts/fuzz.sh --time 60            # 60 s per target
#   tools/scripts/fuzz.sh --runs 10000000      # the long run of docs/fuzzing.md
#   tools/scripts/fuzz.sh --runs 1000000 ins_fuzz config_fuzz   # some targets only
#   FUZZ_PARALLEL=1 tools/scripts/fuzz.sh --time 3600   # all targets at once (shared CPU)
# A limit of both kinds: --runs N --time S (whichever comes first).
set -euo pipefail
cd "$(dirname "$0")/../.."
limit=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) limit+=(-max_total_time="$2"); shift 2 ;;
    --runs) limit+=(-runs="$2"); shift 2 ;;
    *) break ;;
  esac
done
[ ${#limit[@]} -gt 0 ] || limit=(-max_total_time=60)
data=${TERRASTAT_DATA:-../shared/data}
build=build/fuzz
cmake --preset fuzz -DTERRASTAT_TEST_AREAS=fuzz >/dev/null
cmake --build --preset fuzz -j"${JOBS:-2}"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cd test/fuzz && ls ./*_fuzz.cpp | sed 's|^\./||; s|\.cpp$||')
fi
corpus=$build/corpus
# The binaries run from a copy, so a rebuild of the preset (the CI stage) during a long run
# neither replaces a running executable nor changes the code under test half-way.
bin=$build/run-bin/$$
mkdir -p "$bin"
trap 'rm -rf "$bin"' EXIT
for t in "${targets[@]}"; do cp "$build/test/fuzz/$t" "$bin/"; done
mkdir -p "$corpus/made" "$build/findings"
# A small sequence and map files for the file-format targets, from the release tool.
tool=build/release/tools/terrastat/terrastat
if [ -x "$tool" ] && [ ! -e "$corpus/made/seed.tsq" ]; then
  "$tool" simulate --length 0.1 --out "$corpus/made/seed.tsq" --quiet >/dev/null || true
  # A 3 m map (7 KiB, 628 returns mapped) rather than 8 m (51 KiB): every input costs its
  # length in each execution, and the loaders see the same structure either way.
  "$tool" replay "$corpus/made/seed.tsq" --extent 3 --out "$corpus/made" --quiet >/dev/null || true
fi
python3 tools/scripts/fuzz-seeds.py "$data" . "$corpus"
declare -A max_len=([velodyne_fuzz]=1300 [ins_fuzz]=8192 [calibration_fuzz]=65536
                    [config_fuzz]=8192 [map_file_fuzz]=65536 [sequence_fuzz]=65536
                    [can_ins_fuzz]=2048 [audit_log_fuzz]=16384)
summary=${FUZZ_SUMMARY:-$build/findings/summary.txt}
: >"$summary"

run_target() {
  local t=$1 out=$build/findings/$1 work=$build/campaign/$1 rc before
  mkdir -p "$out" "$corpus/$t" "$work"  # the seed folder stays as built
  before=$(find "$work" -type f | wc -l)
  set +e
  LSAN_OPTIONS=suppressions=$PWD/test/fuzz/lsan.supp:print_suppressions=0 OPENBLAS_NUM_THREADS=1 \
    nice -n 19 "$bin/$t" "${limit[@]}" -max_len="${max_len[$t]:-4096}" \
    -print_final_stats=1 -artifact_prefix="$out/" -rss_limit_mb=2048 "$work" "$corpus/$t" \
    >"$out/log.txt" 2>&1
  rc=$?
  set -e
  {
    echo "== $t"
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|Done|==[0-9]+==ERROR|SUMMARY)" \
      "$out/log.txt" || true
    echo "exit $rc, campaign corpus $before -> $(find "$work" -type f | wc -l) inputs"
  } >"$out/summary.txt"
  return $rc
}

status=0
pids=()
for t in "${targets[@]}"; do
  if [ -n "${FUZZ_PARALLEL:-}" ]; then
    run_target "$t" &
    pids+=($!)
  else
    run_target "$t" || status=1
    cat "$build/findings/$t/summary.txt" | tee -a "$summary"
  fi
done
for i in "${!pids[@]}"; do
  wait "${pids[$i]}" || status=1
  cat "$build/findings/${targets[$i]}/summary.txt" | tee -a "$summary"
done
exit $status

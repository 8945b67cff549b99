#!/usr/bin/env bash
# Fuzzes every place outside bytes enter graspd (docs/fuzzing.md): builds the fuzz preset (clang,
# libFuzzer, ASan + UBSan) and runs each harness SECONDS seconds (default 60) from its seed corpus
# (fuzz/corpus/<harness>), the inputs found earlier (build/fuzz/corpus/<harness>) and the inputs
# that once crashed it (fuzz/regressions/<harness>). A crash, leak, UBSan report, timeout or
# out-of-memory leaves its input in build/fuzz/crashes/<harness>/ and makes the script fail.
#
#   scripts/fuzz.sh [SECONDS] [HARNESS...]     e.g. scripts/fuzz.sh 600 depth_frame ros2_frame
#
# GRASPD_FUZZ_JOBS=N runs N harnesses at a time (default 1); GRASPD_FUZZ_RUNS=N stops a harness
# after N executions if that comes before SECONDS (e.g. 10000000); GRASPD_SKIP_DEPS=1 skips apt.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
all=(depth_frame ros2_frame config camera_json depth_image mesh ply object_urdf)
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=("${all[@]}")
for h in "${harnesses[@]}"; do
  [[ " ${all[*]} " == *" $h "* ]] || { echo "fuzz.sh: no harness '$h' (harnesses: ${all[*]})" >&2; exit 2; }
done

[ "${GRASPD_SKIP_DEPS:-0}" = "1" ] || ./deploy/install-deps.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

out=build/fuzz
mkdir -p "$out/logs"
run_one() {
  local h=$1 seconds=$2 out=$3
  mkdir -p "$out/corpus/$h" "$out/crashes/$h"
  local seeds=(fuzz/corpus/"$h")
  [ -d fuzz/regressions/"$h" ] && seeds+=(fuzz/regressions/"$h")
  # The first folder collects what the fuzzer finds; the others are read only.
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 LSAN_OPTIONS=suppressions=tests/lsan.supp \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$out/bin/graspd-fuzz-$h" -max_total_time="$seconds" -runs="${GRASPD_FUZZ_RUNS:--1}" \
      -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
      -print_final_stats=1 -artifact_prefix="$out/crashes/$h/" "$out/corpus/$h" "${seeds[@]}" \
      >"$out/logs/$h.log" 2>&1
}
export -f run_one

echo "fuzz.sh: ${#harnesses[@]} harnesses, ${seconds} s each, ${GRASPD_FUZZ_JOBS:-1} at a time; logs in $out/logs"
failed=0
printf '%s\n' "${harnesses[@]}" | xargs -P "${GRASPD_FUZZ_JOBS:-1}" -I{} bash -c 'run_one {} '"$seconds $out"' || true'

printf '%-12s %14s %10s %8s %8s\n' harness executions "exec/s" corpus crashes
for h in "${harnesses[@]}"; do
  log="$out/logs/$h.log"
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  rate=$(grep -o 'exec/s: [0-9]*' "$log" | tail -1 | awk '{print $2}')
  corpus=$(find "$out/corpus/$h" -type f | wc -l)
  crashes=$(find "$out/crashes/$h" -type f | wc -l)
  printf '%-12s %14s %10s %8s %8s\n' "$h" "${runs:-?}" "${rate:-?}" "$corpus" "$crashes"
  if [ "$crashes" -gt 0 ] || ! grep -q 'Done [0-9]* runs' "$log"; then
    failed=1
    echo "  $h: see $log and $out/crashes/$h/" >&2
  fi
done
exit $failed

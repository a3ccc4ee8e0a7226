#!/usr/bin/env bash
# Runs every libFuzzer harness of fuzz/ (fuzz/<name>_fuzzer.cpp) for SECONDS seconds each (default
# 60), starting from its seed corpus fuzz/corpus/<name>/, and fails if any harness finds a crash, a
# leak, a timeout or a sanitizer report. Builds the harnesses first with the `sanitize` preset
# (clang 14: AddressSanitizer, UndefinedBehaviorSanitizer and libFuzzer's coverage in everything,
# the harnesses linked with -fsanitize=fuzzer). New inputs go to a scratch folder, never into the
# repository; a crashing input is kept as build/sanitize/fuzz-artifacts/<name>-crash-* (turn it
# into a regression test in tests/experiment/fuzz_regression_test.cpp).
#
#   scripts/fuzz.sh [SECONDS]        (make fuzz FUZZ_SECONDS=N)
set -uo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
jobs=${JOBS:-2}

scripts/ensure-deps.sh sanitize || exit 1
[[ -f build/sanitize/build.ninja ]] || cmake --preset sanitize >/dev/null || exit 1
harnesses=()
for source in fuzz/*_fuzzer.cpp; do harnesses+=("$(basename "$source" .cpp)"); done
cmake --build --preset sanitize -j "$jobs" --target "${harnesses[@]}" || exit 1

artifacts=build/sanitize/fuzz-artifacts
mkdir -p "$artifacts"
failed=0
total=0
for source in fuzz/*_fuzzer.cpp; do
  name=$(basename "$source" _fuzzer.cpp)
  scratch=$(mktemp -d)
  log=$artifacts/$name.log
  start=$(date +%s)
  # -close_fd_mask=1: the harness's standard output (help texts) is dropped; reports still appear.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "build/sanitize/fuzz/${name}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
    -print_final_stats=1 -close_fd_mask=1 -artifact_prefix="$artifacts/$name-" \
    "$scratch" "fuzz/corpus/$name" >"$log" 2>&1
  status=$?
  elapsed=$(( $(date +%s) - start ))
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  executions=${executions:-0}
  total=$(( total + executions ))
  if [[ $status -eq 0 ]]; then
    echo "fuzz: $name: $executions executions in ${elapsed} s, no findings"
  else
    echo "fuzz: $name: FAILED (exit status $status) after $executions executions; log: $log" >&2
    grep -E "ERROR|SUMMARY|Test unit written|invariant|deadly|timeout|leak" "$log" | head -n 20 >&2
    failed=1
  fi
  rm -rf "$scratch"
done
echo "fuzz: $total executions in all"
exit $failed

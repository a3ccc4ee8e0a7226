#!/usr/bin/env bash
# The sanitizer and fuzzing stages of CI, one command per stage, each timed. .ci/run calls them.
#
#   scripts/ci-stages.sh asan-tests     the whole test suite built with AddressSanitizer and
#                                       UndefinedBehaviorSanitizer (the `asan` preset; tests and the
#                                       program only, no benchmarks)
#   scripts/ci-stages.sh asan-runs      whole runs of every policy, the radio alone, a small sweep and
#                                       its export with the sanitized program
#   scripts/ci-stages.sh clang-fingerprints
#                                       the library and its core and sim tests built with clang 14
#                                       (the `clang` preset): the golden fingerprints and the
#                                       deterministic maths' known answers must come out as with g++
#   scripts/ci-stages.sh fuzz [SECONDS] every fuzz harness for SECONDS (default 60) each
#   scripts/ci-stages.sh all [SECONDS]  all four
#
# A stage fails on any test failure, sanitizer report (the sanitized build aborts on the first
# one), leak, fuzz crash or timeout. JOBS (default 2) sets the build's parallelism.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

timed() {
  local stage=$1
  shift
  local start=$SECONDS
  "$@"
  echo "ci-stages: $stage took $(( SECONDS - start )) s"
}

asan_build() {
  scripts/ensure-deps.sh
  [[ -f build/asan/build.ninja ]] || cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
}

asan_tests() {
  asan_build
  ctest --preset asan
}

asan_runs() {
  asan_build
  local program=build/asan/apps/mcswarm/mcswarm
  local work
  work=$(mktemp -d)
  trap 'rm -rf "$work"; trap - RETURN' RETURN
  for policy in none constant half mixed; do
    "$program" run --policy "$policy" --k 0.25 --seed 3 --out "$work/$policy.csv" -q
  done
  "$program" run --policy mc --k 1 --seed 47 --snapshot 95 --svg "$work/map.svg" --map-csv "$work/map.csv" -q
  "$program" run --set radio.link.model=unit-disc --set radio.mac.protocol=naive-broadcast --duration 300 -q
  # Every other link model and protocol, and the predictive policy, for two simulated minutes.
  "$program" run --set radio.link.model=log-distance --duration 120 -q
  "$program" run --set explorer.cohesion=predictive --duration 120 -q
  "$program" run --set radio.link.model=obstacle --set radio.mac.protocol=airtight --duration 120 -q
  "$program" run --set radio.link.model=gilbert-elliott --set radio.mac.protocol=flooding --duration 120 -q
  "$program" run --set radio.link.model=trace --duration 120 --trace "$work/run.trace" -q
  "$program" view "$work/run.trace" --out "$work/run.html" >/dev/null
  "$program" analyse --nodes 10 --spacing 0.5 --k 0.5 >/dev/null
  "$program" radio --nodes 10 --spacing 0.5 --k 0.5 --duration 60 --csv "$work/radio.csv" >/dev/null
  "$program" sweep --db "$work/study.sqlite" --arenas 2 --duration 120 --jobs "$jobs"
  "$program" export --db "$work/study.sqlite" --csv "$work/csv"
  "$program" config show >/dev/null
  "$program" list >/dev/null
}

# Not the whole suite (`make test-clang` runs that): the tests that pin results bit for bit.
clang_fingerprints() {
  scripts/ensure-deps.sh
  [[ -f build/clang/build.ninja ]] || cmake --preset clang -DMCSWARM_PYTHON=OFF >/dev/null
  cmake --build --preset clang -j "$jobs" --target core_tests sim_tests
  build/clang/tests/core_tests --gtest_brief=1
  build/clang/tests/sim_tests --gtest_brief=1
}

case "${1:-all}" in
  asan-tests) timed asan-tests asan_tests ;;
  asan-runs) timed asan-runs asan_runs ;;
  clang-fingerprints) timed clang-fingerprints clang_fingerprints ;;
  fuzz) timed fuzz scripts/fuzz.sh "${2:-60}" ;;
  all)
    timed asan-tests asan_tests
    timed asan-runs asan_runs
    timed clang-fingerprints clang_fingerprints
    timed fuzz scripts/fuzz.sh "${2:-60}"
    ;;
  *)
    echo "usage: scripts/ci-stages.sh asan-tests|asan-runs|clang-fingerprints|fuzz [SECONDS]|all [SECONDS]" >&2
    exit 2
    ;;
esac

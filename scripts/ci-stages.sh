#!/usr/bin/env bash
# The sanitizer and fuzzing stages of CI, one command per stage, each timed. .ci/run calls them.
# All three use one build, the `sanitize` preset: clang 14 with AddressSanitizer,
# UndefinedBehaviorSanitizer and libFuzzer's coverage, tests, program and fuzz harnesses (no
# benchmarks, no Python module). Being a clang build, its test suite is also the check that the
# golden fingerprints and the deterministic maths' known answers do not depend on the compiler.
#
#   scripts/ci-stages.sh sanitize-tests  the whole test suite (but the browser viewer's tests)
#   scripts/ci-stages.sh sanitize-runs   whole runs of every policy, link model and protocol, the
#                                        radio alone, the analysis, a small sweep and its export
#                                        with the sanitized program
#   scripts/ci-stages.sh fuzz [SECONDS]  every fuzz harness for SECONDS (default 60) each
#   scripts/ci-stages.sh all [SECONDS]   all three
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

sanitize_build() {
  scripts/ensure-deps.sh sanitize
  [[ -f build/sanitize/build.ninja ]] || cmake --preset sanitize >/dev/null
  cmake --build --preset sanitize -j "$jobs"
}

sanitize_tests() {
  sanitize_build
  ctest --preset sanitize
}

sanitize_runs() {
  sanitize_build
  local program=build/sanitize/apps/mcswarm/mcswarm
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

case "${1:-all}" in
  sanitize-tests) timed sanitize-tests sanitize_tests ;;
  sanitize-runs) timed sanitize-runs sanitize_runs ;;
  fuzz) timed fuzz scripts/fuzz.sh "${2:-60}" ;;
  all)
    timed sanitize-tests sanitize_tests
    timed sanitize-runs sanitize_runs
    timed fuzz scripts/fuzz.sh "${2:-60}"
    ;;
  *)
    echo "usage: scripts/ci-stages.sh sanitize-tests|sanitize-runs|fuzz [SECONDS]|all [SECONDS]" >&2
    exit 2
    ;;
esac

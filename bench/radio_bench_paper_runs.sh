#!/usr/bin/env bash
# The paper's configuration against a reference binary: byte-identical results and whole-run speed.
#
# Usage: bench/radio_bench_paper_runs.sh REFERENCE_MCSWARM [CANDIDATE_MCSWARM] [REPEATS]
#   (candidate default: build/release/apps/mcswarm/mcswarm; repeats default: 5)
#
# 1. Identity: `mcswarm run` of each cohesion policy (none, constant, half, mixed) at k = 1/4 and
#    k = 1, seeds 1 and 7, 1200 s, with both binaries; the per-second CSVs must be equal byte for
#    byte (exit status 1 and the differing runs named otherwise).
# 2. Speed: the mixed policy at k = 1/4, seeds 1..4, 1200 s, run REPEATS times with each binary,
#    alternating so that load drifts hit both alike; prints the median CPU time (user + sys) of
#    each and the ratio candidate / reference. CPU time rather than wall time because the machine
#    may be shared; run it on an idle machine for wall-time figures.
set -euo pipefail

reference=${1:?usage: $0 REFERENCE_MCSWARM [CANDIDATE_MCSWARM] [REPEATS]}
candidate=${2:-build/release/apps/mcswarm/mcswarm}
repeats=${3:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

different=0
for policy in none constant half mixed; do
  for k in 0.25 1; do
    for seed in 1 7; do
      "$reference" run --policy "$policy" --k "$k" --seed "$seed" --out "$work/ref.csv" -q
      "$candidate" run --policy "$policy" --k "$k" --seed "$seed" --out "$work/new.csv" -q
      if cmp -s "$work/ref.csv" "$work/new.csv"; then
        echo "identical: policy=$policy k=$k seed=$seed"
      else
        echo "DIFFERENT: policy=$policy k=$k seed=$seed"
        different=1
      fi
    done
  done
done

# CPU seconds (user + sys, microsecond resolution) of four 1200 s runs (seeds 1..4).
cpu_seconds() {
  /usr/bin/python3 - "$1" "$work/t.csv" <<'PY'
import resource, subprocess, sys
for seed in range(1, 5):
    subprocess.run([sys.argv[1], "run", "--policy", "mixed", "--k", "0.25", "--seed", str(seed),
                    "--out", sys.argv[2], "-q"], check=True)
usage = resource.getrusage(resource.RUSAGE_CHILDREN)
print(f"{usage.ru_utime + usage.ru_stime:.4f}")
PY
}
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

: >"$work/ref_times"
: >"$work/new_times"
for ((i = 0; i < repeats; ++i)); do
  cpu_seconds "$reference" >>"$work/ref_times"
  cpu_seconds "$candidate" >>"$work/new_times"
done
ref_median=$(median <"$work/ref_times")
new_median=$(median <"$work/new_times")
echo "reference CPU s per four 1200 s runs: $(tr '\n' ' ' <"$work/ref_times")-> median $ref_median"
echo "candidate CPU s per four 1200 s runs: $(tr '\n' ' ' <"$work/new_times")-> median $new_median"
awk -v a="$new_median" -v b="$ref_median" 'BEGIN {printf "ratio candidate / reference: %.3f\n", a / b}'
exit "$different"

#!/usr/bin/env bash
# Runs per second of `mpirun -n N mcswarm sweep --mpi --jobs 1` for N = 1, 2, 3 (or the counts
# given) on this machine: the paper's config with 2 arenas (32 runs of 1200 s: every policy and k),
# each into a fresh store, REPEATS times; prints the median runs/s of each N as the sweep reports
# it (runs stored / seconds from the first hand-out to the last commit) and the median wall time
# of the whole mpirun. Rank 0 only hands out and stores, so N ranks compute on N - 1 (N = 1: rank 0
# computes alone, like `mcswarm sweep --jobs 1`). docs/cluster.md quotes its output.
#
#   bench/mpi_throughput.sh [BUILD_DIR] [COUNTS...]     e.g. bench/mpi_throughput.sh build/release 1 2 3
set -euo pipefail

build=${1:-build/release}
shift || true
counts=("$@")
[[ ${#counts[@]} -gt 0 ]] || counts=(1 2 3)
repeats=${REPEATS:-3}
mcswarm=$(realpath "$build/apps/mcswarm/mcswarm")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

printf '%6s %14s %16s\n' ranks "runs/s (median)" "mpirun wall, s"
for n in "${counts[@]}"; do
  rates=()
  walls=()
  for ((r = 0; r < repeats; ++r)); do
    db="$work/n$n-$r.sqlite"
    start=$(date +%s.%N)
    line=$(mpirun -n "$n" --oversubscribe --allow-run-as-root "$mcswarm" sweep --mpi --jobs 1 --arenas 2 \
      --db "$db" 2>/dev/null | grep 'runs in')
    end=$(date +%s.%N)
    rates+=("$(sed -n 's/.*(\([0-9.]*\) runs\/s).*/\1/p' <<<"$line")")
    walls+=("$(echo "$end - $start" | bc)")
  done
  printf '%6s %14s %16s\n' "$n" "$(printf '%s\n' "${rates[@]}" | median)" "$(printf '%s\n' "${walls[@]}" | median)"
done

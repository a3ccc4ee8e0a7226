#!/usr/bin/env bash
# Peak memory of single runs: the maximum resident set size (GNU time's %M, KiB) of one 1200 s run
# of the paper's config (`mcswarm run`, process start to exit) for every cohesion policy, every k
# of the paper and seeds 1..SEEDS (default 10), and of the program alone (`mcswarm --version`: its
# code and shared libraries, which every run includes).
#
#   tools/measure_memory.sh BINARY [SEEDS]
#
# Prints one line per policy and k: the median and the largest maxrss over the seeds, in MB
# (10^6 bytes), and the seed of the largest.
set -euo pipefail

source "$(dirname "$0")/measure_common.sh"
check_binary_arguments "BINARY [SEEDS]" "$@"
binary=$1
seeds=${2:-10}

maxrss_kib() { { /usr/bin/time -f %M "$@" >/dev/null; } 2>&1 | tail -n 1; }

maxrss_kib "$binary" --version | awk '{printf "the program alone (--version): %.1f MB\n", $1 * 1.024 / 1000}'
for policy in none constant half mixed; do
  for k in 0.125 0.25 0.5 1; do
    rows=()
    for ((seed = 1; seed <= seeds; ++seed)); do
      rows+=("$(maxrss_kib "$binary" run --policy "$policy" --k "$k" --seed "$seed" -q) $seed")
    done
    median_kib=$(printf '%s\n' "${rows[@]}" | cut -d' ' -f1 | median)
    printf '%s\n' "${rows[@]}" | sort -n | tail -n 1 | awk -v policy="$policy" -v k="$k" -v median="$median_kib" '
      {printf "%-9s k=%-6s median %5.1f MB   largest %5.1f MB (seed %d)\n", policy, k, median * 1.024 / 1000, $1 * 1.024 / 1000, $2}'
  done
done

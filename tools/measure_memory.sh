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

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BINARY [SEEDS]" >&2
  exit 2
fi
binary=$1
seeds=${2:-10}
[[ -x $binary ]] || { echo "$0: $binary is not an executable" >&2; exit 2; }
[[ -x /usr/bin/time ]] || { echo "$0: needs GNU time (/usr/bin/time; Debian package time)" >&2; exit 2; }

maxrss_kib() { { /usr/bin/time -f %M "$@" >/dev/null; } 2>&1 | tail -n 1; }

maxrss_kib "$binary" --version | awk '{printf "the program alone (--version): %.1f MB\n", $1 * 1.024 / 1000}'
for policy in none constant half mixed; do
  for k in 0.125 0.25 0.5 1; do
    rows=()
    for ((seed = 1; seed <= seeds; ++seed)); do
      rows+=("$(maxrss_kib "$binary" run --policy "$policy" --k "$k" --seed "$seed" -q) $seed")
    done
    printf '%s\n' "${rows[@]}" | sort -n | awk -v policy="$policy" -v k="$k" '
      { kib[NR] = $1; seed[NR] = $2 }
      END {
        median = (NR % 2) ? kib[(NR + 1) / 2] : (kib[NR / 2] + kib[NR / 2 + 1]) / 2
        printf "%-9s k=%-6s median %5.1f MB   largest %5.1f MB (seed %d)\n", policy, k, median * 1.024 / 1000, kib[NR] * 1.024 / 1000, seed[NR]
      }'
  done
done

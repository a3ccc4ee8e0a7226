#!/usr/bin/env bash
# Whole-run speed: the user time of one 1200 s run of the paper's config (seed 1, `mcswarm run`,
# process start to exit) for every cohesion policy at k = 1/4 and k = 1, as the median of
# REPEATS runs (default 5). User time, not wall time, because the machine is shared.
#
#   tools/time_runs.sh BINARY [REPEATS]
#
# Prints one line per policy and k: the median and every measurement, in seconds.
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BINARY [REPEATS]" >&2
  exit 2
fi
binary=$1
repeats=${2:-5}
[[ -x $binary ]] || { echo "$0: $binary is not an executable" >&2; exit 2; }

for policy in none constant half mixed; do
  for k in 0.25 1; do
    times=()
    for ((i = 0; i < repeats; ++i)); do
      times+=("$( { /usr/bin/time -f %U "$binary" run --policy "$policy" --k "$k" --seed 1 -q >/dev/null; } 2>&1 )")
    done
    median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}')
    printf '%-9s k=%-5s median %5.3f s   (%s)\n' "$policy" "$k" "$median" "${times[*]}"
  done
done

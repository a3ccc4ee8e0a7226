#!/usr/bin/env bash
# Whole-run speed: the user time of one 1200 s run of the paper's config (seed 1, `mcswarm run`,
# process start to exit) for every cohesion policy at k = 1/4 and k = 1, as the median of
# REPEATS runs (default 5). User time, not wall time, because the machine is shared.
#
#   tools/time_runs.sh BINARY [REPEATS]
#
# Prints one line per policy and k: the median and every measurement, in seconds.
set -euo pipefail

source "$(dirname "$0")/measure_common.sh"
check_binary_arguments "BINARY [REPEATS]" "$@"
binary=$1
repeats=${2:-5}

for policy in none constant half mixed; do
  for k in 0.25 1; do
    times=()
    for ((i = 0; i < repeats; ++i)); do
      times+=("$( { /usr/bin/time -f %U "$binary" run --policy "$policy" --k "$k" --seed 1 -q >/dev/null; } 2>&1 )")
    done
    median=$(printf '%s\n' "${times[@]}" | median)
    printf '%-9s k=%-5s median %5.3f s   (%s)\n' "$policy" "$k" "$median" "${times[*]}"
  done
done

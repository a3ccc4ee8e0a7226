#!/usr/bin/env bash
# Whole-run cost as instructions executed (valgrind's callgrind), which unlike times is repeatable
# on a busy machine: one 1200 s run of the paper's config (seed 1, `mcswarm run`, process start to
# exit) for every cohesion policy at k = 1/4 and k = 1. Each run takes about a minute under
# valgrind.
#
#   tools/count_instructions.sh BINARY [PROFILE_DIR]
#
# Prints one line per policy and k with the instruction count. With PROFILE_DIR, keeps each run's
# callgrind profile there (callgrind_annotate FILE shows where the instructions go; build with -g
# for line numbers).
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "usage: $0 BINARY [PROFILE_DIR]" >&2
  exit 2
fi
binary=$1
profiles=${2:-}
[[ -x $binary ]] || { echo "$0: $binary is not an executable" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "$0: valgrind is not installed (apt-get install valgrind)" >&2; exit 2; }
[[ -z $profiles ]] || mkdir -p "$profiles"

for policy in none constant half mixed; do
  for k in 0.25 1; do
    out=/dev/null
    [[ -z $profiles ]] || out="$profiles/callgrind-$policy-k$k.out"
    count=$(valgrind --tool=callgrind --callgrind-out-file="$out" "$binary" run --policy "$policy" --k "$k" --seed 1 -q 2>&1 |
            sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    printf '%-9s k=%-5s %6.3f G instructions\n' "$policy" "$k" "$(awk -v c="$count" 'BEGIN {print c / 1e9}')"
  done
done

#!/usr/bin/env bash
# Checks that two builds of mcswarm give byte-identical results: whole 1200 s runs of the paper's
# config for every cohesion policy at k = 1/4 and k = 1 and a few seeds, compared as the CSV files
# `mcswarm run --out` writes. Speed-ups that must not change results are checked with this
# (reference: a build of main from before the change).
#
#   tools/compare_runs.sh REFERENCE_BINARY CANDIDATE_BINARY [SEED ...]   (default seeds: 1 7 42)
#
# Reference CSVs are cached per reference binary (by its checksum) under ${TMPDIR:-/tmp}, so that
# checking a series of changes runs the reference once. Exit status 0 if every pair is identical,
# 1 if any differs (the differing files are listed), 2 on a usage error.
set -euo pipefail

if [[ $# -lt 2 ]]; then
  echo "usage: $0 REFERENCE_BINARY CANDIDATE_BINARY [SEED ...]" >&2
  exit 2
fi
reference=$1
candidate=$2
shift 2
seeds=("$@")
[[ ${#seeds[@]} -gt 0 ]] || seeds=(1 7 42)
for binary in "$reference" "$candidate"; do
  [[ -x $binary ]] || { echo "$0: $binary is not an executable" >&2; exit 2; }
done

cache="${TMPDIR:-/tmp}/mcswarm-compare-runs/$(sha256sum "$reference" | cut -c1-16)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$cache"

status=0
for policy in none constant half mixed; do
  for k in 0.25 1; do
    for seed in "${seeds[@]}"; do
      name="$policy-k$k-seed$seed.csv"
      [[ -f $cache/$name ]] || "$reference" run --policy "$policy" --k "$k" --seed "$seed" -q --out "$cache/$name"
      "$candidate" run --policy "$policy" --k "$k" --seed "$seed" -q --out "$work/$name"
      if cmp -s "$cache/$name" "$work/$name"; then
        echo "identical  $name"
      else
        echo "DIFFERENT  $name"
        status=1
      fi
    done
  done
done
exit $status

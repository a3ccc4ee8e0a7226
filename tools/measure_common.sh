# Shared by the whole-run measurements (tools/time_runs.sh, tools/measure_memory.sh); sourced, not run.

# check_binary_arguments USAGE "$@": at least one argument, the first an executable, or exits 2 with
# USAGE; GNU time must be there (Debian package time).
check_binary_arguments() {
  local usage=$1
  shift
  if [[ $# -lt 1 ]]; then
    echo "usage: $0 $usage" >&2
    exit 2
  fi
  [[ -x $1 ]] || { echo "$0: $1 is not an executable" >&2; exit 2; }
  [[ -x /usr/bin/time ]] || { echo "$0: needs GNU time (/usr/bin/time; Debian package time)" >&2; exit 2; }
}

# The median of the numbers on stdin, one per line (the mean of the middle two for an even count).
median() {
  sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'
}

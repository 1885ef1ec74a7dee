#!/usr/bin/env bash
# Runs a command and appends "STEP<TAB>SECONDS" (wall-clock) to a file; exits with the command's status.
#   scripts/timed.sh FILE STEP [--accept N] COMMAND [ARGS...]
# --accept N: status N also counts as done (timed, and exit 0), for a step whose verdict is
# expected not to hold (visforce's 4: results written, the claim does not hold).
set -uo pipefail
file="$1"; step="$2"; shift 2
accept=0
if [ "${1:-}" = --accept ]; then accept="$2"; shift 2; fi
start=$(date +%s.%N)
"$@"
status=$?
end=$(date +%s.%N)
if [ "$status" -eq "$accept" ]; then status=0; fi
if [ "$status" -eq 0 ]; then
  printf '%s\t%s\n' "$step" "$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')" >> "$file"
fi
exit "$status"

#!/usr/bin/env bash
# Runs a command and appends "STEP<TAB>SECONDS" (wall-clock) to a file; exits with the command's status.
#   scripts/timed.sh FILE STEP COMMAND [ARGS...]
set -uo pipefail
file="$1"; step="$2"; shift 2
start=$(date +%s.%N)
"$@"
status=$?
end=$(date +%s.%N)
if [ "$status" -eq 0 ]; then
  printf '%s\t%s\n' "$step" "$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')" >> "$file"
fi
exit "$status"

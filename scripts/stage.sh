#!/usr/bin/env bash
# Runs one stage of a build or test (configure, build, tests of one build folder), prints its wall
# time, and, when VISFORCE_STAGES names a file, appends "STAGE<TAB>SECONDS<TAB>STATUS" to it
# (.ci/run prints that file as its table). Exits with the command's status.
#   scripts/stage.sh STAGE COMMAND [ARGS...]
set -uo pipefail
stage="$1"; shift
start=$(date +%s.%N)
"$@"
status=$?
seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.0f", b - a }')
echo "stage: $stage: ${seconds} s$([ "$status" -eq 0 ] || echo ", failed with status $status")"
if [ -n "${VISFORCE_STAGES:-}" ]; then
  printf '%s\t%s\t%s\n' "$stage" "$seconds" "$status" >> "$VISFORCE_STAGES"
fi
exit "$status"

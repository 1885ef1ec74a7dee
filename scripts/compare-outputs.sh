#!/usr/bin/env bash
# Compares the outputs of this tree's `visforce` with those of git revision REF (default 9ce68a8,
# the commit before the layered architecture), byte for byte.
#
#   scripts/compare-outputs.sh [REF]
#
# Builds REF's visforce_cli (Release) in a temporary clone, and this tree's in $BUILD (default
# build/; configured Release if it is not yet). Runs each scenario of scenarios/ that REF also has
# with both, on the analytic plant and with --set simulation.plant=mujoco, plus --dump-scenario of
# each, and compares trajectory.csv, summary.json and the dumps with cmp. summary.json is compared
# without its "visforce_version" line, which differs by design. Prints one line per file, identical
# or DIFFERENT; exits 1 on any difference or failed run. A developer check, not part of `make test`.
set -euo pipefail

ref="${1:-9ce68a8}"
repo="$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)"
build="${BUILD:-build}"
jobs="${JOBS:-2}"
cd "$repo"

work="$(mktemp -d "${TMPDIR:-/tmp}/visforce-compare.XXXXXX")"
trap 'rm -rf "$work"' EXIT

logged() {  # log file, command...: runs the command quietly, shows its log if it fails
  local log="$1"
  shift
  if ! "$@" >"$log" 2>&1; then
    cat "$log"
    echo "compare-outputs: failed: $*"
    exit 1
  fi
}

echo "compare-outputs: building visforce_cli of $ref in a temporary clone"
git clone -q "$repo" "$work/ref"
git -C "$work/ref" checkout -q "$ref"
logged "$work/ref-configure.log" cmake -S "$work/ref" -B "$work/ref/build" -DCMAKE_BUILD_TYPE=Release -DVISFORCE_BUILD_TESTS=OFF
logged "$work/ref-build.log" cmake --build "$work/ref/build" -j"$jobs" --target visforce_cli

echo "compare-outputs: building visforce_cli of this tree in $build"
if [ ! -f "$build/CMakeCache.txt" ]; then
  logged "$work/new-configure.log" cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
fi
logged "$work/new-build.log" cmake --build "$build" -j"$jobs" --target visforce_cli

# Both binaries read the same scenario files, from this tree, from its root.
declare -A bin=([ref]="$work/ref/build/visforce" [new]="$build/visforce")
variants=(analytic mujoco)
declare -A flags=([analytic]="" [mujoco]="--set simulation.plant=mujoco")

# The scenarios both revisions ship: one added since REF is new, not a difference.
shared=()
for file in scenarios/*.yaml; do
  if [ -f "$work/ref/$file" ]; then shared+=("$file"); else echo "compare-outputs: $file is new since $ref: skipped"; fi
done

failed=0
for side in ref new; do
  mkdir -p "$work/$side"
  for file in "${shared[@]}"; do
    s="$(basename "$file" .yaml)"
    for v in "${variants[@]}"; do
      out="$work/$side/$s.$v"
      # shellcheck disable=SC2086  # the flags are words
      if ! "${bin[$side]}" run "$file" ${flags[$v]} --out "$out" >"$out.log" 2>&1; then
        echo "compare-outputs: $side: visforce run $file ${flags[$v]} failed (see below)"
        cat "$out.log"
        failed=1
      fi
      # shellcheck disable=SC2086
      if ! "${bin[$side]}" run "$file" ${flags[$v]} --dump-scenario >"$work/$side/$s.$v.dump.yaml" 2>"$out.dump.log"; then
        echo "compare-outputs: $side: visforce run $file ${flags[$v]} --dump-scenario failed:"
        cat "$out.dump.log"
        failed=1
      fi
    done
  done
done

echo "compare-outputs: $ref against this tree (summary.json without its \"visforce_version\" line)"
different=0
compare() {  # label, reference file, new file
  if [ -f "$2" ] && [ -f "$3" ] && cmp -s "$2" "$3"; then
    echo "identical  $1"
  else
    echo "DIFFERENT  $1"
    different=1
  fi
}
for file in "${shared[@]}"; do
  s="$(basename "$file" .yaml)"
  for v in "${variants[@]}"; do
    for side in ref new; do
      if [ -f "$work/$side/$s.$v/summary.json" ]; then
        grep -v '"visforce_version"' "$work/$side/$s.$v/summary.json" >"$work/$side/$s.$v.summary.json" || true
      fi
    done
    compare "$s ($v) trajectory.csv" "$work/ref/$s.$v/trajectory.csv" "$work/new/$s.$v/trajectory.csv"
    compare "$s ($v) summary.json" "$work/ref/$s.$v.summary.json" "$work/new/$s.$v.summary.json"
    compare "$s ($v) --dump-scenario" "$work/ref/$s.$v.dump.yaml" "$work/new/$s.$v.dump.yaml"
  done
done

if ((different || failed)); then
  echo "compare-outputs: differences found"
  exit 1
fi
echo "compare-outputs: all identical"

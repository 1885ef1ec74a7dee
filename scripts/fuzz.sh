#!/usr/bin/env bash
# The fuzz targets of fuzz/ (docs/fuzzing.md).
#   scripts/fuzz.sh build BUILD              configure BUILD with clang and VISFORCE_FUZZ, build the targets
#   scripts/fuzz.sh run BUILD SECONDS JOBS   run every target SECONDS seconds, JOBS at a time, on its corpus;
#                                            exit 1 when any reports a finding (crash, sanitizer report, leak,
#                                            hang over 1 s, failed check), whose input is in BUILD/findings/
#   scripts/fuzz.sh merge BUILD              minimise fuzz/corpus/<target> with what BUILD/corpus/<target> found
#   scripts/fuzz.sh seeds BUILD              write the generated seeds (run folders, journals) into fuzz/corpus/
#   scripts/fuzz.sh dict                     regenerate fuzz/visforce.dict from the sources (scripts/fuzz-dict.py)
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(scenario override sensing observer sweep_file journal run_folder view_request)

# The options of every run: a hang is an input that takes over 1 s; the inputs found go to the build
# folder's corpus, the committed corpus and regressions are read only.
run_one() {
  local build=$1 seconds=$2 t=$3
  mkdir -p "$build/corpus/$t" "$build/findings/$t" "$build/logs"
  # ASan without filling fresh memory and with a smaller quarantine: a third less time per execution.
  TMPDIR="$FUZZ_TMP" ASAN_OPTIONS="${ASAN_OPTIONS:-max_malloc_fill_size=0:quarantine_size_mb=64}" \
    "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=1 -rss_limit_mb=2048 \
    -dict=fuzz/visforce.dict -artifact_prefix="$build/findings/$t/" -print_final_stats=1 \
    "$build/corpus/$t" "fuzz/corpus/$t" $( [ -d "fuzz/regressions/$t" ] && echo "fuzz/regressions/$t" ) \
    >"$build/logs/$t.log" 2>&1 || return 1
  # INITED: every input of the corpus and the regressions has been run once, however short the run.
  grep -qE '^#[0-9]+[[:space:]]+INITED ' "$build/logs/$t.log"
}

# One line per target from its log: executions, executions per second, edge coverage.
summary() {
  local build=$1 t=$2 log="$1/logs/$2.log"
  local execs rate cov
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" 2>/dev/null | tail -1) || true
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" 2>/dev/null | tail -1) || true
  cov=$(grep -o 'cov: [0-9]*' "$log" 2>/dev/null | tail -1 | cut -d' ' -f2) || true
  printf '%-12s %12s execs %8s/s  cov %6s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}"
}

case "${1:-}" in
  build)
    build=${2:-build-fuzz}
    # Ninja for a folder configured afresh; one that exists keeps its generator.
    CC=clang CXX=clang++ CCACHE_BASEDIR=$PWD bash scripts/stage.sh "fuzz: configure" cmake -S . -B "$build" \
      $( [ -e "$build/CMakeCache.txt" ] || echo -G Ninja ) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DVISFORCE_FUZZ=ON -DVISFORCE_BUILD_TESTS=OFF \
      -DVISFORCE_WITH_PYTHON=OFF -DVISFORCE_INSTALL=OFF -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld \
      $(command -v ccache >/dev/null && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
    bash scripts/stage.sh "fuzz: build" cmake --build "$build" -j"${JOBS:-2}" --target fuzz_targets
    ;;
  run)
    build=$2 seconds=$3 jobs=${4:-2}
    # A scratch folder of this run's own: another run in the same build folder keeps its own.
    mkdir -p "$build" && FUZZ_TMP=$(mktemp -d "$PWD/$build/tmp.XXXXXX") && export FUZZ_TMP
    export -f run_one
    failed=()
    # JOBS targets at a time; each one's status kept.
    printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c \
      'run_one "$0" "$1" {} && touch "$0/logs/{}.ok" || rm -f "$0/logs/{}.ok"' "$build" "$seconds" || true
    for t in "${targets[@]}"; do
      summary "$build" "$t"
      if [ ! -e "$build/logs/$t.ok" ]; then failed+=("$t"); fi
    done
    rm -rf "$FUZZ_TMP"
    if ((${#failed[@]})); then
      for t in "${failed[@]}"; do
        echo "fuzz: finding in $t ($build/logs/$t.log):"
        grep -E '^(==[0-9]+==ERROR|SUMMARY|finding:|.*runtime error)|Test unit written|ALARM|out-of-memory' \
          "$build/logs/$t.log" | head -8 || true
      done
      exit 1
    fi
    ;;
  merge)
    build=${2:-build-fuzz}
    mkdir -p "$build/logs"
    tmp=$(mktemp -d "$PWD/$build/tmp.XXXXXX")
    for t in "${targets[@]}"; do
      mkdir -p "fuzz/corpus/$t" "$build/merged/$t"
      TMPDIR="$tmp" ASAN_OPTIONS="${ASAN_OPTIONS:-max_malloc_fill_size=0:quarantine_size_mb=64}" \
        "$build/fuzz/fuzz_$t" -merge=1 -timeout=1 "$build/merged/$t" "fuzz/corpus/$t" "$build/corpus/$t" \
        >"$build/logs/merge_$t.log" 2>&1
      rm -rf "fuzz/corpus/$t" && mv "$build/merged/$t" "fuzz/corpus/$t"
      echo "$t: $(ls "fuzz/corpus/$t" | wc -l) inputs, $(du -sk --apparent-size "fuzz/corpus/$t" | cut -f1) KB"
    done
    rm -rf "$tmp" "$build/merged"
    ;;
  seeds)
    build=${2:-build-fuzz}
    cmake --build "$build" -j"${JOBS:-2}" --target fuzz_make_seeds
    "$build/fuzz/fuzz_make_seeds" fuzz/corpus
    ;;
  dict)
    python3 scripts/fuzz-dict.py
    ;;
  *)
    sed -n '2,10p' "$0"
    exit 2
    ;;
esac

#!/usr/bin/env bash
# The sampled runs of the report's table "On a real camera": each scenario, for both target velocity
# modes, with a 1 kHz controller and a camera at each rate, without latency and one frame (1/rate) late.
#   scripts/sampled-runs.sh VISFORCE OUT_DIR SCENARIO...
# writes OUT_DIR/<scenario>_<rate>hz[_1frame][_unknown]/ (the continuous runs' naming: known has no suffix).
set -euo pipefail
visforce="$1"; out="$2"; shift 2
for s in "$@"; do
  for v in known unknown; do
    suffix=""; [ "$v" = unknown ] && suffix="_unknown"
    for r in 120 60 30; do
      # 1/rate to 17 significant digits: the double nearest 1/rate, read back exactly.
      one_frame=$(awk -v r="$r" 'BEGIN { printf "%.17g", 1 / r }')
      for l in 0 "$one_frame"; do
        name="${s}_${r}hz"; [ "$l" != 0 ] && name="${name}_1frame"
        status=0
        "$visforce" run "scenarios/$s.yaml" --set controller.target_velocity="$v" --set sensing.control_rate=1000 \
          --set sensing.camera.rate="$r" --set sensing.camera.latency="$l" --out "$out/$name$suffix" >/dev/null || status=$?
        # 3: an assumption broken (a diverging loop is one); the run's folder says so. Anything else is an error.
        if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then exit "$status"; fi
      done
    done
  done
done

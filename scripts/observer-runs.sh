#!/usr/bin/env bash
# The runs of the report's section "Estimating the target" (issue table of docs/observer.md): the line
# and the sine target with the 1 kHz controller and the 30 Hz camera, for the loop that uses the frame
# with ṗ_wo = 0 (unknown), the estimated loop with the frame, and the estimated loop with the predicted
# image; at 33 ms and 100 ms of latency; the predicted loop with the observer's depth wrong by ±10 % and
# ±30 %; 0.5 px of camera noise; the 33 ms runs again on MuJoCo; and the sine's first 67 ms, before
# any frame tells its velocity.
#   scripts/observer-runs.sh VISFORCE OUT_DIR [--no-mujoco]
# writes OUT_DIR/<target>_<loop>_<case>[_mujoco]/.
set -euo pipefail
visforce="$1"; out="$2"; mujoco="${3:-}"
run() {
  local name="$1"; shift
  local status=0
  "$visforce" run "$@" --out "$out/$name" >/dev/null || status=$?
  # 3: an assumption broken (a diverging loop is one); the run's folder says so. Anything else is an error.
  if [ "$status" -ne 0 ] && [ "$status" -ne 3 ]; then exit "$status"; fi
}
loop_args() {
  case "$1" in
    unknown) echo "--set controller.target_velocity=unknown --set controller.image=frame" ;;
    frame) echo "--set controller.image=frame" ;;
    predicted) echo "" ;;
  esac
}
for target in line sine; do
  scenario=scenarios/observer_30hz.yaml; [ "$target" = sine ] && scenario=scenarios/observer_sine_30hz.yaml
  for loop in unknown frame predicted; do
    # shellcheck disable=SC2046
    run "${target}_${loop}_33ms" "$scenario" $(loop_args "$loop")
    # shellcheck disable=SC2046
    run "${target}_${loop}_100ms" "$scenario" $(loop_args "$loop") --set sensing.camera.latency=0.1
    if [ "$mujoco" != --no-mujoco ]; then
      # shellcheck disable=SC2046
      run "${target}_${loop}_33ms_mujoco" "$scenario" $(loop_args "$loop") --set simulation.plant=mujoco
    fi
  done
  # The true depth is 0.5 m.
  for depth in 0.35 0.45 0.55 0.65; do
    run "${target}_predicted_depth${depth}" "$scenario" --set controller.observer.depth="$depth"
  done
done
# The sine's floor: the predicted loop up to the tick at which frame 1 (captured at 1/30 s, 33 ms late)
# is first in use, 67 ms; until then no loop knows the target's velocity (docs/observer.md).
run sine_predicted_blind scenarios/observer_sine_30hz.yaml --set simulation.duration=0.067
# Camera noise: the line target rests from 2 s on, so [3, 5] s is the steady state the jitter is taken over.
for loop in unknown frame predicted; do
  # shellcheck disable=SC2046
  run "line_${loop}_noise" scenarios/observer_30hz.yaml $(loop_args "$loop") --set sensing.camera.noise=0.5
done

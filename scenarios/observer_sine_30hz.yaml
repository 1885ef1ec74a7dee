# observer_30hz with a sine target (0.02 m, 0.5 Hz along Y_w) in place of the line: the loops that
# use the frame diverge with this camera, the estimated one holds it. A constant-acceleration model
# predicts a smooth target over the latency far better than a constant-velocity one (docs/observer.md).
# Every other key is observer_30hz's.
base: observer_30hz.yaml       # relative to this file
name: observer_sine_30hz
target:
  motion: sine
  velocity: ~                  # the line's keys removed: a sine has neither
  interval: ~
  amplitude: [0.0, 0.02]
  frequency: 0.5
controller:
  observer:
    model: ca                  # constant acceleration: white jerk, for a smooth target

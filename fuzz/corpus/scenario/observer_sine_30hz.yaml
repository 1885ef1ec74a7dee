# observer_30hz with a sine target (0.02 m, 0.5 Hz along Y_w) in place of the line: the loops that
# use the frame diverge with this camera, the estimated one holds it. A constant-acceleration model
# predicts a smooth target over the latency far better than a constant-velocity one (docs/observer.md).
name: observer_sine_30hz
wall:
  stiffness: [200.0, 0.0]
  rest_point: [0.39, 0.0]
target:
  motion: sine
  position: [0.3, 0.3]
  amplitude: [0.0, 0.02]
  frequency: 0.5
controller:
  desired_force: 18.0
  K_xi: [5.0, 5.0]
  K_p: [80.0, 40.0]
  K_Fc: [0.5, 0.015]
  target_velocity: estimated  # ṗ̂_wo from the observer in ṡ (18)
  image: predicted             # c_y predicted to t_k from the estimate and q(t_k)
  observer:
    model: ca                  # constant acceleration: white jerk, for a smooth target
initial:
  q: [1.5707963267948966, -1.5707963267948966]
simulation:
  duration: 5.0
  output_rate: 1000
analysis:
  eps_xi: [2.0, 2.0]
  eps_s: [0.25, 0.01]
  gamma: 5.54
  # Where certify checks Theorem 2: the run's path (q1 in [1.51, 1.57], q2 in [-1.57, -1.17])
  # with a margin of about 0.1 rad, on a 0.005 rad grid.
  region:
    q1: [1.4, 1.7]
    q2: [-1.7, -1.05]
    n: [61, 131]
sensing:
  control_rate: 1000   # Hz: t_k = k / 1000 s, the torque held until t_{k+1}
  camera:
    rate: 30           # Hz: frame j captured at j / 30 s
    latency: 0.033     # s: one frame late, the frame in use at t_k is the newest with j / 30 + 0.033 <= t_k

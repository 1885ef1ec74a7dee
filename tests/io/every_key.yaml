# Every key of the scenario format, written by hand, each with a value other than its default
# (simulation.plant: mujoco needs wall.stiffness[1] = 0). target.motion is line, so the sine's keys
# (amplitude, frequency) are absent: test_scenario_dump.cpp swaps them in for the sine case.
# sensing.control_rate is 500 Hz: its period, 2 ms, is a whole number of mujoco_timestep.
# camera.source is rendered: the rendered camera's keys are dumped only then.
name: every_key
arm:
  lengths: [0.35, 0.25]
  masses: [1.5, 0.75]
  com: [0.2, 0.1]
  inertia: [0.01, 0.004]
  gravity: 9.81
camera:
  focal_length: 800
  depth: 0.6
  image_size: [800, 600]
  source: rendered
  distortion: [-0.25, 0.08, 0.001, -0.0005, 0.002]
  assumed_distortion: [-0.2, 0.05, 0, 0, 0]
wall:
  stiffness: [250, 0]
  rest_point: [0.32, 0.05]
  contact: unilateral
target:
  motion: line
  position: [0.31, 0.12]
  velocity: [0.001, 0.02]
  interval: [0.5, 2.5]
  appearance:
    radius: 0.0125
    colour: [0.2, 0.8, 0.4]
disturbance:
  force: [0.4, -0.2]
  interval: [1, 1.75]
  frequency: 2.5
controller:
  desired_force: 12.5
  desired_image: 3
  K_xi: [0.2, 0.3]
  K_p: [2, 0.05]
  K_Fc: [8, 0.2]
  target_velocity: unknown
initial:
  q: [1.2, -1.4]
  dq: [0.1, -0.05]
simulation:
  duration: 3.5
  output_rate: 200
  integrator: rk4
  rtol: 1e-7
  atol: 1e-10
  step: 5e-5
  plant: mujoco
  mujoco_timestep: 2e-4
  mujoco_integrator: rk4
analysis:
  eps_xi: [1.5, 2]
  eps_s: [0.5, 0.02]
  gamma: 4.25
  rho_max: 0.85
  singular_det: 0.002
  region:
    q1: [-1, 2]
    q2: [-2.5, -0.5]
    n: [21, 11]
    min_det: 0.005
  worst_case:
    frequency_range: [0.05, 20]
    frequencies: 12
    target_amplitude: 0.004
    force_amplitude: 0.3
    cycles: 4
    min_duration: 1.5
sensing:
  control_rate: 500
  camera:
    rate: 60
    latency: 0.02
    noise: 0.75
    quantization: 0.5
    dropout: 0.05
  force_sensor:
    latency: 0.004
    noise: 0.25
    cutoff: 40
  torque_limit: [12, .inf]
  seed: 42
  divergence_rate: 750

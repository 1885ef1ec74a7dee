# sweeps/camera_rate_latency.yaml with fewer grid values (18 points; fuzz_sweep_file skips grids of more than 64).
base: ../scenarios/camera_30hz.yaml   # relative to this file
grid:                                 # every combination; the last key varies fastest
  controller.target_velocity: [known, unknown]
  sensing.camera.rate: [15, 30, 240]
  sensing.camera.latency: [0, 0.03, 0.1]

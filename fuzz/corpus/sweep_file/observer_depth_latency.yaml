# sweeps/observer_depth_latency.yaml with fewer grid values (9 points; fuzz_sweep_file skips grids of more than 64).
# The estimated loop with the predicted image (scenarios/observer_30hz.yaml: Gain A, 1 kHz controller,
# 30 Hz camera) over the camera's latency (0-100 ms in 10 ms steps) and the observer's belief of the
# depth (true 0.5 m; ±10 % and ±30 %): 5 x 11 = 55 runs. sweeps/camera_rate_latency.yaml holds the loops
# that use the frame over the same latencies.
base: ../scenarios/observer_30hz.yaml   # relative to this file
grid:                                   # every combination; the last key varies fastest
  controller.observer.depth: [0.35, 0.5, 0.65]
  sensing.camera.latency: [0, 0.03, 0.1]

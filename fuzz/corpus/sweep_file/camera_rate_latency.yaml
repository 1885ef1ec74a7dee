# Gain A (Sec. IV-B) through a real camera: the camera's frame rate (15-240 Hz, about three values per
# octave, 30, 60, 120 and 240 among them) times its latency (0-100 ms in 10 ms steps), for both
# controller loops, with the controller at 1 kHz: 12 x 11 x 2 = 264 runs. The base holds the sensing
# section; `visforce plot --figures sampling_map` draws sweep.csv's empirical L2 gain over the grid.
base: ../scenarios/camera_30hz.yaml   # relative to this file
grid:                                 # every combination; the last key varies fastest
  controller.target_velocity: [known, unknown]
  sensing.camera.rate: [15, 19, 24, 30, 38, 48, 60, 76, 95, 120, 170, 240]
  sensing.camera.latency: [0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1]

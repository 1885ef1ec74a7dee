# paper_l2_gain_a (Sec. IV-B, Gain A) on the hardware the paper idealises away: a controller at 1 kHz
# holding its torque between ticks and a 30 Hz camera whose frames arrive 33 ms (one frame) late.
# Every other key is paper_l2_gain_a's.
base: paper_l2_gain_a.yaml   # relative to this file
name: camera_30hz
sensing:
  control_rate: 1000   # Hz: t_k = k / 1000 s, the torque held until t_{k+1}
  camera:
    rate: 30           # Hz: frame j captured at j / 30 s
    latency: 0.033     # s: one frame late, the frame in use at t_k is the newest with j / 30 + 0.033 <= t_k

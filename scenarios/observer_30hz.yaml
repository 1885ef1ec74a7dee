# camera_30hz (paper_l2_gain_a, Sec. IV-B, Gain A, with a 1 kHz controller and a 30 Hz camera 33 ms
# late) under the estimated loop: a Kalman filter on the target's position from the frames'
# capture times feeds ṗ̂_wo forward, and s is formed from the image predicted to each tick against
# the encoders (docs/observer.md). Every other key is camera_30hz's.
base: camera_30hz.yaml         # relative to this file
name: observer_30hz
controller:
  target_velocity: estimated  # ṗ̂_wo from the observer in ṡ (18)
  image: predicted             # c_y predicted to t_k from the estimate and q(t_k)
  observer:
    model: cv                  # constant velocity (the default): the line target between its corners

# Robustness of Gain A (Sec. IV-B) to the wall, the camera and the arm: 2 x 2 grid points of the
# gains and the wall's stiffness, each with 25 random draws of the target depth, the first link's
# mass and k_c: 100 runs. `visforce sweep sweeps/gain_a_robustness.yaml` writes
# out/gain_a_robustness/sweep.csv.
base: ../scenarios/paper_l2_gain_a.yaml   # relative to this file, or absolute
seed: 7
grid:                                     # every combination; the last key varies fastest
  controller.K_p: [[80, 40], [5, 2.5]]
  wall.stiffness: [[200, 0], [400, 0]]
random:                                   # drawn per run from the seed and the run's index
  camera.depth: {uniform: [0.4, 0.6]}
  arm.masses[0]: {normal: [1.0, 0.1]}
  controller.K_Fc[1]: {log_uniform: [0.005, 0.05]}
runs: 25                                  # random draws per grid point
certify: false                            # true adds the certificate's scalars to every row

# make test-slurm's sweep: 600 runs of Gain A (3 x 2 grid points x 100 random draws), about 10 ms
# each: a part of 150 runs for a second or two on one core, long enough to be cancelled mid-run.
base: ../../scenarios/paper_l2_gain_a.yaml
seed: 15
grid:
  controller.K_p: [[80, 40], [40, 20], [5, 2.5]]
  wall.stiffness: [[200, 0], [400, 0]]
random:
  camera.depth: {uniform: [0.4, 0.6]}
  arm.masses[0]: {normal: [1.0, 0.1]}
  controller.K_Fc[1]: {log_uniform: [0.005, 0.05]}
runs: 100
certify: false

# The stress test's sweep (tests/sweep/test_sweep_stress.cpp): Gain A cut short, two gain sets and
# two random keys, 2 x 1,000 = 2,000 runs of a few milliseconds each, so that the whole sweep takes
# seconds and twenty kills land among its runs.
base: ../../../scenarios/paper_l2_gain_a.yaml   # relative to this file
seed: 15
grid:
  simulation.duration: [0.05]
  controller.K_p: [[80, 40], [5, 2.5]]
random:
  camera.depth: {uniform: [0.4, 0.6]}
  arm.masses[0]: {normal: [1.0, 0.1]}
runs: 1000

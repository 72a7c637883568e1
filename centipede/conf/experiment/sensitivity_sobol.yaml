# @package _global_
# What sets the gait, quantified: Sobol' indices (Saltelli design, SALib) of the four
# constants the Morris screening ranked highest for the wave number W and the foothold
# spacing d, on flat ground, MuJoCo.
#   centipede-run -m +experiment=sensitivity_sobol hydra.launcher.n_jobs=2   (96 runs)
#   centipede-sensitivity results/multirun/sensitivity_sobol                 (again, by hand)
# docs/gait.md §2 has the result; the ranges are the Morris design's (their reasons are
# in sensitivity_morris.yaml), so the two studies describe the same region.
defaults:
  - override /engine: mujoco
  - override /hydra/sweeper: design

# 12 s as in the Morris design: the analysis window is the last half (6 s ≈ 18 step
# cycles at the default 0.33 s period), after Section 4's few-second convergence.
sim:
  duration: 12.0
report_metrics: [wave_number_lags, foothold_spacing_mean, speed, duty_factor]

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/sensitivity_sobol
  sweeper:
    design:
      method: sobol
      seed: 0
      # Saltelli design without second-order terms: N (k + 2) = 16 × 6 = 96 points,
      # the ≈ 100 runs two shared cores give in ≈ 35 min. The scrambled Sobol' sequence
      # is nested (its first N/2 base samples are the N/2 design, tests/test_design.py),
      # so the indices at N = 8 (the first 48 jobs) show whether N = 16 was enough.
      samples: 16
      # The four: β and the leg-base mass are in both the W and the d top four of the
      # Morris screening (docs/gait.md §2), V_stance is W's first and x_wait d's first.
      # V_swing (d's second) ties x_wait within their intervals and is left at its
      # default. Ranges: the Morris design's, unchanged.
      parameters:
        controller.beta: [1.0e-3, 2.5e-3]
        robot.mass_c: [4.5e-5, 1.2e-4]
        controller.v_stance: [2.5, 10.0]
        controller.x_wait: [0.69e-3, 2.76e-3]

# @package _global_
# Body-length scaling (issue 12 item 4c): does the wave number grow in proportion to
# the number of legs N at a fixed foothold spacing, as the follow-the-contact-point
# invariant (W·d/L ≈ 1, L the leg span) predicts? N from 10 to 41 around the default
# 20 (41: twice its leg span), 10 seeds each, flat ground, MuJoCo.
#   python -m experiments.run -m +experiment=n_legs_study hydra.launcher.n_jobs=2   (50 runs)
# docs/gait.md has the result.
defaults:
  - override /engine: mujoco

# 10 s: the analysis window is the last 5 s (≈ 15 step cycles at the default 0.33 s
# period), after the one to three cycles the gait takes to order (docs/gait.md §1).
sim:
  duration: 10.0
report_metrics: [wave_number_lags, foothold_spacing_mean, wave_spacing_ratio, speed_body_lengths_per_cycle]

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/n_legs_study
  sweeper:
    params:
      robot.n_legs: 10,15,20,30,41
      seed: range(0,10)

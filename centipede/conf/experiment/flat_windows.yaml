# @package _global_
# Flat ground, the paper's law, ten seeds, as long as the longest obstacle grid
# (bump_study, 8 s): the reference of the before / on / after windows (issue 12 item
# 4b; experiments/obstacle_report.py cuts each obstacle run's windows, at the same
# times, from the flat run of the same seed — the same random initial state).
#   python -m experiments.run -m +experiment=flat_windows engine=mujoco hydra.launcher.n_jobs=2
defaults:
  - override /terrain: flat
  - override /controller: reflex

# The study's outcomes, plotted per condition in the multirun report.
report_metrics: [speed, wave_number_lags, foothold_spacing_mean, support_legs_mean, order_parameter_mean]
sim:
  duration: 8.0

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/flat_windows
  sweeper:
    params:
      seed: range(0,10)

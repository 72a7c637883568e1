# @package _global_
# The flight of four 0.5 mm steps up (terrain=steps), the paper's law, ten seeds: the
# obstacle runs of the before / on / after windows (issue 12 item 4b;
# experiments/obstacle_report.py pairs each with flat_windows' run of its seed).
#   python -m experiments.run -m +experiment=steps_windows engine=mujoco hydra.launcher.n_jobs=2
defaults:
  - override /terrain: steps
  - override /controller: reflex

# The study's outcomes, plotted per condition in the multirun report.
report_metrics: [crossing_success, time_to_cross, speed, support_legs_min_crossing]
sim:
  # as bump_study: the tail leaves the flight (x = 0.05–0.114 m) after ≈ 4 s, and the
  # after window, as long as the crossing, ends before 8 s
  duration: 8.0

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/steps_windows
  sweeper:
    params:
      seed: range(0,10)

# @package _global_
# Block height × controller variant × seed (three blocks 8 mm long, 16 mm apart).
#   python -m experiments.run -m +experiment=bump_study engine=mujoco hydra.launcher.n_jobs=2
defaults:
  - override /terrain: bumps

# The study's outcomes, plotted per condition in the multirun report.
report_metrics: [crossing_success, time_to_cross, speed, support_legs_min_crossing]
sim:
  duration: 8.0

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/bump_study
  sweeper:
    params:
      terrain.height: 0.0005,0.001,0.0015
      controller: reflex,no_wait,no_following,no_contact_rules,baseline
      # Ten seeds (issue 12 item 6): three could not rank 2/3 against 3/3; ten give
      # Wilson intervals ≈ ±0.3 and let a Fisher test find a 10/10 vs 4/10 difference.
      seed: range(0,10)

# @package _global_
# Gap width × controller variant × seed: success (crossed without the body touching
# the ground), time to cross, speed, fewest support legs (summary.parquet columns
# crossing_success, time_to_cross, speed, support_legs_min_crossing).
#   python -m experiments.run -m +experiment=gap_study engine=mujoco hydra.launcher.n_jobs=2
defaults:
  - override /terrain: gaps

# The study's outcomes, plotted per condition in the multirun report.
report_metrics: [crossing_success, time_to_cross, speed, support_legs_min_crossing]
sim:
  duration: 7.5

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/gap_study
  sweeper:
    params:
      terrain.width: 0.004,0.008,0.012,0.016
      controller: reflex,no_wait,no_following,no_contact_rules,baseline
      # Ten seeds (issue 12 item 6): three could not rank 2/3 against 3/3; ten give
      # Wilson intervals ≈ ±0.3 and let a Fisher test find a 10/10 vs 4/10 difference.
      seed: range(0,10)

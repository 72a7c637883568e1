# @package _global_
# Rough-terrain roughness (largest block height) × controller variant × seed.
#   python -m experiments.run -m +experiment=rough_study engine=mujoco hydra.launcher.n_jobs=2
defaults:
  - override /terrain: rough

# The study's outcomes, plotted per condition in the multirun report.
report_metrics: [crossing_success, speed, support_legs_min, body_touched_ground]
sim:
  duration: 6.0

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/rough_study
  sweeper:
    params:
      terrain.height: 0.0005,0.001
      controller: reflex,no_wait,no_following,no_contact_rules,baseline
      # Ten seeds (issue 12 item 6): three could not rank 2/3 against 3/3; ten give
      # Wilson intervals ≈ ±0.3 and let a Fisher test find a 10/10 vs 4/10 difference.
      seed: range(0,10)

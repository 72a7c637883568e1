# @package _global_
# The disappearing / appearing scaffold (paper Fig. 2–3) × controller variant × seed.
#   python -m experiments.run -m +experiment=scaffold_study engine=mujoco hydra.launcher.n_jobs=2
defaults:
  - override /terrain: disappearing_scaffold

# The study's outcomes, plotted per condition in the multirun report.
report_metrics: [speed, support_legs_min, body_touched_ground, wave_number_groups]
sim:
  duration: 4.5

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/scaffold_study
  sweeper:
    params:
      terrain: disappearing_scaffold,appearing_scaffold
      controller: reflex,no_wait,no_following,no_contact_rules,baseline
      # Ten seeds (issue 12 item 6): three could not rank 2/3 against 3/3; ten give
      # Wilson intervals ≈ ±0.3 and let a Fisher test find a 10/10 vs 4/10 difference.
      seed: range(0,10)

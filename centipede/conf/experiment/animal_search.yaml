# @package _global_
# The animal search (issue 12 item 5): Optuna's TPE sampler, seeded, over the ten
# constants of the Morris design, for the gait nearest S. polymorpha's (≈ 2 leg waves,
# 0.41 body lengths per cycle, retrograde, physically valid), flat ground, MuJoCo.
#   python -m experiments.run -m +experiment=animal_search hydra.launcher.n_jobs=2
# The objective, its target and why an invalid, prograde or disordered gait scores worse
# than any admissible one: centipede/analysis/animal.py. Optuna's best point is in
# optimization_results.yaml in the sweep directory; docs/gait.md §5 has the result.
defaults:
  - override /engine: mujoco
  - override /hydra/sweeper: optuna
  - override /hydra/sweeper/sampler: tpe

objective: animal_distance
report_metrics: [wave_number_lags, speed_body_lengths_per_cycle, physically_valid, order_parameter_mean]
# 10 s: the window (the last 5 s) holds ≈ 15 step cycles at the default 0.33 s period
# and ≥ 7 at the slowest stance speed; 12 s (the Morris design's) did not fit the two
# shared cores' budget.
sim:
  duration: 10.0

hydra:
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/animal_search
  sweeper:
    direction: minimize
    study_name: animal_search
    # 60 trials of 10 parameters: TPE's 10 random start-up trials, then 50 guided ones
    # (the budget the two shared cores allow, ≈ 25 min); pairs of trials run together.
    n_trials: 60
    n_jobs: 2
    sampler:
      seed: 0
      # the effects interact (Morris σ ≈ μ* for every parameter): model the
      # parameters jointly rather than one at a time
      multivariate: true
    # The Morris design's ranges (their reasons: sensitivity_morris.yaml), not wider:
    # leg stiffness above 12 N/m and the lighter leg base / stiffer pitch corner leave
    # MuJoCo's explicit step (runs diverge), β above 2.5 mm is ≥ 30 % of the leg length,
    # and speeds above 2× Table 1's break the wave (docs/gait.md §3: R 0.40 at 10 rad/s).
    # The screening's directions to W ≈ 2 (V_stance and β up, leg-base mass down) all
    # end at these limits.
    params:
      controller.beta: interval(1.0e-3, 2.5e-3)
      robot.leg_stiffness: interval(5.0, 12.0)
      robot.hip_stiffness: interval(4.0e-4, 1.6e-3)
      robot.body_stiffness: interval(2.5e-4, 2.0e-3)
      robot.mass_c: interval(4.5e-5, 1.2e-4)
      controller.v_stance: interval(2.5, 10.0)
      controller.v_swing: interval(2.5, 10.0)
      controller.v_landing: interval(7.5, 30.0)
      controller.x_wait: interval(0.69e-3, 2.76e-3)
      controller.n_contact: interval(2.0e-4, 8.0e-4)

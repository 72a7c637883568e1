# The default run: the paper's Section 4 experiment on flat ground.
defaults:
  - run_schema
  - robot: default
  - controller: reflex
  - terrain: flat
  - sim: default
  - engine: pybullet
  - override hydra/launcher: local
  - _self_

seed: 0

# Directory names: experiments/naming.py (safe characters, ≤ ~100 long, a hash when cut).
hydra:
  run:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/runs/${now:%Y-%m-%d}/${now:%H-%M-%S}_${job_dir_name:${hydra.job.override_dirname}}
  sweep:
    dir: ${oc.env:CENTIPEDE_RESULTS,results}/multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}_${job_dir_name:${hydra.job.override_dirname}}
  job:
    config:
      override_dirname:
        kv_sep: "="
        item_sep: ","
        exclude_keys: [resume, hydra.launcher.n_jobs, report_metrics]
  help:
    app_name: centipede-run
    # Kept by hand: tests/test_cli_overrides.py checks that every option of every group
    # in centipede/conf/ is listed here.
    template: |-
      centipede-run: simulate the centipede robot under the reflex controller.
      (also: python -m experiments.run). Every value is SI: m, kg, s, N, rad.

        centipede-run [KEY=VALUE ...]          one run → results/runs/DATE/TIME_OVERRIDES
        centipede-run -m KEY=A,B ...           a grid → results/multirun/DATE/TIME/JOB
        centipede-run --cfg job [-p terrain]   print the resolved config (or one group)

      Results go to ./results (relative to the current directory); set
      CENTIPEDE_RESULTS=DIR to move them, or hydra.run.dir=DIR for one run.

      Config groups (GROUP=OPTION):
        robot       default
        controller  reflex (the paper's law), no_wait, no_following, no_contact_rules,
                    baseline (a fixed clock gait)
        terrain     flat, gaps, bumps, steps, rough, disappearing_scaffold,
                    appearing_scaffold, slope, slippery, soft, profile
        sim         default (duration, control and recording rates, checks)
        engine      pybullet (reference, 0.2 ms, up to 39 legs), mujoco (0.25 ms,
                    about three times faster, up to 100 legs)
        hydra/launcher  local (joblib, one job per core), slurm, submitit_local
        hydra/sweeper   design (a SALib sensitivity design run as a grid)
        +experiment reproduce_flat, gap_study, bump_study, rough_study, scaffold_study,
                    speed_study,
                    optimize_gap_speed, sensitivity_morris, lost_legs_study,
                    lost_legs_gap_study, body_stiffness_study, slope_study,
                    friction_study, sensitivity_sobol, n_legs_study, animal_search,
                    flat_windows, steps_windows
                    (declared grids: use with -m)

      Most used parameters:
        robot.n_legs=20            number of legs (= body segments), 5 to 39
                                   (engine=mujoco: 5 to 100)
        sim.duration=20            simulated time (s)
        seed=0                     seed of the random initial state and rough terrain
        terrain.width=0.008        gap width (m) (terrain=gaps, *_scaffold); gaps also
                                   take one per gap: 'terrain.width=[0.004,0.006]'
        terrain.height=0.001       block height / step rise / roughness (m)
                                   (terrain=bumps, steps, rough)
        'robot.lost_legs=[10]'     legs lost from the start (1 = head); mid-run:
                                   'robot.leg_loss_events=[{t: 2.0, leg: 10}]'
        terrain.slope=0.0873       ground inclination (rad, + uphill; any terrain)
        terrain.friction=0.2       foot-patch friction (terrain=slippery)
        terrain.path=FILE.csv      ground profile x,height (m) (terrain=profile)
      Others: controller.v_stance, controller.v_swing (rad/s), terrain.start (m),
      report=true (write report/index.html), resume=true (finish a grid).
      All keys and their reasons: centipede/config.py, terrains/config.py;
      the defaults: centipede-run --cfg job.

      ${hydra.help.footer}
  callbacks:
    grid:
      _target_: experiments.callbacks.GridCallback
  job_logging:
    handlers:
      file:
        # says so when the output directory is not writable (experiments/logfile.py)
        class: experiments.logfile.RunLogFile

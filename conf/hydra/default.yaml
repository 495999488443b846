# Where runs go: runs/<entry point>/<date_time>, multirun jobs numbered below their sweep folder.
run:
  dir: runs/${hydra.job.name}/${now:%Y-%m-%d_%H-%M-%S}
sweep:
  dir: runs/${hydra.job.name}/multirun/${now:%Y-%m-%d_%H-%M-%S}
  subdir: ${hydra.job.num}_${hydra.job.override_dirname}
job:
  chdir: false
  config:
    override_dirname:
      exclude_keys: [sweeps, experiments, resume]
      # Hydra's default joins overrides with commas, which the shell, CSV and the sweep syntax
      # (seed=0,1) all read as lists: 3_encoder=mlp__seed=1, not 3_encoder=mlp,seed=1
      item_sep: __
      kv_sep: "="
# At the end of every sweep: report.md, runs.csv, curves.png, profile.png in its folder
# (f1exp/sweep/report.py): interquartile means with stratified bootstrap intervals (rliable)
callbacks:
  sweep_report:
    _target_: f1exp.sweep.callbacks.SweepReport
    confidence: 0.95   # of the bootstrap interval over a group's runs
    resamples: 10000
    seed: 0
    min_runs: 3        # fewer runs in a group: their values, no interval
# f1exp-train --help / f1exp-eval --help
help:
  app_name: f1exp-${hydra.job.name}
  header: "${f1exp_about:${hydra.job.name}}"   # the entry point's docstring
  footer: |-
    Any key of the config below can be overridden (key=value); -m runs a sweep (seed=0,1,2).
    Launchers: hydra/launcher=joblib | submitit_local | submitit_slurm | ray (uv run --extra ray).
    A sweep's report: f1exp-report SWEEP_DIR [--group KEY]. README.md has the rest.
  template: |-
    ${hydra.help.header}

    == Configuration groups ==
    Choose one option each (group=option):

    $APP_CONFIG_GROUPS

    == Experiment presets ==
    ${f1exp_presets:experiments}

    == Sweep presets ==
    ${f1exp_presets:sweeps}

    == Config ==
    $CONFIG

    ${hydra.help.footer}

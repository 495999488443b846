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
# At the end of every sweep: report.md, runs.csv, curves.png in its folder (f1exp/sweep/report.py)
callbacks:
  sweep_report:
    _target_: f1exp.sweep.callbacks.SweepReport
    confidence: 0.95   # of the bootstrap interval over a group's runs
    resamples: 10000
    seed: 0

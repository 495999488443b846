# hydra/launcher=joblib: a sweep's jobs in parallel on this machine (Hydra's joblib plugin, in
# loky worker processes). One job per core by default, and each job's trainer.torch_threads=auto
# takes cores // n_jobs threads, so n_jobs x threads never exceeds the cores (the plugin's own
# default, n_jobs=-1 with every job taking every core, would make them fight). Override either.
# Ctrl-C stops every job cleanly (checkpoint, run.json `stopped`) and then the sweep, exit 130
# (hydra_plugins/f1exp_launchers/joblib_stop.py).
_target_: hydra_plugins.f1exp_launchers.joblib_stop.StoppingJoblibLauncher
n_jobs: ${f1exp_cores:}   # the cores this process may use
backend: null
prefer: processes
require: null
verbose: 0
timeout: null
pre_dispatch: 2*n_jobs
batch_size: auto
temp_folder: null
max_nbytes: null
mmap_mode: r

# hydra/launcher=ray: a sweep's jobs as Ray tasks (Hydra's Ray plugin; `uv run --extra ray ...`,
# Ray is not in the plain setup for its size). Without an address Ray starts a local instance
# on this machine; give `hydra.launcher.ray.init.address=HOST:PORT` (or `auto`) for a running
# cluster. Each job reserves remote.num_cpus cores, and trainer.torch_threads=auto takes that
# many threads, so the jobs Ray runs at once share the cores.
_target_: hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher
ray:
  init:
    address: null
    num_cpus: ${f1exp_cores:}   # the local instance's cores (ignored with an address)
    include_dashboard: false
  remote:
    num_cpus: 1
    num_gpus: 0

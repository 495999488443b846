# hydra/launcher=submitit_local: the submitit code path of submitit_slurm without a cluster, one
# process per job on this machine, all of a sweep's jobs at once (each takes its share of the
# cores: trainer.torch_threads=auto). Checkpointable as submitit_slurm (f1exp/_plugins/.../requeue.py):
# SIGUSR2 to a job makes it checkpoint, be requeued and resume. submitit's local executor keeps
# its own requeue limit (3) and warning time (30 s before timeout_min): its schema has no keys
# for them.
_target_: hydra_plugins.f1exp_launchers.requeue.RequeueingLocalLauncher
submitit_folder: ${hydra.sweep.dir}/.submitit/%j
timeout_min: 240
cpus_per_task: null
gpus_per_node: null
tasks_per_node: 1
mem_gb: null
nodes: 1
name: ${hydra.job.name}
stderr_to_stdout: false

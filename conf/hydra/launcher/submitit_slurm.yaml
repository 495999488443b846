# hydra/launcher=submitit_slurm: each job of a sweep a SLURM job (Hydra's submitit plugin), made
# checkpointable (f1exp/_plugins/.../requeue.py): SLURM sends SIGUSR2 signal_delay_s before the time
# limit (or on preemption), the trainer finishes its update and writes checkpoint.pt, submitit
# requeues the job, and the requeued job resumes from it, up to max_num_timeout times. Set the
# partition and resources for your cluster on the command line or in a sweeps/ preset:
#   f1exp-train -m hydra/launcher=submitit_slurm hydra.launcher.partition=gpu seed=0,1,2
# trainer.torch_threads=auto takes the cores SLURM gives the job (cpus_per_task).
_target_: hydra_plugins.f1exp_launchers.requeue.RequeueingSlurmLauncher
submitit_folder: ${hydra.sweep.dir}/.submitit/%j
partition: null
account: null
qos: null
timeout_min: 240          # the job's time limit; a longer run is requeued and resumes
cpus_per_task: 4
gpus_per_node: 0
tasks_per_node: 1
mem_gb: 16
nodes: 1
name: ${hydra.job.name}
stderr_to_stdout: false
comment: null
constraint: null
exclude: null
gres: null
cpus_per_gpu: null
gpus_per_task: null
mem_per_gpu: null
mem_per_cpu: null
signal_delay_s: 120       # SIGUSR2 this long before the limit: time for one update and a save
max_num_timeout: 10       # requeues after a time-out before the job counts as failed
additional_parameters: {}
array_parallelism: 256    # jobs of the sweep running at once
setup: null               # shell lines before the job starts (module load, source venv, ...)

"""DreamerV3 in PyTorch (Hafner et al. 2023), following the reference code danijar/dreamerv3.

Trainer API
-----------
    agent = build_agent(cfg, obs_space, act_space, device)   # cfg: agent / model / encoder
    print(param_summary(agent))                               # world model / actor / critic
    state = agent.initial_state(num_envs)
    action, state = agent.policy(obs, state, is_first, explore=True)
    agent.resolve_compute()                                   # agent.compute_dtype: auto probes
                                                              # here (else at the first update)
    metrics = agent.train_step(batch)
    agent.state_dict() / agent.load_state_dict(sd)            # modules, optimiser, EMA stats

- `obs`: dict of Tensor(B, dim) float32, every key of obs_space (a Dict of 1-D Boxes).
  `is_first`: Tensor(B) bool, True on the first step of an episode (the state is reset).
  `action`: Tensor(B, act_dim) in [-1, 1]; `state`: a PolicyState(deter, stoch, action).
- `batch`: dict of Tensor(B, T, ...) (numpy arrays work too) with every observation key,
  `action` (B, T, act_dim), `reward` (B, T), `is_first` (B, T) bool, `is_terminal` (B, T) bool.
  Step t of a stream stores what the agent saw and did at that step:
      obs_t           the observation at t,
      action_t        the action the policy chose AFTER seeing obs_t (what policy() returned),
      reward_t        the reward received on arriving at obs_t (0 when is_first_t),
      is_first_t      obs_t is the reset observation of a new episode,
      is_terminal_t   obs_t is terminal (crash): no value after it; False on time-limit cuts.
  After the final step of an episode comes the reset step of the next one (is_first), never a
  step that merges both. The RSSM conditions step t on action_{t-1} (zero at is_first).
  This is the reference's convention (its driver stores {obs_t, action_t} per step).
- `train_step` metrics (floats) include loss/world_model, loss/actor, loss/critic,
  world_model/kl, loss/reward, loss/decoder, loss/continue, loss/dyn, loss/rep, loss/repval,
  actor/entropy, actor/std, return_scale, imag/*, opt/grad_norm*, opt/lr, train/nonfinite_skips
  (updates skipped because the loss or a gradient was not finite; weights are then untouched),
  train/updates, train/step_seconds.

Encoders (`encoder=` group, each a `_target_`): mlp (encoders.py) and the LiDAR image encoders
cnn_polar, cnn_bev, conv1d (lidar_encoders.py: the scan rasterised in torch by lidar_images.py,
a DreamerV3 CNN from cnn.py); their configs read ${env.lidar} and ${model.cnn_depth}, and their
`decoder` node (`encoder/decoder=scan|image`) names the reconstruction (decoders.py,
lidar_decoders.py).

The trainer drives all this through the learner protocol (f1exp/learners/protocol.py):
`DreamerLearner` (learner.py, named by agent.learner) holds the agent, its replay and its Ratio.
Checkpoints use f1exp/checkpoint.py; `DreamerPolicy` (policy.py) drives with a checkpoint's
agent one observation at a time.

Replay (f1exp.dreamer.replay): `Replay.from_config(cfg.agent.replay, obs_space, act_space,
num_envs)`, `replay.add(step)` with every batch field above shaped (num_envs, ...),
`replay.sample(device)` -> a batch for train_step; `Ratio(train_ratio, B * T)(env_steps)` ->
updates due now. Both have state_dict() / load_state_dict() for checkpoints.
"""

from .agent import DreamerAgent, PolicyState, build_agent, param_summary
from .learner import DreamerLearner
from .replay import Ratio, Replay

__all__ = [
    "DreamerAgent",
    "DreamerLearner",
    "PolicyState",
    "build_agent",
    "param_summary",
    "Ratio",
    "Replay",
]

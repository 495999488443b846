"""DreamerPolicy's two speed-ups change nothing it computes, step after step (the latent samples
drawn alike) and across a reset:

- the frozen readout (f1exp.dreamer.frozen, a checkpoint's policy) acts exactly as the eager
  agent does and leaves the same recurrent state;
- `prepare` (the recurrent update run ahead of the next observation, as the ROS node does after
  publishing) gives the same actions and states as acting without it (prepared before the reset,
  the update must be thrown away)."""

import numpy as np
import torch

from f1exp.dreamer import build_agent
from f1exp.dreamer.policy import DreamerPolicy


def observations(space, count, seed):
    rng = np.random.default_rng(seed)
    return [
        {k: rng.uniform(-1, 1, s.shape).astype(np.float32).clip(0, 1) for k, s in space.items()}
        for _ in range(count)
    ]


def drive(policy, obs_seq, reset_at, prepare=True):
    policy.seed(5)  # the posterior samples its latent: the same random stream for both
    actions = []
    for t, obs in enumerate(obs_seq):
        if t == reset_at:
            policy.reset()
        actions.append(policy.act(obs))
        if prepare:
            policy.prepare()
    return np.stack(actions), policy.state


def test_frozen_readout_acts_as_the_eager_agent(space, helpers):
    torch.manual_seed(0)
    agent = build_agent(helpers.make_cfg(), space, helpers.act_space)
    obs_seq = observations(space, 12, seed=1)
    for explore in (False, True):
        eager = DreamerPolicy(agent, torch.device("cpu"), explore=explore)
        frozen = DreamerPolicy(agent, torch.device("cpu"), explore=explore, frozen_for=space)
        assert frozen._readout is not None and eager._readout is None
        (a_eager, s_eager), (a_frozen, s_frozen) = (
            drive(eager, obs_seq, reset_at=7),
            drive(frozen, obs_seq, reset_at=7),
        )
        assert np.abs(a_eager).max() > 0  # a policy that acts, so equality says something
        np.testing.assert_allclose(a_frozen, a_eager, rtol=0, atol=1e-6)
        torch.testing.assert_close(s_frozen.stoch, s_eager.stoch, rtol=0, atol=0)
        torch.testing.assert_close(s_frozen.deter, s_eager.deter, rtol=1e-6, atol=1e-6)


def test_prepare_ahead_gives_the_same_actions(space, helpers):
    torch.manual_seed(0)
    agent = build_agent(helpers.make_cfg(), space, helpers.act_space)
    obs_seq = observations(space, 12, seed=1)
    plain = drive(DreamerPolicy(agent, torch.device("cpu")), obs_seq, reset_at=7, prepare=False)
    ahead = drive(DreamerPolicy(agent, torch.device("cpu")), obs_seq, reset_at=7, prepare=True)
    np.testing.assert_array_equal(ahead[0], plain[0])
    torch.testing.assert_close(ahead[1].deter, plain[1].deter, rtol=0, atol=0)

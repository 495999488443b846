"""A checkpoint's policy runs its readout as a frozen graph (f1exp.dreamer.frozen): it must act
exactly as the eager agent does, step after step (the latent samples drawn alike), across a
reset, and leave the same recurrent state."""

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


def drive(policy, obs_seq, reset_at):
    torch.manual_seed(5)  # the posterior samples its latent: the same random stream for both
    actions = []
    for t, obs in enumerate(obs_seq):
        if t == reset_at:
            policy.reset()
        actions.append(policy.act(obs))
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

"""DreamerPolicy.prepare (the recurrent update run ahead of the next observation, as the ROS
node does after publishing) changes nothing: the same actions and states as acting without it,
including across a reset (prepared before the reset, the update must be thrown away)."""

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


def drive(policy, obs_seq, prepare, reset_at):
    torch.manual_seed(5)  # the posterior samples its latent: same random stream for both runs
    actions = []
    for t, obs in enumerate(obs_seq):
        if t == reset_at:
            policy.reset()
        actions.append(policy.act(obs))
        if prepare:
            policy.prepare()
    return np.stack(actions), policy.state.deter.clone()


def test_prepare_ahead_gives_the_same_actions(space, helpers):
    torch.manual_seed(0)
    agent = build_agent(helpers.make_cfg(), space, helpers.act_space)
    obs_seq = observations(space, 12, seed=1)
    plain = drive(DreamerPolicy(agent, torch.device("cpu")), obs_seq, False, reset_at=7)
    ahead = drive(DreamerPolicy(agent, torch.device("cpu")), obs_seq, True, reset_at=7)
    np.testing.assert_array_equal(ahead[0], plain[0])
    torch.testing.assert_close(ahead[1], plain[1], rtol=0, atol=0)

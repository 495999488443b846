"""DreamerPolicy draws its random numbers from its own generator: seeded with an episode's seed,
the episode's actions repeat exactly, whatever torch's global RNG did meanwhile; latent=mode
with the actor's mean draws nothing at all. The frozen graph and the eager agent agree."""

import numpy as np
import pytest
import torch

from f1exp.dreamer import build_agent
from f1exp.dreamer.policy import DreamerPolicy


def observations(space, count, seed=1):
    rng = np.random.default_rng(seed)
    return [
        {k: rng.uniform(0, 1, s.shape).astype(np.float32) for k, s in space.items()}
        for _ in range(count)
    ]


def episode(policy, obs_seq, seed):
    policy.seed(seed)
    policy.reset()
    torch.rand(seed * 7 + 1)  # the global RNG moved on by some amount: never read
    return np.stack([policy.act(obs) for obs in obs_seq])


@pytest.fixture
def agent(space, helpers):
    torch.manual_seed(0)
    return build_agent(helpers.make_cfg(), space, helpers.act_space)


@pytest.mark.parametrize("frozen", [False, True])
@pytest.mark.parametrize("explore", [False, True])
def test_an_episode_seed_repeats_the_episode(agent, space, frozen, explore):
    policy = DreamerPolicy(agent, torch.device("cpu"), explore, space if frozen else None)
    obs_seq = observations(space, 10)
    first, again = episode(policy, obs_seq, 3), episode(policy, obs_seq, 3)
    np.testing.assert_array_equal(first, again)
    other = episode(policy, obs_seq, 4)
    assert not np.array_equal(first, other)  # the samples do come from the seed
    stoch = [policy.state.stoch]
    episode(policy, obs_seq, 4)
    torch.testing.assert_close(policy.state.stoch, stoch[0], rtol=0, atol=0)


def test_frozen_and_eager_draw_alike(agent, space):
    obs_seq = observations(space, 10)
    eager = DreamerPolicy(agent, torch.device("cpu"), explore=True)
    frozen = DreamerPolicy(agent, torch.device("cpu"), explore=True, frozen_for=space)
    np.testing.assert_allclose(
        episode(frozen, obs_seq, 7), episode(eager, obs_seq, 7), rtol=0, atol=1e-6
    )


@pytest.mark.parametrize("frozen", [False, True])
def test_latent_mode_with_the_mean_action_draws_nothing(agent, space, frozen):
    policy = DreamerPolicy(agent, torch.device("cpu"), False, space if frozen else None, "mode")
    obs_seq = observations(space, 10)
    np.testing.assert_array_equal(episode(policy, obs_seq, 3), episode(policy, obs_seq, 4))
    policy.seed(3)
    before = policy.generator.get_state()
    episode_actions = [policy.act(obs) for obs in obs_seq]
    assert len(episode_actions) == 10 and torch.equal(policy.generator.get_state(), before)
    with pytest.raises(ValueError, match="agent.policy.latent"):
        DreamerPolicy(agent, torch.device("cpu"), latent="argmax")

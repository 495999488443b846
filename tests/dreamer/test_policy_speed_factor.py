"""agent.policy.speed_factor: the target speed a DreamerPolicy sends is the actor's times the
factor (through the action contract), and its recurrent state keeps the action it sent."""

import numpy as np
import pytest
import torch

from f1exp.dreamer import build_agent
from f1exp.dreamer.policy import DreamerPolicy
from f1exp.envs.actions import ActionScaler

ACTIONS = ActionScaler(steer_max=0.4, v_min=0.5, v_max=8.0)


@pytest.fixture
def agent(space, helpers):
    torch.manual_seed(0)
    return build_agent(helpers.make_cfg(), space, helpers.act_space)


def observations(space, count):
    rng = np.random.default_rng(2)
    return [
        {k: rng.uniform(0, 1, s.shape).astype(np.float32) for k, s in space.items()}
        for _ in range(count)
    ]


@pytest.mark.parametrize("frozen", [False, True])
def test_the_sent_speed_is_the_actors_times_the_factor(agent, space, frozen):
    graph = space if frozen else None
    obs = observations(space, 1)[0]
    plain = DreamerPolicy(agent, torch.device("cpu"), False, graph, "mode").act(obs)
    slow = DreamerPolicy(agent, torch.device("cpu"), False, graph, "mode", 0, 0.8, ACTIONS)
    sent = slow.act(obs)
    steer, speed = ACTIONS.command(*plain.tolist())
    steer_sent, speed_sent = ACTIONS.command(*sent.tolist())
    assert steer_sent == pytest.approx(steer, abs=1e-6)  # steering untouched
    # by hand: 0.8 x the actor's speed, or v_min where that is slower than the envelope allows
    assert speed_sent == pytest.approx(max(0.8 * speed, ACTIONS.v_min), abs=1e-5)
    torch.testing.assert_close(slow.state.action[0], torch.from_numpy(sent))  # what it sent


def test_a_factor_of_one_changes_nothing_and_a_slower_one_changes_the_episode(agent, space):
    obs_seq = observations(space, 8)

    def episode(policy):
        return np.stack([policy.act(o) for o in obs_seq])

    plain = episode(DreamerPolicy(agent, torch.device("cpu"), latent="mode"))
    same = episode(DreamerPolicy(agent, torch.device("cpu"), latent="mode", speed_factor=1.0,
                                 actions=ACTIONS))  # fmt: skip
    slow = DreamerPolicy(agent, torch.device("cpu"), latent="mode", speed_factor=0.5,
                         actions=ACTIONS)  # fmt: skip
    np.testing.assert_array_equal(plain, same)
    slowed = episode(slow)
    # from the second step on the steering differs too: the world model filtered the slower
    # action it was fed, not the actor's
    assert not np.allclose(plain[1:, 0], slowed[1:, 0], atol=1e-6)


def test_a_factor_that_is_not_positive_or_lacks_the_contract_is_refused(agent):
    cpu = torch.device("cpu")
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="agent.policy.speed_factor must be > 0"):
            DreamerPolicy(agent, cpu, speed_factor=bad, actions=ACTIONS)
    with pytest.raises(ValueError, match="needs the action contract"):
        DreamerPolicy(agent, cpu, speed_factor=0.9)


def test_the_policy_config_reaches_a_checkpoint_and_the_periodic_evaluation(tmp_path):
    import gymnasium as gym
    from omegaconf import OmegaConf

    from f1exp.agents.build import policy_context
    from f1exp.checkpoint import save_checkpoint
    from f1exp.config import compose
    from f1exp.learners.protocol import build_learner
    from f1exp.sensors.observation import ObservationContract

    cfg = compose(["experiments=smoke", "agent=dreamer"])
    contract = ObservationContract.from_env(cfg.env)
    torch.manual_seed(0)
    learner = build_learner(cfg, contract.observation_space(),
                            gym.spaces.Box(-1.0, 1.0, (2,), np.float32), "cpu")  # fmt: skip
    path = tmp_path / "agent.pt"
    save_checkpoint(path, {"config": OmegaConf.to_container(cfg, resolve=True),
                           "agent": learner.state_dict(), "counters": {},
                           "contract": contract.to_dict()})  # fmt: skip
    obs = {k: np.full(s.shape, 0.5, np.float32) for k, s in contract.observation_space().items()}
    context = policy_context(cfg)
    speeds = {}
    for f in (1.0, 0.7):
        policy = DreamerPolicy.from_checkpoint(context, path=path, latent="mode", speed_factor=f)
        speeds[f] = context.actions.command(*policy.act(obs).tolist())[1]
    assert 0.7 * speeds[1.0] > context.actions.v_min  # the case where the factor shows
    assert speeds[0.7] == pytest.approx(0.7 * speeds[1.0], abs=1e-5)
    learner.acting = OmegaConf.create({"latent": "mode", "action": "mean", "speed_factor": 0.7})
    assert learner.policy().speed_factor == 0.7 and learner.policy().actions == context.actions

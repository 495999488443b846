"""GiveWay (agent=ftg_traffic, pure_pursuit_traffic) behind a slower car: follows where the road
is too narrow to pass, passes where it is wide (pure pursuit on its line, past a car beside it),
and never runs into it; plain follow-the-gap and pure pursuit do run into it."""

import pytest
from omegaconf import OmegaConf

import f1exp
from f1exp.agents.build import make_policy, policy_context
from f1exp.agents.policy import with_pose
from f1exp.config import compose

RACE = ("sim=single_track", "track=oval", "env.lidar.noise_std=0", "race.contact=none")
NARROW, WIDE = "track.width=1.0", "track.width=2.2"  # two 0.31 m cars side by side need ~0.9 m


def race(agent, road, steps=300):
    """car_0 (agent) starts 4 m behind car_1 (FTG at about 1 m/s): (car_0's steps in contact
    with car_1, car_0's final race position)."""
    overrides = (*RACE, road)
    env = f1exp.make_parallel_env(*overrides)
    context = policy_context(compose(list(overrides)), env.observation_space("car_0"))
    fast = make_policy(compose([*overrides, f"agent={agent}"]).agent.policy, context)
    ftg = compose([*overrides, "agent=ftg"]).agent.policy
    slow = make_policy(OmegaConf.merge(ftg, {"speed_max": 1.2, "speed_min": 1.0}), context)
    track = env.track
    obs, infos = env.reset(seed=0, options={"poses": [track.pose_at(1.0), track.pose_at(5.0)]})
    touching = 0
    for _ in range(steps):
        own = with_pose(fast, obs["car_0"], infos["car_0"]["pose"])  # pure pursuit's pose
        obs, _, _, _, infos = env.step({"car_0": fast.act(own), "car_1": slow.act(obs["car_1"])})
        assert env.agents == ["car_0", "car_1"]  # nobody leaves the road
        touching += any(c["cause"] == "car" for c in infos["car_0"]["contacts"])
    return touching, infos["car_0"]["position"]


@pytest.mark.parametrize("agent", ["ftg", "pure_pursuit"])
def test_plain_drivers_run_into_a_slower_car_they_cannot_pass(agent):
    touching, _ = race(agent, NARROW)
    assert touching > 0


@pytest.mark.parametrize(
    ("agent", "road", "position"),
    [
        ("ftg_traffic", NARROW, 2),
        ("ftg_traffic", WIDE, 1),
        ("pure_pursuit_traffic", NARROW, 2),
        # the slow FTG car keeps off the wide road's centerline: pure pursuit passes on its line
        ("pure_pursuit_traffic", WIDE, 1),
    ],
)
def test_give_way_follows_or_passes_without_contact(agent, road, position):
    assert race(agent, road) == (0, position)

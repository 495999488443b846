"""The multi-car ParallelEnv: PettingZoo's API test, the grid, the contact rules, race order."""

import math

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import f1exp
from f1exp.envs.race_rules import race_order

RACE_ENV_KEYS = {
    "pose", "speed", "scan", "progress", "total_progress", "lap", "lap_times", "collision",
    "wrong_way", "time", "nonfinite_actions", "domain",
}  # fmt: skip
FAST = ("sim=single_track", "track=oval", "env.lidar.noise_std=0")
FULL, SLOWEST = np.array([0.0, 1.0]), np.array([0.0, -1.0])  # straight at v_max / v_min


def test_the_default_env_is_two_cars_and_passes_the_pettingzoo_api_test():
    env = f1exp.make_parallel_env()
    assert env.possible_agents == ["car_0", "car_1"]
    with pytest.warns(UserWarning, match="unknown reset option"):
        parallel_api_test(env, num_cycles=50)
    single = f1exp.make_env()
    assert env.observation_space("car_1") == single.observation_space
    assert env.action_space("car_0") == single.action_space


def test_cars_start_on_a_staggered_grid_behind_the_line_in_race_order():
    env = f1exp.make_parallel_env(*FAST, "race.cars=3")
    _, infos = env.reset(seed=0)
    track, length = env.track, env.track.length
    for k, agent in enumerate(env.possible_agents):
        info = infos[agent]
        assert RACE_ENV_KEYS <= set(info)
        behind = 0.5 + 1.5 * k  # conf/race/default.yaml grid
        s, lateral, _ = track.project(info["pose"][:2])
        assert (float(s) - (length - behind)) == pytest.approx(0.0, abs=1e-6)
        assert float(lateral) == pytest.approx(0.3 if k % 2 == 0 else -0.3, abs=1e-6)
        assert info["total_progress"] == pytest.approx(-behind / length)
        assert info["position"] == k + 1
        assert info["contacts"] == []


def test_race_order_follows_progress_ties_by_grid_slot():
    assert race_order([0.2, 1.1, -0.1]) == [2, 1, 3]
    assert race_order([0.5, 0.5]) == [1, 2]


def crash(rule, **more):
    """car_0 at full speed into car_1 crawling 4 m ahead: (the steps' results, the env)."""
    env = f1exp.make_parallel_env(*FAST, f"race.contact={rule}", *more.get("overrides", ()))
    poses = [env.track.pose_at(2.0), env.track.pose_at(6.0)]
    env.reset(seed=0, options={"poses": poses})
    steps = []
    for _ in range(75):  # 3 s: the 3.42 m gap closes within 1.5 s
        steps.append(env.step({a: FULL if a == "car_0" else SLOWEST for a in env.agents}))
        if steps[-1][4]["car_0"]["contacts"]:
            break
    return steps, env


@pytest.mark.parametrize("sim", ["single_track", "mujoco"])
def test_the_cars_scans_measured_in_one_call_are_each_cars_own(sim):
    # The env measures and pools every racing car's scan in one call (ScanBatch); with the
    # batching off each car measures its own: the same race, bit for bit, with LiDAR noise and
    # dropout drawn per car, through a contact (car_0 into car_1, race.contact=none) and after
    # a car has left the race.
    from f1exp.sim.randomize import DomainRandomizer

    overrides = (f"sim={sim}", "track=oval", "env.lidar.noise_std=0.03", "race.contact=none")
    batched, alone = (f1exp.make_parallel_env(*overrides) for _ in range(2))
    alone._pooling = None  # every car measures its own
    sensors = DomainRandomizer({"lidar_noise_std": [0.0, 0.05], "lidar_dropout": [0.0, 0.2]})
    for seat in (*batched.seats, *alone.seats):
        seat.randomizer = sensors  # each car's noise and dropout drawn at reset
    poses = [batched.track.pose_at(2.0), batched.track.pose_at(5.0)]
    runs = []
    for env in (batched, alone):
        env.reset(seed=4, options={"poses": poses})
        steps = []
        for t in range(70):
            actions = {a: FULL if a == "car_0" else SLOWEST for a in env.agents}
            if t == 60:
                env.agents = ["car_1"]  # car_0 leaves the race: one car measured
                actions = {"car_1": FULL}
            steps.append(env.step(actions))
        runs.append(steps)
    contacts = 0
    for (obs, rew, term, _, info), (obs2, rew2, term2, _, info2) in zip(*runs, strict=True):
        assert obs.keys() == obs2.keys() and rew == rew2 and term == term2
        for agent in obs:
            for key in obs[agent]:
                assert np.array_equal(obs[agent][key], obs2[agent][key])
            assert np.array_equal(info[agent]["scan"], info2[agent]["scan"])
            assert info[agent]["contacts"] == info2[agent]["contacts"]
            contacts += bool(info[agent]["contacts"])
    assert contacts > 0  # the race went through a contact
    assert 0.0 < batched.seats[1].sensor.dropout != batched.seats[0].sensor.dropout


def test_contact_end_ends_the_race_of_the_car_at_fault_only():
    steps, env = crash("end")
    _, rewards, terminations, truncations, infos = steps[-1]
    assert infos["car_0"]["contacts"] == [{"cause": "car", "other": 1, "at_fault": True}]
    assert infos["car_1"]["contacts"] == [{"cause": "car", "other": 0, "at_fault": False}]
    assert terminations == {"car_0": True, "car_1": False}
    assert env.agents == ["car_1"]
    assert not infos["car_0"]["collision"]  # not a wall
    # the episode record says why: the race's rule, not a collision nor the caller's stop
    assert infos["car_0"]["end_reason"] == "car_contact"
    assert infos["car_1"]["end_reason"] is None
    # The retired car stands; the other races on past nothing.
    out = env.step({"car_1": FULL})
    assert set(out[0]) == {"car_1"}


def test_contact_penalty_costs_the_car_at_fault_and_races_on():
    steps, clean = crash("penalty", overrides=["race.contact_penalty=2.5"])
    _, rewards, terminations, _, infos = steps[-1]
    assert infos["car_0"]["reward_terms"]["car_contact"] == -2.5
    others = sum(v for k, v in infos["car_0"]["reward_terms"].items() if k != "car_contact")
    assert rewards["car_0"] == pytest.approx(others - 2.5)
    assert "car_contact" not in infos["car_1"]["reward_terms"]
    assert terminations == {"car_0": False, "car_1": False}


def test_contact_none_only_reports_it():
    steps, env = crash("none")
    _, _, terminations, _, infos = steps[-1]
    assert infos["car_0"]["contacts"][0]["at_fault"]
    assert terminations == {"car_0": False, "car_1": False}
    assert "car_contact" not in infos["car_0"]["reward_terms"]
    assert infos["car_0"]["end_reason"] is None


def test_each_car_sees_the_other_on_its_lidar():
    env = f1exp.make_parallel_env(*FAST, "env.lidar.beams=1081", "env.lidar.downsample=1")
    me = env.track.pose_at(2.0)
    yaw = me[2]
    # the other car's body centre 3 m ahead of car_0's sensor, end on
    centre = me[:2] + (0.275 + 3.0) * np.array([math.cos(yaw), math.sin(yaw)])
    other = [*(centre - 0.1651 * np.array([math.cos(yaw), math.sin(yaw)])), yaw]
    _, infos = env.reset(seed=0, options={"poses": [me, other]})
    assert infos["car_0"]["scan"][540] == pytest.approx(3.0 - 0.29, abs=1e-9)
    assert infos["car_0"]["position"] == 2  # behind the other car


def test_reward_race_pays_the_gap_closed_and_contact_at_fault_only():
    """reward=race, car_0 at full speed into car_1 crawling ahead: each step car_0's gap term is
    0.625 x (its metres minus car_1's), car_1 (leading) gets none; at the contact car_0 (at
    fault) pays a quarter lap at 1.25 per metre, car_1 nothing."""
    steps, env = crash("none", overrides=["reward=race"])
    length = env.track.length
    for _, rewards, _, _, infos in steps:
        terms = infos["car_0"]["reward_terms"]
        assert infos["car_1"]["reward_terms"]["gap"] == 0.0
        assert rewards["car_0"] == pytest.approx(sum(terms.values()))
    gained = sum(s[4]["car_0"]["reward_terms"]["progress"] for s in steps) / 1.25
    held = sum(s[4]["car_1"]["reward_terms"]["progress"] for s in steps) / 1.25
    closed = sum(s[4]["car_0"]["reward_terms"]["gap"] for s in steps) / 0.625
    assert closed == pytest.approx(gained - held) and closed > 2.0  # most of the 3.42 m
    last = steps[-1][4]
    assert last["car_0"]["reward_terms"]["contact"] == pytest.approx(-0.25 * length * 1.25)
    assert last["car_1"]["reward_terms"]["contact"] == 0.0


def test_reward_race_pays_an_overtake_to_the_car_that_passed():
    """car_1 at full speed beside car_0 held at the slowest speed: when it leads by the margin it
    gets the bonus, car_0 gives it back."""
    env = f1exp.make_parallel_env(*FAST, "reward=race", "race.contact=none")
    poses = [env.track.pose_at(4.0, 0.4), env.track.pose_at(2.0, -0.4)]
    env.reset(seed=0, options={"poses": poses})
    for _ in range(75):
        _, _, _, _, infos = env.step({"car_0": SLOWEST, "car_1": FULL})
        if infos["car_1"]["reward_terms"]["overtake"]:
            break
    assert infos["car_1"]["reward_terms"]["overtake"] == 12.5
    assert infos["car_0"]["reward_terms"]["overtake"] == -12.5
    assert infos["car_1"]["position"] == 1


def test_contact_is_charged_once_penalty_rule_and_reward_term_refused_together():
    with pytest.raises(ValueError, match=r"race.contact=penalty and the reward's ContactPenalty"):
        f1exp.make_parallel_env(*FAST, "reward=race", "race.contact=penalty")
    for ok in (("reward=race", "race.contact=none"), ("reward=race", "race.contact=penalty",
                                                      "reward.terms.contact=null")):  # fmt: skip
        f1exp.make_parallel_env(*FAST, *ok).close()


def test_cars_may_drive_under_their_own_contract_on_one_lidar():
    from f1exp.config import compose
    from f1exp.envs.multi_car import build_parallel_env

    cfg = compose(list(FAST))
    fast = cfg.env.copy()
    fast.speed_scale, fast.action.v_max = 8.0, 8.0
    env = build_parallel_env(cfg, car_envs=[cfg.env, fast])
    assert [seat.contract.v_max for seat in env.seats] == [cfg.env.action.v_max, 8.0]
    other = cfg.env.copy()
    other.lidar.beams = 540
    with pytest.raises(ValueError, match=r"car 1 needs env.lidar.beams=540.*one LiDAR"):
        build_parallel_env(cfg, car_envs=[cfg.env, other])


def test_a_new_track_each_episode_for_every_car():
    env = f1exp.make_parallel_env("sim=single_track", "track=generator",
                                  "env.new_track_each_episode=true")  # fmt: skip
    env.reset(seed=1)
    first = env.track.length
    obs, _, _, _, _ = env.step({a: FULL for a in env.agents})
    env.reset(seed=2)
    assert env.track.length != first
    assert all(seat.track is env.track for seat in env.seats)
    assert set(env.step({a: FULL for a in env.agents})[0]) == {"car_0", "car_1"}

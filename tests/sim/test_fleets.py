"""Several cars in both backends: each LiDAR sees the other car's body exactly (never its own),
car-car contacts with their fault, one car driving into a stopped one."""

import math

import numpy as np
import pytest
from hydra.utils import instantiate
from omegaconf import OmegaConf

from f1exp.config import group_option
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.fleet import build_fleet

VEHICLE = instantiate(group_option("vehicle", "f1tenth"))
# An odd beam count: beam 54 points straight ahead.
LIDAR = LidarSensor(beams=109, fov=4.7, max_range=30.0, min_range=0.0, noise_std=0.0,
                    offset=0.275)  # fmt: skip
FRONT = 54
# s = 0 starts 20 m of straight road, 2.2 m wide, along +x.
TRACK = instantiate(
    OmegaConf.merge(group_option("track", "oval"), {"straight_length": 40.0, "width": 2.2})
)
SIMS = [("single_track", "planar"), ("mujoco", "planar"), ("mujoco", "mujoco")]


def fleet(sim, caster, cars=2):
    cfg = OmegaConf.merge(group_option("sim", sim), {"lidar_caster": caster})
    return build_fleet(cfg, track=TRACK, vehicle=VEHICLE, lidar=LIDAR, cars=cars, fault_speed=0.05)


@pytest.fixture(scope="module", params=SIMS, ids=["-".join(p) for p in SIMS])
def pair(request):
    return fleet(*request.param)


def ahead(pose, distance, yaw):
    """The base_link pose of a car whose body centre lies `distance` ahead of the sensor of a
    car at `pose`, turned `yaw` from it."""
    x, y, heading = pose
    sensor = np.array([x, y]) + LIDAR.offset * np.array([math.cos(heading), math.sin(heading)])
    centre = sensor + distance * np.array([math.cos(heading), math.sin(heading)])
    turn = heading + yaw
    return np.array(
        [*(centre - VEHICLE.body_offset * np.array([math.cos(turn), math.sin(turn)])), turn]
    )


@pytest.mark.parametrize(("yaw", "half"), [(math.pi / 2, 0.155), (0.0, 0.29)])
def test_the_front_beam_reads_the_other_cars_near_face(pair, yaw, half):
    # Broadside the near face is half the width (0.31 / 2) short of the body centre, end on
    # half the length (0.58 / 2); the walls are 1.1 m to each side, the next bend 20 m ahead.
    me = TRACK.pose_at(2.0)
    pair.reset([me, ahead(me, 3.0, yaw)])
    assert pair.scan(0)[FRONT] == pytest.approx(3.0 - half, abs=1e-6)
    assert pair.contacts(0) == pair.contacts(1) == []


def test_a_car_never_sees_itself(pair):
    # The other car 15 m behind: the scan is the walls' alone, as the one-car backend casts it.
    me = TRACK.pose_at(16.0)
    pair.reset([me, TRACK.pose_at(1.0)])
    alone = pair._walls.cast(me) if hasattr(pair, "_walls") else pair.cars[0].rays.cast(me)
    np.testing.assert_allclose(pair.scan(0), alone, atol=1e-9)


@pytest.mark.parametrize("sim", ["single_track", "mujoco"])
def test_driving_into_a_stopped_car_is_a_car_contact_at_the_drivers_fault(sim):
    cars = fleet(sim, "planar")
    stopped = TRACK.pose_at(6.0)
    cars.reset([TRACK.pose_at(2.0), stopped])
    found = []
    for _ in range(100):  # 4 s at 25 Hz; the gap of 3.42 m closes within 2 s at 3 m/s
        cars.step([(0.0, 3.0), (0.0, 0.0)])
        found.append((cars.contacts(0), cars.contacts(1)))
        if found[-1][0]:
            break
    hitter, hit = found[-1]
    assert [(c.cause, c.other, c.at_fault) for c in hitter] == [("car", 1, True)]
    assert [(c.cause, c.other, c.at_fault) for c in hit] == [("car", 0, False)]
    # The hitter's nose is at the other's tail: base_links one body length apart, give or take
    # a step's travel (single_track puts it back where the step began; MuJoCo's bodies push).
    gap = cars.state(1).x - cars.state(0).x
    assert VEHICLE.length - 0.02 < gap < VEHICLE.length + 3.0 * cars.control_dt + 1e-9


def test_one_car_fleets_match_the_one_car_backends():
    for sim in ("single_track", "mujoco"):
        cfg = OmegaConf.merge(group_option("sim", sim), {"lidar_caster": "planar"})
        alone = instantiate(cfg)(track=TRACK, vehicle=VEHICLE, lidar=LIDAR)
        one = fleet(sim, "planar", cars=1)
        pose = TRACK.pose_at(3.0, 0.2)
        alone.reset(pose)
        one.reset([pose])
        for _ in range(20):
            a, b = alone.step(0.1, 2.0), one.step([(0.1, 2.0)])[0]
        assert a == b
        np.testing.assert_array_equal(alone.scan(), one.scan(0))


def test_mujocos_planar_car_boxes_are_its_chassis_geoms():
    # The planar scan's boxes come from the cars' base_link poses and the footprint: they must
    # be MuJoCo's own chassis boxes (geom pose and size) as the cars steer and yaw.
    cars = fleet("mujoco", "planar")
    cars.reset([TRACK.pose_at(2.0), TRACK.pose_at(6.0, 0.3)])
    for _ in range(15):
        cars.step([(0.3, 2.0), (-0.2, 1.0)])
    d, m = cars.data, cars.model
    for k, car in enumerate(cars.cars):
        half = m.geom_size[car.geom, :2]
        local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * half
        axes = d.geom_xmat[car.geom].reshape(3, 3)[:2, :2]
        geom_box = local @ axes.T + d.geom_xpos[car.geom, :2]
        assert abs(cars.state(k).yaw - TRACK.pose_at(2.0 + 4.0 * k)[2]) > 0.05  # it has turned
        np.testing.assert_allclose(cars._boxes[k], geom_box, atol=1e-9)


def test_mujocos_sensor_path_for_cars_apart_matches_the_contact_list_path():
    # While no two cars can meet in a period, MujocoCars counts wall contacts by its sensors;
    # forced onto the contact list every physics step it must give the same states and
    # contacts: car 1 steering into the wall far from car 0, then car 0 driving into car 1.
    fast, listed = fleet("mujoco", "planar"), fleet("mujoco", "planar")
    listed._apart = lambda: False
    seen = {"wall while apart": 0, "car": 0}
    scenes = [([TRACK.pose_at(2.0), TRACK.pose_at(7.0)], [(0.0, 0.0), (0.4, 1.5)]),
              ([TRACK.pose_at(2.0), TRACK.pose_at(6.0)], [(0.0, 3.0), (0.0, 0.0)])]  # fmt: skip
    for poses, commands in scenes:
        fast.reset(poses)
        listed.reset(poses)
        for _ in range(60):
            apart = fast._apart()
            assert fast.step(commands) == listed.step(commands)
            contacts = [fast.contacts(k) for k in range(2)]
            assert contacts == [listed.contacts(k) for k in range(2)]
            seen["wall while apart"] += apart and any(c.cause == "wall" for c in contacts[1])
            seen["car"] += any(c.cause == "car" for c in contacts[0])
    assert seen["wall while apart"] > 0 and seen["car"] > 0, seen

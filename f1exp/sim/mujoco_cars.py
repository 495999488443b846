"""sim=mujoco with several cars: N car bodies in one MuJoCo model, each with its own actuators.

Car k is the one car of f1exp.sim.mujoco_backend (mujoco_car.car_mjcf, names prefixed `car{k}_`)
with its body box in a geom group of its own kind (CAR_BODY_GROUP) and contact bits that let
body boxes touch each other (CAR_BIT) as well as the walls. The physics step, steering ramp,
drive-force limit and contact timing are those of MujocoBackend, for every car at once.

Contacts: while two cars could meet within the control period, the contact list is read after
every physics step; a pair of body boxes is a car-car contact (its fault,
f1exp.sim.cars.drives_into, judged from the velocities at the first physics step of the period
that has it), a body box with anything else a wall contact (wheels touch only the ground). When
no two can (`_apart`), each car's chassis contact sensor counts its wall contacts, as the one-car
backend's does. The bodies push each other as MuJoCo's contacts do.

LiDAR: the walls through the configured caster (as for one car), then the other cars' body
boxes, never the own car's: with `lidar_caster=planar` cast exactly in 2-D on the boxes at
their geoms' current poses, every car's scan in one compiled call per step
(PlanarRayCaster.cast_many), with `mujoco` by mj_multiRay against the body boxes
alone (CAR_BODY_GROUP, static geoms skipped, the own chassis excluded) at the LiDAR's height.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.base import CarState
from f1exp.sim.cars import (
    Contact,
    contact_reach,
    drives_into,
    footprint_corners,
)
from f1exp.sim.fleet import Fleet
from f1exp.sim.lidar_casters import build_caster
from f1exp.sim.mujoco_car import (
    STEER_JOINTS,
    CarSpec,
    ackermann,
    bicycle_angle,
    car_mjcf,
    chassis_contact_sensor,
)
from f1exp.sim.scene import BODY_BIT, RayScene, WallSpec, collision_xml
from f1exp.sim.vehicle import VehicleParams

# Beside scene.py's groups (0-3) and bits (1, 2, 4): the body boxes the other cars' rays see,
# and the bit by which body boxes collide with each other.
CAR_BODY_GROUP, CAR_BIT = 4, 8
WHEELS = ("wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr")


class _Car:
    """One car's addresses in the shared model."""

    def __init__(self, m: mujoco.MjModel, prefix: str) -> None:
        joints = ("x", "y", "z", "yaw", *STEER_JOINTS)
        self.q = {j: int(m.joint(prefix + j).qposadr[0]) for j in joints}
        self.v = {j: int(m.joint(prefix + j).dofadr[0]) for j in ("x", "y", "yaw")}
        self.wheel_dofs = [int(m.joint(prefix + j).dofadr[0]) for j in WHEELS]
        self.steer_act = [int(m.actuator(prefix + a).id) for a in STEER_JOINTS]
        self.drive = int(m.actuator(prefix + "drive").id)
        self.geom = int(m.geom(prefix + "chassis").id)
        self.body = int(m.body(prefix + "chassis").id)
        self.steer_cmd = 0.0  # the bicycle angle its two knuckle targets hold


class MujocoCars(Fleet):
    """`cars` cars in one MuJoCo model (`fault_speed`: f1exp.sim.cars); the other arguments
    are conf/sim/mujoco.yaml's."""

    def __init__(
        self,
        *,
        track,
        cars: int,
        fault_speed: float,
        vehicle: VehicleParams,
        lidar: LidarSensor,
        timestep: float,
        control_dt: float,
        integrator: str,
        gravity: float,
        lidar_height: float,
        lidar_near_range: float | None,
        lidar_caster: str,
        walls: WallSpec,
        car: CarSpec,
    ) -> None:
        self.substeps = round(control_dt / timestep) if timestep > 0 else 0
        if (
            control_dt <= 0
            or self.substeps < 1
            or abs(self.substeps * timestep - control_dt) > (1e-9 * control_dt)
        ):
            raise ValueError(
                f"sim.control_dt={control_dt} must be a whole multiple of sim.timestep={timestep}"
            )
        bottom = car.ground_clearance
        if not (
            0 < lidar_height < walls.height and bottom < lidar_height < bottom + car.body_height
        ):
            raise ValueError(
                f"sim.lidar_height={lidar_height} must lie below sim.walls.height and within the "
                f"cars' body boxes (sim.car.ground_clearance to + body_height), or beams miss them"
            )
        self.count, self.control_dt, self.timestep = cars, control_dt, timestep
        self.vehicle, self.lidar, self.spec, self.lidar_height = vehicle, lidar, car, lidar_height
        self.footprint, self.fault_speed = vehicle.footprint, float(fault_speed)
        bodies, actuators = [], []
        for k in range(cars):
            b, a = car_mjcf(car, vehicle, f"car{k}_", CAR_BODY_GROUP, BODY_BIT | CAR_BIT, CAR_BIT)
            bodies.append(b)
            actuators.append(a)
        wall_lines = [track.left_wall, track.right_wall]
        option = (
            f'timestep="{timestep:.12g}" integrator="{integrator}" gravity="0 0 {-gravity:.12g}"'
        )
        # per car, its body box's contact count (MujocoBackend's sensor): the wall contacts of a
        # period in which no two cars can meet, without reading the contact list every step
        sensors = "".join(chassis_contact_sensor(f"car{k}_") for k in range(cars))
        xml = collision_xml(
            wall_lines,
            walls,
            ground_friction=vehicle.mu,
            option=option,
            bodies="\n".join(bodies),
            actuators="".join(actuators),
            sensors=sensors,
        )
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        # MjData builds a new numpy view at every attribute read; its buffers never move
        d = self.data
        self._qpos, self._qvel, self._ctrl, self._sensordata = d.qpos, d.qvel, d.ctrl, d.sensordata
        self._walls = build_caster(
            lidar_caster,
            wall_lines,
            lambda: RayScene(wall_lines, walls),
            lidar,
            lidar_height,
            lidar_near_range,
        )
        self.cars = [_Car(self.model, f"car{k}_") for k in range(cars)]
        self._car_of_geom = {c.geom: k for k, c in enumerate(self.cars)}
        self._pose_adr = np.array([[c.q["x"], c.q["y"], c.q["yaw"]] for c in self.cars])
        self._sensor_adr = [int(self.model.sensor(f"car{k}_chassis_contacts").adr[0])
                            for k in range(cars)]  # fmt: skip
        self._reach = contact_reach(vehicle.footprint)
        self._drive_force = vehicle.m * vehicle.a_max
        # planar: the other cars' boxes cast in 2-D, as the walls (exact, tenfold faster than
        # mj_multiRay, which visits every wall geom of this model per ray)
        self._planar = lidar_caster == "planar"
        self._scans: np.ndarray | None = None
        self._group = np.zeros(6, np.uint8)
        self._group[CAR_BODY_GROUP] = 1
        angles = lidar.angles()
        self._cos, self._sin = np.cos(angles), np.sin(angles)
        self._contacts: list[list[Contact]] = [[] for _ in self.cars]
        self._walls_hit, self._faults = [False] * self.count, [False] * self.count

    # -- Fleet -------------------------------------------------------------------------------------

    def reset(self, poses: Sequence, speeds: Sequence[float] | None = None) -> list[CarState]:
        speeds = [0.0] * self.count if speeds is None else list(speeds)
        if len(poses) != self.count or len(speeds) != self.count:
            raise ValueError(f"a reset needs {self.count} poses and speeds (race.cars)")
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        for c, pose, speed in zip(self.cars, poses, speeds, strict=True):
            x, y, yaw = (float(v) for v in pose)
            d.qpos[c.q["x"]], d.qpos[c.q["y"]], d.qpos[c.q["yaw"]] = x, y, yaw
            d.qvel[c.v["x"]], d.qvel[c.v["y"]] = speed * math.cos(yaw), speed * math.sin(yaw)
            d.qvel[c.wheel_dofs] = speed / self.spec.wheel_radius
            d.ctrl[c.drive] = speed
            c.steer_cmd = 0.0
        mujoco.mj_forward(m, d)
        walls, faults = self._touching({})
        self._contacts = self._report(walls, faults)
        self._find_boxes()
        return [self.state(i) for i in range(self.count)]

    def step(self, commands: Sequence[tuple[float, float]]) -> list[CarState]:
        if len(commands) != self.count:
            raise ValueError(f"a step needs {self.count} (steer, speed) commands (race.cars)")
        veh, m, d, ctrl = self.vehicle, self.model, self.data, self._ctrl
        targets = []
        for c, (steer, speed) in zip(self.cars, commands, strict=True):
            targets.append(min(max(float(steer), veh.s_min), veh.s_max))
            ctrl[c.drive] = min(max(float(speed), veh.v_min), veh.v_max)
            self._limit_drive_force(c)
        down, up = veh.sv_min * self.timestep, veh.sv_max * self.timestep
        # Cars apart: only walls can touch them this period, which the sensors count (as
        # MujocoBackend's); else the contact list after every physics step, for the fault.
        apart = self._apart()
        walls: set[int] = set()
        faults: dict[tuple[int, int], tuple[bool, bool]] = {}
        touched = [0.0] * self.count
        sensordata, sensors = self._sensordata, self._sensor_adr
        # the cars whose bicycle angle still moves towards its target (once there, it stands)
        ramping = [(c, t) for c, t in zip(self.cars, targets, strict=True) if c.steer_cmd != t]
        for i in range(self.substeps):
            for c, target in ramping:
                new = c.steer_cmd + min(max(target - c.steer_cmd, down), up)
                c.steer_cmd = new
                left, right = c.steer_act
                ctrl[left], ctrl[right] = ackermann(new, veh.wheelbase, self.spec.track_width)
            if ramping:
                ramping = [(c, t) for c, t in ramping if c.steer_cmd != t]
            mujoco.mj_step2(m, d)
            if not apart:
                mujoco.mj_step1(m, d)  # the new state's contacts
                hit, faults = self._touching(faults)
                walls |= hit
                continue
            if i:  # the sensors now describe the state this physics step started from
                for k, adr in enumerate(sensors):
                    touched[k] += sensordata[adr]
            mujoco.mj_step1(m, d)
        if apart:  # the period's last state, whose contacts no sensor has counted yet
            walls, faults = self._touching(faults)
            walls |= {k for k, n in enumerate(touched) if n > 0}
        self._contacts = self._report(walls, faults)
        self._find_boxes()
        return [self.state(i) for i in range(self.count)]

    def scan(self, car: int) -> np.ndarray:
        if self._planar and self.count > 1:  # every car's scan in one compiled call per step
            return self._cast_all()[car].copy()  # the caller's to keep or change
        pose = self._pose(car)
        ranges = self._walls.cast(pose)
        if self.count == 1:
            return ranges
        x, y, yaw = pose
        c, s = math.cos(yaw), math.sin(yaw)
        point = np.array([x + self.lidar.offset * c, y + self.lidar.offset * s, self.lidar_height])
        vec = np.zeros((self.lidar.beams, 3))
        vec[:, 0] = c * self._cos - s * self._sin
        vec[:, 1] = s * self._cos + c * self._sin
        dist = np.empty(self.lidar.beams)
        geomid = np.empty(self.lidar.beams, np.int32)
        mujoco.mj_multiRay(
            self.model, self.data, point, vec.reshape(-1), self._group,
            0,  # flg_static: the walls (static) are the caster's business
            self.cars[car].body,  # bodyexclude: the own chassis box
            geomid, dist, None, self.lidar.beams, self.lidar.max_range,
        )  # fmt: skip
        hit = dist >= 0.0
        ranges[hit] = np.minimum(ranges[hit], dist[hit])
        return ranges

    def scans(self, cars) -> np.ndarray:
        if self._planar and self.count > 1:
            scans = self._cast_all()  # the fleet's own: the caller reads it (Fleet.scans)
            return scans if len(cars) == self.count else scans[list(cars)]
        return super().scans(cars)

    def _cast_all(self) -> np.ndarray:
        if self._scans is None:
            poses = [self._pose(k) for k in range(self.count)]
            self._scans = self._walls.cast_many(poses, self._boxes)
        return self._scans

    def _find_boxes(self) -> None:
        """Every car's body box in the plane (cars, 4, 2), for the scans: the chassis box is
        the footprint at base_link (car_mjcf places it there, and the chassis only yaws, so it
        stands upright across the LiDAR's height)."""
        self._boxes = footprint_corners(self.footprint, self._qpos[self._pose_adr])
        self._scans = None  # this state's, cast at the first scan() call (planar)

    def state(self, car: int) -> CarState:
        c, qpos, qvel = self.cars[car], self._qpos, self._qvel
        steer = bicycle_angle(
            float(qpos[c.q["steer_left"]]), float(qpos[c.q["steer_right"]]),
            self.vehicle.wheelbase, self.spec.track_width,
        )  # fmt: skip
        return CarState(
            x=float(qpos[c.q["x"]]),
            y=float(qpos[c.q["y"]]),
            yaw=float(qpos[c.q["yaw"]]),
            speed=self._speed(c),
            steer=steer,
            yaw_rate=float(qvel[c.v["yaw"]]),
        )

    def contacts(self, car: int) -> list[Contact]:
        return list(self._contacts[car])

    def wall_contact(self, car: int) -> bool:
        return self._walls_hit[car]

    def at_fault(self, car: int) -> bool:
        return self._faults[car]

    def faults(self) -> list[bool]:
        return list(self._faults)

    # -- helpers --------------------------------------------------------------------------------

    def _pose(self, car: int) -> tuple[float, float, float]:
        c, qpos = self.cars[car], self._qpos
        return float(qpos[c.q["x"]]), float(qpos[c.q["y"]]), float(qpos[c.q["yaw"]])

    def _speed(self, c: _Car) -> float:
        yaw, qvel = float(self._qpos[c.q["yaw"]]), self._qvel
        return float(qvel[c.v["x"]]) * math.cos(yaw) + float(qvel[c.v["y"]]) * math.sin(yaw)

    def _apart(self) -> bool:
        """Whether no two body boxes can touch within the coming control period: each pair's
        centres farther apart than the boxes' reach plus twice what both could travel in it
        (speed, the box centre's swing about the rear axle, full acceleration)."""
        qvel, dt, ahead = self._qvel, self.control_dt, self.footprint.center_offset
        centres, travel = [], []
        for k, c in enumerate(self.cars):
            x, y, yaw = self._pose(k)
            centres.append((x + ahead * math.cos(yaw), y + ahead * math.sin(yaw)))
            speed = math.hypot(float(qvel[c.v["x"]]), float(qvel[c.v["y"]]))
            swing = abs(float(qvel[c.v["yaw"]])) * abs(ahead)
            travel.append((speed + swing) * dt + self.vehicle.a_max * dt * dt)
        for i in range(self.count):
            for j in range(i + 1, self.count):
                margin = 2.0 * (travel[i] + travel[j])
                if math.dist(centres[i], centres[j]) <= self._reach + margin:
                    return False
        return True

    def _touching(self, faults: dict) -> tuple[set[int], dict]:
        """(cars whose body touches a wall in the current state, `faults` by car pair with the
        pairs touching for the first time judged now)."""
        walls, of = set(), self._car_of_geom
        geoms = self.data.contact.geom.ravel().tolist()
        if of.keys().isdisjoint(geoms):
            return walls, faults  # no body box touches anything: wheels on the ground alone
        for a, b in zip(geoms[::2], geoms[1::2], strict=True):
            ca, cb = of.get(a), of.get(b)
            if ca is None and cb is None:
                continue  # wheels on the ground
            if ca is None or cb is None:
                walls.add(ca if cb is None else cb)
                continue
            pair = (min(ca, cb), max(ca, cb))
            if pair not in faults:
                faults = {
                    **faults,
                    pair: (self._drives_into(*pair), self._drives_into(*pair[::-1])),
                }
        return walls, faults

    def _drives_into(self, car: int, other: int) -> bool:
        c, qvel = self.cars[car], self.data.qvel
        centre = self.data.geom_xpos[c.geom, :2]
        velocity = np.array([qvel[c.v["x"]], qvel[c.v["y"]]])
        other_centre = self.data.geom_xpos[self.cars[other].geom, :2]
        return drives_into(centre, velocity, other_centre, self.fault_speed)

    def _report(self, walls: set[int], faults: dict) -> list[list[Contact]]:
        """Each car's Contact list; keeps the answers of wall_contact and at_fault."""
        self._walls_hit = [k in walls for k in range(self.count)]
        self._faults = [False] * self.count
        found: list[list[Contact]] = [[Contact("wall")] if hit else [] for hit in self._walls_hit]
        for (i, j), (fault_i, fault_j) in sorted(faults.items()):
            found[i].append(Contact("car", j, fault_i))
            found[j].append(Contact("car", i, fault_j))
            self._faults[i] |= fault_i
            self._faults[j] |= fault_j
        return found

    def _limit_drive_force(self, c: _Car) -> None:
        """MujocoBackend's constant-power limit above v_switch, for car c."""
        veh, f, speed = self.vehicle, self._drive_force, self._speed(c)
        lo, hi = -f, f
        if speed > veh.v_switch:
            hi = f * veh.v_switch / speed
        elif speed < -veh.v_switch:
            lo = -f * veh.v_switch / -speed
        self.model.actuator_forcerange[c.drive] = (lo, hi)

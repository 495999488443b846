"""`sim=mujoco`: the F1TENTH car as a MuJoCo rigid-body system with wheel-ground contacts.

The car (mujoco_car.py) is a chassis on planar joints (x, y, z, yaw) with four sphere wheels that
roll on hinges and grip the ground through MuJoCo's Coulomb friction (vehicle.mu), Ackermann
steering knuckles on position servos, and a P speed controller that pushes the chassis along its
heading with at most m * a_max (above v_switch at most m * a_max * v_switch / |v|, the power limit
of the single-track model). Wheel contacts rather than prescribed tyre forces: at low speed the
friction cone is far from saturation, the soft contact creeps only millimetres per second
sideways, and the path is the kinematic one (R = wheelbase / tan(steer), tests/sim); at the limit
the car slides, as Coulomb friction does, with no tyre model's cornering stiffness (C_Sf, C_Sr are
the single-track backend's business).

One control step (`control_dt`) runs control_dt / timestep physics steps. The steering target is
ramped at most sv_max * timestep per physics step (sv_min when decreasing), each step's bicycle
angle mapped onto the two knuckles by Ackermann geometry. `collision` is true if the chassis
touched a wall in any physics state of the period after its start: each physics step runs as
mj_step2 (dynamics of the current state, whose contact sensor then counts the chassis's contacts,
and integration) and mj_step1 (positions, velocities and contacts of the new state), and the
last state's contacts are read from the contact list after the loop.

The LiDAR sees the walls alone, not the car: by default (`lidar_caster=planar`) cast exactly in
2-D on the wall polylines, as sim=single_track does; `lidar_caster=mujoco` casts mj_multiRay
against a separate wall-only ray model (scene.RayScene) instead (f1exp.sim.lidar_casters).

Time step: 5 ms (conf) divides the 20, 25 and 40 Hz control periods; over a 100 m run at 5 m/s
the path differs from a 2 ms run by 4 cm, and the low-speed turning radius by under 0.01 %.
The walls must be thicker than the car moves in one physics step (walls.thickness 5 cm: up to
10 m/s at 5 ms), or a fast car could pass a wall piece between two contact checks.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.base import CarState, SimBackend
from f1exp.sim.lidar_casters import build_caster
from f1exp.sim.mujoco_car import (
    STEER_JOINTS,
    WHEEL_JOINTS,
    CarSpec,
    ackermann,
    bicycle_angle,
    car_mjcf,
    chassis_contact_sensor,
    chassis_inertial,
)
from f1exp.sim.scene import RayScene, WallSpec, collision_xml
from f1exp.sim.vehicle import VehicleParams


class MujocoBackend(SimBackend):
    """MuJoCo simulation of one car on one track (config: conf/sim/mujoco.yaml)."""

    def __init__(
        self,
        *,
        track,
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
    ):
        if timestep <= 0 or control_dt <= 0:
            raise ValueError(
                f"sim.timestep and sim.control_dt must be > 0, got {timestep}, {control_dt}"
            )
        substeps = round(control_dt / timestep)
        if substeps < 1 or abs(substeps * timestep - control_dt) > 1e-9 * control_dt:
            raise ValueError(
                f"sim.control_dt={control_dt} must be a whole multiple of sim.timestep={timestep}"
            )
        if not 0 < lidar_height < walls.height:
            raise ValueError(
                f"sim.lidar_height={lidar_height} must be above the ground and below "
                f"sim.walls.height={walls.height}, or the beams miss the walls"
            )
        self.track, self.vehicle, self.lidar, self.car = track, vehicle, lidar, car
        self.control_dt, self.timestep, self.substeps = control_dt, timestep, substeps
        wall_lines = [track.left_wall, track.right_wall]
        body, actuators = car_mjcf(car, vehicle)
        option = (
            f'timestep="{timestep:.12g}" integrator="{integrator}" gravity="0 0 {-gravity:.12g}"'
        )
        sensor = chassis_contact_sensor()
        xml = collision_xml(
            wall_lines,
            walls,
            ground_friction=vehicle.mu,
            option=option,
            bodies=body,
            actuators=actuators,
            sensors=sensor,
        )
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self._caster = build_caster(
            lidar_caster,
            wall_lines,
            lambda: RayScene(wall_lines, walls),
            lidar,
            lidar_height,
            lidar_near_range,
        )
        m = self.model
        self._q = {j: m.joint(j).qposadr[0] for j in ("x", "y", "z", "yaw", *STEER_JOINTS)}
        self._v = {j: m.joint(j).dofadr[0] for j in ("x", "y", "yaw")}
        self._wheel_dofs = [
            m.joint(j).dofadr[0] for j in ("wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr")
        ]
        self._steer_act = [m.actuator(a).id for a in STEER_JOINTS]
        self._drive = m.actuator("drive").id
        self._chassis = m.geom("chassis").id
        self._contact_sensor = m.sensor("chassis_contacts").adr[0]
        self._drive_force = vehicle.m * vehicle.a_max
        # The arrays of self.data, once: MjData builds a new numpy view at every attribute read
        # (several per physics step); its buffers never move.
        d = self.data
        self._qpos, self._qvel, self._ctrl, self._sensordata = d.qpos, d.qvel, d.ctrl, d.sensordata
        self._steer_cmd = 0.0  # the bicycle angle that ctrl's two knuckle targets hold
        self._collision = False
        self.reset(track.pose_at(0.0))

    # -- SimBackend -------------------------------------------------------------------------------

    def set_vehicle(self, vehicle: VehicleParams) -> None:
        """Change the built model in place (recompiling the walls would take far longer): the
        wheels' and ground's friction (MuJoCo takes the larger of a pair), the chassis's mass
        and inertia as car_mjcf places them, the drive's gain and force limit (it commands an
        acceleration, like the single-track backend's controller); the steering and speed
        limits are read from self.vehicle at every step."""
        m = self.model
        for geom in ("ground", *WHEEL_JOINTS):
            m.geom_friction[m.geom(geom).id, 0] = vehicle.mu
        mass, x, izz = chassis_inertial(self.car, vehicle)
        chassis = m.body("chassis").id
        m.body_mass[chassis], m.body_ipos[chassis, 0] = mass, x
        m.body_inertia[chassis] = izz
        kv = vehicle.m * self.car.speed_gain
        m.actuator_gainprm[self._drive, 0], m.actuator_biasprm[self._drive, 2] = kv, -kv
        mujoco.mj_setConst(m, self.data)
        self.vehicle, self._drive_force = vehicle, vehicle.m * vehicle.a_max
        # ctrl's knuckle targets stay those of the held bicycle angle (step relies on it)
        left, right = self._steer_act
        self._ctrl[left], self._ctrl[right] = ackermann(
            self._steer_cmd, vehicle.wheelbase, self.car.track_width
        )

    def reset(self, pose: np.ndarray, speed: float = 0.0) -> CarState:
        x, y, yaw = (float(v) for v in pose)
        m, d, q = self.model, self.data, self._q
        mujoco.mj_resetData(m, d)
        d.qpos[q["x"]], d.qpos[q["y"]], d.qpos[q["yaw"]] = x, y, yaw
        d.qvel[self._v["x"]] = speed * math.cos(yaw)
        d.qvel[self._v["y"]] = speed * math.sin(yaw)
        d.qvel[self._wheel_dofs] = speed / self.car.wheel_radius
        d.ctrl[self._drive] = speed
        self._steer_cmd = 0.0
        mujoco.mj_forward(m, d)
        self._collision = self._touching_wall()
        return self.state

    def step(self, steer: float, speed: float) -> CarState:
        veh, d, ctrl, sensordata = self.vehicle, self.data, self._ctrl, self._sensordata
        target = min(max(float(steer), veh.s_min), veh.s_max)
        ctrl[self._drive] = min(max(float(speed), veh.v_min), veh.v_max)
        self._limit_drive_force(self._speed())
        m, left, right, sensor = self.model, *self._steer_act, self._contact_sensor
        down, up = veh.sv_min * self.timestep, veh.sv_max * self.timestep
        wheelbase, track_width = veh.wheelbase, self.car.track_width
        cmd, touched = self._steer_cmd, 0.0
        for i in range(self.substeps):
            # The bicycle angle moves towards the target by at most one physics step's rate limit.
            new = cmd + min(max(target - cmd, down), up)
            if new != cmd:  # else the knuckles' targets stand (most steps, once it has arrived)
                cmd = new
                ctrl[left], ctrl[right] = ackermann(cmd, wheelbase, track_width)
            mujoco.mj_step2(m, d)
            if i:  # the contact sensor now describes the state this physics step started from
                touched += sensordata[sensor]
            mujoco.mj_step1(m, d)
        self._steer_cmd = cmd
        self._collision = touched > 0 or self._touching_wall()
        return self.state

    def scan(self) -> np.ndarray:
        q, qpos = self._q, self._qpos.tolist()
        return self._caster.cast((qpos[q["x"]], qpos[q["y"]], qpos[q["yaw"]]))

    @property
    def state(self) -> CarState:
        q, v = self._q, self._v
        qpos, qvel = self._qpos.tolist(), self._qvel.tolist()  # plain floats, at once
        steer = bicycle_angle(
            qpos[q["steer_left"]], qpos[q["steer_right"]], self.vehicle.wheelbase,
            self.car.track_width,
        )  # fmt: skip
        return CarState(
            x=qpos[q["x"]],
            y=qpos[q["y"]],
            yaw=qpos[q["yaw"]],
            speed=self._speed(),
            steer=steer,
            yaw_rate=qvel[v["yaw"]],
        )

    @property
    def collision(self) -> bool:
        return self._collision

    # -- helpers --------------------------------------------------------------------------------

    def _speed(self) -> float:
        """Forward speed of base_link, m/s."""
        yaw, qvel = float(self._qpos[self._q["yaw"]]), self._qvel
        return float(qvel[self._v["x"]]) * math.cos(yaw) + float(qvel[self._v["y"]]) * math.sin(yaw)

    def _touching_wall(self) -> bool:
        """Whether any contact of the current state involves the chassis (only walls can)."""
        return self._chassis in self.data.contact.geom.ravel().tolist()

    def _limit_drive_force(self, speed: float) -> None:
        """Drive force limits for this period: a_max, reduced as a_max v_switch / |v| above
        v_switch in the direction of motion (constant power, as in the single-track model)."""
        veh, f = self.vehicle, self._drive_force
        lo, hi = -f, f
        if speed > veh.v_switch:
            hi = f * veh.v_switch / speed
        elif speed < -veh.v_switch:
            lo = -f * veh.v_switch / -speed
        self.model.actuator_forcerange[self._drive] = (lo, hi)

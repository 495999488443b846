"""sim=single_track: the CommonRoad single-track model on the MuJoCo backend's walls.

One geometry, two dynamics: walls and contacts come from the shared scene
(f1exp.sim.scene.WallScene: the same wall geoms the MuJoCo backend builds, a footprint box for
contacts) and the LiDAR from the same caster as sim=mujoco (f1exp.sim.lidar_casters: by default
`lidar_caster=planar`, the road-side wall faces cast exactly in 2-D; `mujoco`, mj_multiRay on
the scene's ray model); only the car's motion differs. Per
control period (`control_dt`) the held targets pass f1tenth_gym's steering delay and controllers
(f1exp.sim.controllers) at every physics step of `dt`, and the ST model (f1exp.sim.dynamics)
advances one RK4 step: compiled as one call per control period (f1exp.sim.single_track_steps).

Pose contract: the model's state is at the centre of gravity (CommonRoad's reference point),
reported as base_link = rear-axle centre, lr behind it along the heading. (f1tenth_gym reports
its ST state's CoG position as the car's pose; here the two are kept apart.) `speed` is the
velocity along the heading, v cos(beta), the same for every point of the car's axis.

Contact: after every physics step the footprint is tested against the walls; on contact the
car stops where it is (speed, yaw rate and dynamic slip zeroed, as f1tenth_gym does), the rest
of the control period is skipped and `collision` stays True until the next step or reset.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping

import numpy as np

from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.base import CarState, SimBackend
from f1exp.sim.controllers import SpeedController, SteeringController, SteeringDelay
from f1exp.sim.dynamics import SingleTrackModel
from f1exp.sim.lidar_casters import build_caster
from f1exp.sim.scene import WallScene, WallSpec
from f1exp.sim.single_track_steps import advance
from f1exp.sim.vehicle import VehicleParams

TWO_PI = 2.0 * math.pi


def physics_steps(control_dt: float, dt: float) -> int:
    """Physics steps per control period; control_dt must be a whole multiple of dt."""
    if dt <= 0 or control_dt <= 0:
        raise ValueError(f"sim.dt and sim.control_dt must be > 0 s, got {dt}, {control_dt}")
    n = round(control_dt / dt)
    if n < 1 or abs(n * dt - control_dt) > 1e-9 * control_dt:
        raise ValueError(f"sim.control_dt={control_dt} must be a whole multiple of sim.dt={dt}")
    return n


class SingleTrackBackend(SimBackend):
    """Defaults in conf/sim/single_track.yaml; `track`, `vehicle`, `lidar` come from the env."""

    def __init__(
        self,
        track,
        vehicle: VehicleParams,
        lidar: LidarSensor,
        *,
        dt: float,
        control_dt: float,
        kinematic_below: float,
        tyres: str,
        steer_delay_steps: int,
        steering: Mapping,
        speed_gain: Mapping,
        lidar_height: float,
        lidar_near_range: float | None,
        lidar_caster: str,
        walls: WallSpec | Mapping,
        contact_margin: float,
    ) -> None:
        self.dt = float(dt)
        self.control_dt = float(control_dt)
        self._substeps = physics_steps(self.control_dt, self.dt)
        self._kinematic_below = kinematic_below
        self._tyres = str(tyres)
        self.set_vehicle(vehicle)
        self.steer_control = SteeringController(
            vehicle.sv_min,
            vehicle.sv_max,
            self.dt,
            mode=str(steering["controller"]),
            tolerance=float(steering["tolerance"]),
        )
        self.speed_control = SpeedController(
            vehicle.a_max,
            vehicle.v_min,
            vehicle.v_max,
            forward=float(speed_gain["forward"]),
            reverse=float(speed_gain["reverse"]),
        )
        self.delay = SteeringDelay(int(steer_delay_steps))
        self._control = (self.steer_control.params, self.speed_control.params)
        spec = walls if isinstance(walls, WallSpec) else WallSpec(**walls)
        self.scene = WallScene(
            [track.left_wall, track.right_wall], spec, vehicle.footprint, float(contact_margin)
        )
        self._walls = self.scene.proximity.arrays
        self.rays = build_caster(
            lidar_caster,
            [track.left_wall, track.right_wall],
            lambda: self.scene.rays,
            lidar,
            lidar_height,
            lidar_near_range,
        )
        self._lr = vehicle.lr
        self._s = (0.0,) * 7
        self._collision = False
        self.reset(track.pose_at(0.0))
        # Zero physics steps: compiles the loop now rather than in the first step (it is not
        # cached, single_track_steps.py), with the argument types every step passes.
        advance(self._s, 0.0, 0.0, 0, self.dt, self._lr, self.delay.ring, self.delay.head,
                *self._control, self.model.params, self._walls)  # fmt: skip

    # -- SimBackend ----------------------------------------------------------------------------
    def set_vehicle(self, vehicle: VehicleParams) -> None:
        """The ST model's parameters and input limits become `vehicle`'s. The controllers keep
        their gains; the model clips their outputs to the new steering-rate and acceleration
        limits, as it clips them to the nominal ones."""
        model = SingleTrackModel(vehicle, self._kinematic_below, self._tyres)
        if model.rk4_amplification(self.dt) > 1.0:
            raise ValueError(
                f"sim.dt={self.dt} s is too long for RK4 on this car's lateral dynamics at "
                f"sim.kinematic_below={self._kinematic_below} m/s (they would blow up): shorten "
                "dt or raise kinematic_below"
            )
        self.vehicle, self.model = vehicle, model

    def reset(self, pose: np.ndarray, speed: float = 0.0) -> CarState:
        x, y, yaw = (float(v) for v in np.asarray(pose, dtype=np.float64).reshape(3))
        yaw = (yaw + math.pi) % TWO_PI - math.pi
        lr = self._lr
        self._s = (x + lr * math.cos(yaw), y + lr * math.sin(yaw), 0.0, float(speed), yaw, 0.0, 0.0)
        self.delay.reset()
        self._collision = self.scene.footprint_collides(np.array([x, y, yaw]))
        return self.state

    def step(self, steer: float, speed: float) -> CarState:
        steer, speed = float(steer), float(speed)
        s, left = self._s, self._substeps
        self._collision = False
        lr, ring, head = self._lr, self.delay.ring, self.delay.head
        while left:
            # Compiled physics steps until the period ends or a wall comes near (then MuJoCo
            # decides whether the footprint touches it: single_track_steps.py).
            s, taken, near = advance(s, steer, speed, left, self.dt, lr, ring, head,
                                     *self._control, self.model.params, self._walls)  # fmt: skip
            left -= taken
            if not near:
                continue
            yaw = s[4]
            if self.scene.footprint_collides(
                (s[0] - lr * math.cos(yaw), s[1] - lr * math.sin(yaw), yaw)
            ):
                beta, _ = self.model.kinematic_slip_and_yaw_rate(s[2], 0.0)
                s = (s[0], s[1], s[2], 0.0, yaw, 0.0, beta)
                self._collision = True
                break
        # Keep the yaw bounded without moving the pose (f1tenth_gym wraps it too).
        self._s = s[:4] + ((s[4] + math.pi) % TWO_PI - math.pi,) + s[5:]
        return self.state

    def twin(self) -> SingleTrackBackend:
        """Another car on the same track: its own state and steering delay, sharing this one's
        walls, LiDAR caster, controllers and model (f1exp.sim.single_track_cars)."""
        other = copy.copy(self)
        other.delay = SteeringDelay(self.delay.steps)
        other._collision = False
        return other

    @property
    def model_state(self) -> tuple:
        """The ST model's state (x, y of the CoG, steer, v, yaw, yaw rate, slip), for `halt`."""
        return self._s

    def halt(self, state: tuple | None = None) -> None:
        """Put the car at rest in `state` (a state tuple this car had, e.g. before a step: a
        car-car contact undoes its move), or where it is: as a wall contact stops it."""
        s = self._s if state is None else state
        beta, _ = self.model.kinematic_slip_and_yaw_rate(s[2], 0.0)
        self._s = (s[0], s[1], s[2], 0.0, s[4], 0.0, beta)

    def scan(self) -> np.ndarray:
        return self.rays.cast(self.base_link())

    def base_link(self) -> tuple[float, float, float]:
        """base_link (x, y, yaw): the rear-axle centre, lr behind the CoG (floats: the scans'
        input, where an array would cost more than the arithmetic)."""
        x, y, _, _, yaw, _, _ = self._s
        return (x - self._lr * math.cos(yaw), y - self._lr * math.sin(yaw), yaw)

    @property
    def pose(self) -> np.ndarray:
        """base_link [x, y, yaw] as an array."""
        return np.array(self.base_link())

    @property
    def state(self) -> CarState:
        x, y, delta, v, yaw, r, beta = self._s
        lr = self._lr
        return CarState(
            x=x - lr * math.cos(yaw),
            y=y - lr * math.sin(yaw),
            yaw=yaw,
            speed=v * math.cos(beta),
            steer=delta,
            yaw_rate=r,
        )

    @property
    def collision(self) -> bool:
        return self._collision

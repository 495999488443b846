"""`sim=ros`: the env drives whatever simulator speaks the F1TENTH ROS 2 topics.

For example f1tenth_gym_ros, or `f1exp-sim-bridge` serving another backend; the remote simulator
keeps the (real-time) pace. `step` publishes the command on /drive and returns with the first
scan stamped a control period (`control_dt`, in the simulator's stamps) after the previous
step's scan, received after the command, and odometry newer than the command. `reset` publishes
a stop and /initialpose (again every `resend_every` s until it takes), then waits until
odometry reports the car within `reset_tolerance` of the pose and a scan from there came.

The remote simulator reports no contacts, so collision follows a rule on the scan: some beam
shorter than `collision_range` metres (default half the car's width, 0.155 m: the laser sits
on the car's centre line, so a wall touching either side reads that at 90 degrees). Contacts
at a corner or a bumper register once the wall is that close to the laser, so a little late.
Odometry carries no steering angle: `state.steer` is the last commanded one. Ranges come as the
remote LiDAR gives them: set env.lidar.noise_std=0 (the env would add its own noise on top) and
env.lidar to the remote geometry (other geometries are resampled by angle, as in the driver).
"""

from __future__ import annotations

import math
import time

import numpy as np
from omegaconf import DictConfig

from f1exp.ros.convert import quaternion_msg, seconds, time_msg, yaw_of
from f1exp.ros.scan_matching import ScanMatcher
from f1exp.ros.settings import CARS, ros_settings
from f1exp.ros.transport import make_transport
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.base import CarState, SimBackend
from f1exp.sim.vehicle import VehicleParams


class RosBackend(SimBackend):
    def __init__(
        self,
        track,
        vehicle: VehicleParams,
        lidar: LidarSensor,
        ros: DictConfig,
        control_dt: float,
        stamp_tolerance: float,
        collision_range: float | None,
        reset_tolerance: float,
        resend_every: float,
        timeout: float,
        node_name: str,
        angle_tolerance: float,
    ) -> None:
        for key, value in (("control_dt", control_dt), ("timeout", timeout)):
            if value <= 0:
                raise ValueError(f"sim.{key} must be > 0, got {value}")
        self.control_dt = control_dt
        self.stamp_tolerance = stamp_tolerance
        self.collision_range = 0.5 * vehicle.width if collision_range is None else collision_range
        self.reset_tolerance = reset_tolerance
        self.resend_every = resend_every
        self.timeout = timeout
        self.lidar = lidar
        self.matcher = ScanMatcher(lidar.angles(), "resample", angle_tolerance)
        settings = ros_settings(ros)
        if settings.car != CARS[0]:
            # f1tenth_gym_ros resets the opponent through another message type (/goal_pose).
            raise ValueError(
                f"sim=ros drives the ego car, reset through /initialpose: use ros.car={CARS[0]}"
            )
        self.topics, self.frames = settings.topics, settings.frames
        self.transport = make_transport(
            settings.transport, node_name, settings.domain_id, settings.use_sim_time
        )
        m, t = self.transport.msgs, self.topics
        self.msgs = m
        self._drive = self.transport.publisher(t.drive, m.AckermannDriveStamped, settings.publish)
        self._pose = self.transport.publisher(
            t.initialpose, m.PoseWithCovarianceStamped, settings.event
        )
        self.transport.subscribe(t.scan, m.LaserScan, self._on_scan, settings.stream)
        self.transport.subscribe(t.odom, m.Odometry, self._on_odom, settings.stream)
        self._scan: np.ndarray | None = None
        self._state: CarState | None = None
        self._scan_time = self._odom_time = -math.inf  # monotonic receive times
        self._scan_stamp = self._step_stamp = -math.inf  # the simulator's stamps, s
        self._steer = 0.0

    # -- receiving -----------------------------------------------------------------------------

    def _on_scan(self, msg) -> None:
        ranges = self.matcher.match(
            np.asarray(msg.ranges, dtype=np.float32), msg.angle_min, msg.angle_increment
        )
        if ranges is not None:
            r = self.lidar.max_range
            # SimBackend.scan gives distances capped at max range: no return reads as max range.
            cleaned = np.nan_to_num(ranges, nan=r, posinf=r, neginf=0.0)
            self._scan = np.clip(cleaned, 0.0, r).astype(np.float64)
            self._scan_time = time.monotonic()
            self._scan_stamp = seconds(msg.header.stamp)

    def _on_odom(self, msg) -> None:
        p, v = msg.pose.pose, msg.twist.twist
        self._state = CarState(
            x=p.position.x,
            y=p.position.y,
            yaw=yaw_of(p.orientation),
            speed=v.linear.x,
            steer=self._steer,
            yaw_rate=v.angular.z,
        )
        self._odom_time = time.monotonic()

    def _wait(self, ready, what: str) -> None:
        deadline = time.monotonic() + self.timeout
        while not ready():
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError(
                    f"sim=ros: {what} within sim.timeout={self.timeout} s; is a simulator "
                    f"publishing {self.topics.scan} and {self.topics.odom} in ROS domain "
                    f"{self.transport.domain_id}?"
                )
            self.transport.spin_once(min(left, self.control_dt))

    # -- SimBackend ----------------------------------------------------------------------------

    def _send(self, steer: float, speed: float) -> float:
        m = self.msgs
        header = m.Header(stamp=time_msg(m, self.transport.now()), frame_id=self.frames.base_link)
        drive = m.AckermannDrive(steering_angle=float(steer), speed=float(speed))
        self._drive(m.AckermannDriveStamped(header=header, drive=drive))
        return time.monotonic()

    def reset(self, pose: np.ndarray, speed: float = 0.0) -> CarState:
        if speed != 0.0:
            raise ValueError("sim=ros resets through /initialpose, which places the car at rest")
        x, y, yaw = (float(v) for v in np.asarray(pose).reshape(3))
        m = self.msgs
        request = m.PoseWithCovarianceStamped(
            header=m.Header(stamp=time_msg(m, self.transport.now()), frame_id=self.frames.map),
            pose=m.PoseWithCovariance(
                pose=m.Pose(position=m.Point(x=x, y=y), orientation=quaternion_msg(m, yaw))
            ),
        )
        # Until the simulator's streams arrive, it has not discovered us and would miss the request.
        self._wait(lambda: self._scan is not None and self._state is not None, "no simulator")
        self._steer = 0.0
        sent = last = self._send(0.0, 0.0)
        self._pose(request)

        def at_pose() -> bool:
            nonlocal last
            if time.monotonic() - last > self.resend_every:  # lost while endpoints still matched
                self._pose(request)
                last = time.monotonic()
            st = self._state
            fresh = self._odom_time > sent
            return fresh and math.hypot(st.x - x, st.y - y) <= self.reset_tolerance

        self._wait(at_pose, f"no odometry at the reset pose ({x:.2f}, {y:.2f})")
        arrived = self._odom_time
        self._wait(lambda: self._scan_time > arrived, "no scan at the reset pose")
        self._step_stamp = self._scan_stamp
        return self.state

    def step(self, steer: float, speed: float) -> CarState:
        self._steer = float(steer)
        sent = self._send(steer, speed)
        due = self._step_stamp + self.control_dt - self.stamp_tolerance

        def stepped() -> bool:
            fresh = min(self._scan_time, self._odom_time) > sent
            return fresh and self._scan_stamp >= due

        self._wait(stepped, "no scan a control period later")
        self._step_stamp = self._scan_stamp
        return self.state

    def scan(self) -> np.ndarray:
        if self._scan is None:
            raise RuntimeError("sim=ros: no scan received yet; call reset() first")
        return self._scan.copy()

    @property
    def state(self) -> CarState:
        if self._state is None:
            raise RuntimeError("sim=ros: no odometry received yet; call reset() first")
        s = self._state
        return CarState(s.x, s.y, s.yaw, s.speed, self._steer, s.yaw_rate)

    @property
    def collision(self) -> bool:
        return self._scan is not None and float(self._scan.min()) < self.collision_range

    def close(self) -> None:
        self.transport.close()

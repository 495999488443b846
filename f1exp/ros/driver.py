"""The driver node's logic: scan -> observation -> policy -> /drive, with its safety rules.

Independent of the middleware: it reads messages by attribute and publishes through a
`Transport`. Per scan: resample it onto the model's beams if its geometry differs
(ScanMatcher), build the observation exactly as the env does (the observation contract's
`observe`, which runs `preprocess_scan`), ask the policy, scale its action as the env does
(`ActionScaler`), clamp to the car's limits and publish. A recurrent policy keeps its state
across scans; a message on the reset topic or on /initialpose resets it. A policy that follows
a path on the map (Policy.uses_pose) gets the pose of the latest odometry message (map ->
base_link, the frame of the track's files); until one came, the node publishes speed 0. The
watchdog (`tick`, called periodically) publishes speed 0 while no usable scan came for more
than `watchdog_timeout` seconds, or before the first.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from f1exp.agents.policy import Policy, with_pose
from f1exp.envs.actions import ActionScaler
from f1exp.ros.convert import time_msg, yaw_of
from f1exp.ros.scan_matching import ScanMatcher
from f1exp.ros.settings import RosSettings
from f1exp.ros.transport import Transport
from f1exp.sensors.observation import ObservationContract

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class CommandLimits:
    """What the car accepts (vehicle.s_min/s_max, vehicle.v_min/v_max, optionally tighter)."""

    steer_min: float
    steer_max: float
    speed_min: float
    speed_max: float

    def __post_init__(self) -> None:
        if not (self.steer_min < self.steer_max and self.speed_min <= 0.0 <= self.speed_max):
            raise ValueError(f"need steer_min < steer_max and speed_min <= 0 <= speed_max: {self}")

    def clamp(self, steer: float, speed: float) -> tuple[float, float]:
        """Clip into the limits; a non-finite value becomes the neutral one (0)."""
        steer = steer if math.isfinite(steer) else 0.0
        speed = speed if math.isfinite(speed) else 0.0
        return (
            min(max(steer, self.steer_min), self.steer_max),
            min(max(speed, self.speed_min), self.speed_max),
        )


class DriverNode:
    def __init__(
        self,
        transport: Transport,
        policy: Policy,
        settings: RosSettings,
        contract: ObservationContract,
        actions: ActionScaler,
        limits: CommandLimits,
        matcher: ScanMatcher,
        watchdog_timeout: float,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if watchdog_timeout <= 0:
            raise ValueError(f"ros.driver.watchdog_timeout must be > 0 s, got {watchdog_timeout}")
        self.transport = transport
        self.msgs = transport.msgs
        self.policy = policy
        self.frame = settings.frames.base_link
        self.contract = contract
        self.actions = actions
        self.limits = limits
        self.matcher = matcher
        self.watchdog_timeout = watchdog_timeout
        self.clock = clock
        self.last_scan_time: float | None = None
        self.stopped = True  # until the first usable scan
        self.speed = 0.0
        self.pose: np.ndarray | None = None  # [x, y, yaw] of base_link from odometry
        self._told_pose = False  # the wait for a first pose is logged once
        self.scans = 0
        self._forget()
        # The observation's compiled kernels load at their first call (about a second): here,
        # not at the first scan, which the car and the watchdog wait on.
        scan = contract.scan
        self.observe(np.full(scan.beams, scan.max_range, dtype=np.float32))

        t, m = settings.topics, self.msgs
        self._publish = transport.publisher(t.drive, m.AckermannDriveStamped, settings.publish)
        transport.subscribe(t.scan, m.LaserScan, self.on_scan, settings.stream)
        transport.subscribe(t.odom, m.Odometry, self.on_odom, settings.stream)
        transport.subscribe(t.reset, m.Empty, self.on_reset, settings.event)
        transport.subscribe(
            t.initialpose, m.PoseWithCovarianceStamped, self.on_reset, settings.event
        )

    def _forget(self) -> None:
        self.steer = 0.0  # last commanded steering angle, rad
        self.prev_action = np.zeros(2, dtype=np.float32)

    def observe(self, ranges: np.ndarray) -> dict:
        """The env's observation of a matched scan and the car's state (the contract's)."""
        return self.contract.observe(ranges, self.speed, self.steer, self.prev_action)

    # -- callbacks -----------------------------------------------------------------------------

    def on_scan(self, msg) -> None:
        ranges = np.asarray(msg.ranges, dtype=np.float32)
        ranges = self.matcher.match(ranges, msg.angle_min, msg.angle_increment)
        if ranges is None:
            return  # refused; the watchdog stops the car if no usable scan follows
        self.last_scan_time = self.clock()
        if self.stopped:
            log.info("scans arriving: driving")
            self.stopped = False
        obs = self.observe(ranges)
        # The env's rule (ActionScaler.clean): non-finite components replaced, then clipped; the
        # command and the next observation's prev_action see the same clean action.
        if self.policy.uses_pose and self.pose is None:
            if not self._told_pose:
                log.warning("%s needs odometry's pose: speed 0 until it comes", type(self.policy))
                self._told_pose = True
            self.publish(self.steer, 0.0, msg.header.stamp)
            return
        a0, a1, _ = self.actions.clean(self.policy.act(with_pose(self.policy, obs, self.pose)))
        steer, speed = self.actions.command(a0, a1)
        self.prev_action = np.array([a0, a1], dtype=np.float32)
        self.scans += 1
        self.publish(steer, speed, msg.header.stamp)
        # After publishing, off the scan-to-command path: the next step's recurrent update.
        self.policy.prepare()

    def on_odom(self, msg) -> None:
        v = float(msg.twist.twist.linear.x)
        if math.isfinite(v):
            self.speed = v
        p = msg.pose.pose
        pose = np.array([p.position.x, p.position.y, yaw_of(p.orientation)])
        if np.all(np.isfinite(pose)):
            self.pose = pose

    def on_reset(self, _msg) -> None:
        log.info("reset: forgetting the policy's state")
        self.policy.reset()
        self._forget()

    def tick(self) -> None:
        """Watchdog: stop the car while scans are missing or late."""
        now = self.clock()
        if self.last_scan_time is not None and now - self.last_scan_time <= self.watchdog_timeout:
            return
        if not self.stopped:
            log.warning(
                "no usable scan for %.0f ms (ros.driver.watchdog_timeout=%.3f s): speed 0",
                1e3 * (now - self.last_scan_time),
                self.watchdog_timeout,
            )
            self.stopped = True
        self.publish(self.steer, 0.0, time_msg(self.msgs, self.transport.now()))

    # -- output --------------------------------------------------------------------------------

    def publish(self, steer: float, speed: float, stamp) -> None:
        """Publish a clamped, finite command; the stamp is that of the scan it answers."""
        steer, speed = self.limits.clamp(float(steer), float(speed))
        self.steer = steer
        m = self.msgs
        self._publish(
            m.AckermannDriveStamped(
                header=m.Header(stamp=stamp, frame_id=self.frame),
                drive=m.AckermannDrive(steering_angle=steer, speed=speed),
            )
        )

"""`f1exp-sim-bridge sim=mujoco|single_track track=...`: a simulator backend as a ROS 2 simulator.

Speaks f1tenth_gym_ros's interface (ros.topics): publishes /scan (LaserScan in ros.frames.laser,
beams as env.lidar with its noise) and /ego_racecar/odom (Odometry, map -> base_link, twist in the
car's frame) after every reset and control step; takes the newest /drive command (steering_angle,
speed) and /initialpose (reset to that pose at rest, in place of the next step). Steps in real
time at the backend's control rate, times ros.bridge.rate. Scans advertise the beams they have:
angle_increment = fov / (beams - 1), angle_max = -angle_min (f1tenth_gym_ros advertises
fov / beams; the driver accepts both). With ros.bridge.clock it publishes /clock with the same
stamps before each scan, so nodes with use_sim_time follow the simulator at any rate. It logs
lap progress and collisions, and writes them to bridge.json in the run directory.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Callable
from functools import partial
from pathlib import Path

import hydra
import numpy as np
from hydra.utils import instantiate
from omegaconf import DictConfig

from f1exp.cli import entry_point
from f1exp.config import CONF_DIR, set_search_root
from f1exp.envs.laps import LapCounter
from f1exp.ros.convert import quaternion_msg, time_msg, yaw_of
from f1exp.ros.settings import RosSettings, ros_settings
from f1exp.ros.transport import CLOCK_TOPIC, StopOnSignal, Transport, make_transport, spin
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.base import SimBackend

log = logging.getLogger(__name__)


class SimBridge:
    def __init__(
        self,
        transport: Transport,
        backend: SimBackend,
        lidar: LidarSensor,
        track,
        settings: RosSettings,
        start_pose: np.ndarray,
        rng: np.random.Generator,
        wrong_way_distance: float,
        clock: bool = False,
    ) -> None:
        self.transport, self.msgs = transport, transport.msgs
        self.backend, self.lidar, self.track, self.rng = backend, lidar, track, rng
        self.frames = settings.frames
        t, m = settings.topics, self.msgs
        self._scan = transport.publisher(t.scan, m.LaserScan, settings.publish)
        self._odom = transport.publisher(t.odom, m.Odometry, settings.publish)
        self._clock = transport.publisher(CLOCK_TOPIC, m.Clock, settings.publish) if clock else None
        transport.subscribe(t.drive, m.AckermannDriveStamped, self.on_drive, settings.stream)
        transport.subscribe(
            t.initialpose, m.PoseWithCovarianceStamped, self.on_pose, settings.event
        )
        self.laps = LapCounter(track.length, wrong_way_distance)
        self.command = (0.0, 0.0)  # steering angle rad, speed m/s
        self.collisions = 0  # steps on which a contact began
        self.steps = 0
        self.t = 0.0  # s of simulated time
        self._pending_pose: np.ndarray | None = None
        self._in_contact = False
        # Stamps are in simulated time from the start's wall clock: at rate 1 they track the wall
        # clock, and at any rate consecutive scans are exactly control_dt apart (sim=ros relies
        # on that to count steps).
        self._epoch = transport.now()
        self.reset(np.asarray(start_pose, dtype=np.float64))

    def on_drive(self, msg) -> None:
        steer, speed = float(msg.drive.steering_angle), float(msg.drive.speed)
        if math.isfinite(steer) and math.isfinite(speed):
            self.command = (steer, speed)
        else:
            log.warning("ignoring a non-finite /drive command (%s, %s)", steer, speed)

    def on_pose(self, msg) -> None:
        p = msg.pose.pose
        self._pending_pose = np.array([p.position.x, p.position.y, yaw_of(p.orientation)])

    def reset(self, pose: np.ndarray) -> None:
        """Place the car at rest, forget the command, and publish what it sees there."""
        state = self.backend.reset(pose)
        self.command = (0.0, 0.0)
        s, _, _ = self.track.project(state.pose[:2])
        self.laps.reset(float(s), self.t)
        self._in_contact = False
        log.info("reset to x=%.3f y=%.3f yaw=%.3f", *pose)
        self.publish(state)

    def step(self) -> None:
        """One control period: a pending reset, or the newest command applied for one step."""
        if self._pending_pose is not None:
            pose, self._pending_pose = self._pending_pose, None
            self.reset(pose)
            return
        state = self.backend.step(*self.command)
        self.steps += 1
        self.t = self.steps * self.backend.control_dt  # no drift from summing floats
        s, _, _ = self.track.project(state.pose[:2])
        self.laps.update(float(s), self.t)
        contact = bool(self.backend.collision)
        if contact and not self._in_contact:
            self.collisions += 1
            log.warning("collision at t=%.2f s, x=%.2f y=%.2f", self.t, state.x, state.y)
        self._in_contact = contact
        self.publish(state)

    def publish(self, state) -> None:
        """The scan (with the LiDAR's noise, as the env measures it) and odometry of `state`."""
        stamp = time_msg(self.msgs, self._epoch + self.t)
        if self._clock is not None:
            self._clock(self.msgs.Clock(clock=stamp))
        self._scan(self.scan_msg(self.lidar.measure(self.backend.scan(), self.rng), stamp))
        self._odom(self.odom_msg(state, stamp))

    def scan_msg(self, ranges: np.ndarray, stamp):
        m, half = self.msgs, 0.5 * self.lidar.fov
        return m.LaserScan(
            header=m.Header(stamp=stamp, frame_id=self.frames.laser),
            angle_min=-half,
            angle_max=half,
            angle_increment=self.lidar.angle_increment,
            time_increment=0.0,  # all beams of a simulated scan are taken at once
            scan_time=self.backend.control_dt,
            range_min=self.lidar.min_range,
            range_max=self.lidar.max_range,
            ranges=np.asarray(ranges, dtype=np.float32).tolist(),
        )

    def odom_msg(self, state, stamp):
        m = self.msgs
        pose = m.Pose(
            position=m.Point(x=state.x, y=state.y, z=0.0), orientation=quaternion_msg(m, state.yaw)
        )
        twist = m.Twist(linear=m.Vector3(x=state.speed), angular=m.Vector3(z=state.yaw_rate))
        return m.Odometry(
            header=m.Header(stamp=stamp, frame_id=self.frames.map),
            child_frame_id=self.frames.base_link,
            pose=m.PoseWithCovariance(pose=pose),
            twist=m.TwistWithCovariance(twist=twist),
        )

    def summary(self) -> dict:
        return {
            "time": self.t,
            "steps": self.steps,
            "progress": self.laps.progress,
            "laps": self.laps.laps,
            "lap_times": list(self.laps.lap_times),
            "collisions": self.collisions,
        }


def build_bridge(cfg: DictConfig, transport: Transport) -> SimBridge:
    """The backend, track and LiDAR exactly as the env builds them (f1exp.envs.factory)."""
    from f1exp.envs.factory import build_lidar, build_track

    if "RosBackend" in str(cfg.sim.get("_target_", "")):
        raise ValueError("f1exp-sim-bridge serves a simulator: choose sim=mujoco or single_track")
    lidar = build_lidar(cfg.env)
    track = build_track(cfg.track)
    backend = partial(instantiate(cfg.sim), vehicle=instantiate(cfg.vehicle), lidar=lidar)(
        track=track
    )
    start = cfg.env.start
    return SimBridge(
        transport,
        backend,
        lidar,
        track,
        ros_settings(cfg.ros),
        start_pose=track.pose_at(float(start.s), float(start.lateral)),
        rng=np.random.default_rng(int(cfg.seed)),
        wrong_way_distance=float(cfg.env.wrong_way.distance),
        clock=bool(cfg.ros.bridge.clock),
    )


def run_bridge(
    cfg: DictConfig, out_dir: Path | None = None, should_stop: Callable[[], bool] | None = None
) -> dict:
    """Serve until `should_stop()` (default: SIGINT or SIGTERM) or ros.bridge.duration."""
    settings = ros_settings(cfg.ros)
    b = cfg.ros.bridge
    rate, duration, report = float(b.rate), b.duration, float(b.report_every)
    if rate <= 0 or report <= 0:
        raise ValueError(f"ros.bridge.rate and report_every must be > 0, got {rate}, {report}")
    if settings.use_sim_time:
        raise ValueError("ros.use_sim_time: the bridge is the simulator; it keeps the wall clock")
    transport = make_transport(settings.transport, str(b.node_name), settings.domain_id)
    stop = should_stop or StopOnSignal()
    try:
        bridge = build_bridge(cfg, transport)
        next_report = report

        def step() -> None:
            nonlocal next_report
            bridge.step()
            if bridge.t >= next_report - 1e-9:
                next_report += report
                log.info("t=%.1f s: %s", bridge.t, bridge.summary())

        def done() -> bool:
            return stop() or (duration is not None and bridge.t >= float(duration) - 1e-9)

        log.info(
            "serving %s on %s (domain %d) at %.2f x real time, %.0f Hz",
            cfg.sim.get("_target_"),
            type(transport).__name__,
            settings.domain_id,
            rate,
            1.0 / bridge.backend.control_dt,
        )
        try:
            spin(transport, bridge.backend.control_dt / rate, step, done)
        finally:
            bridge.backend.close()
    finally:
        transport.close()
    summary = bridge.summary()
    log.info("bridge summary: %s", json.dumps(summary))
    if out_dir is not None:
        (Path(out_dir) / "bridge.json").write_text(json.dumps(summary, indent=2))
    return summary


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> None:
    entry_point("f1exp-sim-bridge", run_bridge)(cfg)


def main() -> None:
    set_search_root()
    _main()


if __name__ == "__main__":
    main()

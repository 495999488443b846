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

With ros.bridge.cars=2 it serves f1tenth_gym_ros's opponent too, on ros.opp's topics and frames
(/opp_scan, /opp_racecar/odom, /opp_drive): the backend's fleet (f1exp.sim.fleet) steps both cars
at once, each on its own newest command, and each car's scan sees the other's body. As there,
each car's opp_odom topic (/ego_racecar/opp_odom, /opp_racecar/opp_odom) carries the other's
odometry. The cars start on the race's grid (race.grid behind env.start.s, the ego on pole);
/initialpose moves the ego and stops the opponent where it stands, as in f1tenth_gym_ros.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import hydra
import numpy as np
from hydra.utils import instantiate
from omegaconf import DictConfig

from f1exp.cli import entry_point
from f1exp.config import CONF_DIR, set_search_root
from f1exp.envs.laps import LapCounter
from f1exp.ros.convert import quaternion_msg, time_msg, yaw_of
from f1exp.ros.settings import CARS, RosSettings, ros_settings
from f1exp.ros.transport import CLOCK_TOPIC, StopOnSignal, Transport, make_transport, spin
from f1exp.sensors.lidar import LidarSensor
from f1exp.sim.fleet import Fleet

log = logging.getLogger(__name__)


@dataclass
class BridgedCar:
    """One car's end of the bridge: its topics' publishers, newest command and lap count."""

    settings: RosSettings
    publish_scan: Callable
    publish_odom: Callable
    publish_opp_odom: Callable | None  # the other car's odometry (None: no other car)
    laps: LapCounter
    command: tuple[float, float] = (0.0, 0.0)  # steering angle rad, speed m/s
    collisions: int = 0  # steps on which a contact (wall or car) began
    in_contact: bool = False

    @property
    def name(self) -> str:
        return self.settings.car

    def on_drive(self, msg) -> None:
        steer, speed = float(msg.drive.steering_angle), float(msg.drive.speed)
        if math.isfinite(steer) and math.isfinite(speed):
            self.command = (steer, speed)
        else:
            log.warning(
                "ignoring a non-finite %s command (%s, %s)",
                self.settings.topics.drive,
                steer,
                speed,
            )

    def summary(self) -> dict:
        return {
            "progress": self.laps.progress,
            "laps": self.laps.laps,
            "lap_times": list(self.laps.lap_times),
            "collisions": self.collisions,
        }


class SimBridge:
    def __init__(
        self,
        transport: Transport,
        fleet: Fleet,
        lidar: LidarSensor,
        track,
        settings: list[RosSettings],
        start_poses: list[np.ndarray],
        rng: np.random.Generator,
        wrong_way_distance: float,
        clock: bool = False,
    ) -> None:
        """`settings` and `start_poses`: one per car of the fleet, the ego's first."""
        self.transport, self.msgs = transport, transport.msgs
        self.fleet, self.lidar, self.track, self.rng = fleet, lidar, track, rng
        self.map_frame = settings[0].frames.map
        m, publish = self.msgs, settings[0].publish
        self.cars = []
        for own in settings:
            t = own.topics
            car = BridgedCar(
                own,
                transport.publisher(t.scan, m.LaserScan, publish),
                transport.publisher(t.odom, m.Odometry, publish),
                transport.publisher(t.opp_odom, m.Odometry, publish) if len(settings) > 1 else None,
                LapCounter(track.length, wrong_way_distance),
            )
            transport.subscribe(t.drive, m.AckermannDriveStamped, car.on_drive, own.stream)
            self.cars.append(car)
        self._clock = transport.publisher(CLOCK_TOPIC, m.Clock, publish) if clock else None
        transport.subscribe(
            settings[0].topics.initialpose,
            m.PoseWithCovarianceStamped,
            self.on_pose,
            settings[0].event,
        )
        self.steps = 0
        self.t = 0.0  # s of simulated time
        self._pending_pose: np.ndarray | None = None
        # Stamps are in simulated time from the start's wall clock: at rate 1 they track the wall
        # clock, and at any rate consecutive scans are exactly control_dt apart (sim=ros relies
        # on that to count steps).
        self._epoch = transport.now()
        self.reset([np.asarray(p, dtype=np.float64) for p in start_poses])

    @property
    def command(self) -> tuple[float, float]:
        """The ego's newest command."""
        return self.cars[0].command

    def on_pose(self, msg) -> None:
        p = msg.pose.pose
        self._pending_pose = np.array([p.position.x, p.position.y, yaw_of(p.orientation)])

    def reset(self, poses: list[np.ndarray]) -> None:
        """Place the cars at rest, forget their commands, and publish what they see there."""
        states = self.fleet.reset(poses)
        for car, state in zip(self.cars, states, strict=True):
            car.command, car.in_contact = (0.0, 0.0), False
            s, _, _ = self.track.project(state.pose[:2])
            car.laps.reset(float(s), self.t)
            log.info("reset %s to x=%.3f y=%.3f yaw=%.3f", car.name, *state.pose)
        self.publish(states)

    def step(self) -> None:
        """One control period: a pending reset, or each car's newest command for one step."""
        if self._pending_pose is not None:
            # The ego moves; the others stop where they stand (f1tenth_gym_ros's rule).
            others = [self.fleet.state(i).pose for i in range(1, len(self.cars))]
            pose, self._pending_pose = self._pending_pose, None
            self.reset([pose, *others])
            return
        states = self.fleet.step([car.command for car in self.cars])
        self.steps += 1
        self.t = self.steps * self.fleet.control_dt  # no drift from summing floats
        for i, (car, state) in enumerate(zip(self.cars, states, strict=True)):
            s, _, _ = self.track.project(state.pose[:2])
            car.laps.update(float(s), self.t)
            causes = sorted({c.cause for c in self.fleet.contacts(i)})
            if causes and not car.in_contact:
                car.collisions += 1
                log.warning(
                    "%s: collision (%s) at t=%.2f s, x=%.2f y=%.2f",
                    car.name, "+".join(causes), self.t, state.x, state.y,
                )  # fmt: skip
            car.in_contact = bool(causes)
        self.publish(states)

    def publish(self, states) -> None:
        """Each car's scan (with the LiDAR's noise, as the env measures it) and odometry."""
        stamp = time_msg(self.msgs, self._epoch + self.t)
        if self._clock is not None:
            self._clock(self.msgs.Clock(clock=stamp))
        odoms = []
        for i, (car, state) in enumerate(zip(self.cars, states, strict=True)):
            ranges = self.lidar.measure(self.fleet.scan(i), self.rng)
            car.publish_scan(self.scan_msg(ranges, stamp, car.settings.frames.laser))
            odoms.append(self.odom_msg(state, stamp, car.settings.frames.base_link))
            car.publish_odom(odoms[-1])
        if len(self.cars) > 1:  # each car's opp_odom: the other's (two cars at most)
            for car, other in zip(self.cars, reversed(odoms), strict=True):
                car.publish_opp_odom(other)

    def scan_msg(self, ranges: np.ndarray, stamp, frame: str):
        m, half = self.msgs, 0.5 * self.lidar.fov
        return m.LaserScan(
            header=m.Header(stamp=stamp, frame_id=frame),
            angle_min=-half,
            angle_max=half,
            angle_increment=self.lidar.angle_increment,
            time_increment=0.0,  # all beams of a simulated scan are taken at once
            scan_time=self.fleet.control_dt,
            range_min=self.lidar.min_range,
            range_max=self.lidar.max_range,
            ranges=np.asarray(ranges, dtype=np.float32).tolist(),
        )

    def odom_msg(self, state, stamp, base_link: str):
        m = self.msgs
        pose = m.Pose(
            position=m.Point(x=state.x, y=state.y, z=0.0), orientation=quaternion_msg(m, state.yaw)
        )
        twist = m.Twist(linear=m.Vector3(x=state.speed), angular=m.Vector3(z=state.yaw_rate))
        return m.Odometry(
            header=m.Header(stamp=stamp, frame_id=self.map_frame),
            child_frame_id=base_link,
            pose=m.PoseWithCovariance(pose=pose),
            twist=m.TwistWithCovariance(twist=twist),
        )

    def summary(self) -> dict:
        """The ego's laps and collisions; another car's under its name (ros.car)."""
        ego, *others = self.cars
        out = {"time": self.t, "steps": self.steps, **ego.summary()}
        out.update({car.name: car.summary() for car in others})
        return out


def build_bridge(cfg: DictConfig, transport: Transport) -> SimBridge:
    """The backend, track and LiDAR exactly as the env builds them (f1exp.envs.factory); with
    two cars the backend's fleet, placed as the multi-car env's grid (f1exp.envs.multi_car)."""
    from f1exp.envs.factory import build_lidar, build_track
    from f1exp.envs.race_rules import RaceRules
    from f1exp.sim.fleet import SoloFleet, build_fleet

    if "RosBackend" in str(cfg.sim.get("_target_", "")):
        raise ValueError("f1exp-sim-bridge serves a simulator: choose sim=mujoco or single_track")
    cars = cfg.ros.bridge.cars
    if cars not in range(1, len(CARS) + 1):
        raise ValueError(f"ros.bridge.cars must be 1 (ego) or 2 (ego and opp), got {cars!r}")
    lidar = build_lidar(cfg.env)
    track = build_track(cfg.track)
    vehicle = instantiate(cfg.vehicle)
    start = cfg.env.start
    if cars == 1:
        backend = instantiate(cfg.sim)(track=track, vehicle=vehicle, lidar=lidar)
        fleet = SoloFleet(backend)
        poses = [track.pose_at(float(start.s), float(start.lateral))]
    else:
        rules = replace(RaceRules.from_config(cfg.race), cars=cars)
        poses = rules.grid(track, float(start.s))
        fleet = build_fleet(
            cfg.sim, track=track, vehicle=vehicle, lidar=lidar, cars=cars,
            fault_speed=rules.fault_speed,
        )  # fmt: skip
    return SimBridge(
        transport,
        fleet,
        lidar,
        track,
        [ros_settings(cfg.ros, car) for car in CARS[:cars]],
        start_poses=poses,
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
            "serving %s for %s on %s (domain %d) at %.2f x real time, %.0f Hz",
            cfg.sim.get("_target_"),
            " and ".join(car.name for car in bridge.cars),
            type(transport).__name__,
            settings.domain_id,
            rate,
            1.0 / bridge.fleet.control_dt,
        )
        try:
            spin(transport, bridge.fleet.control_dt / rate, step, done)
        finally:
            bridge.fleet.close()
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

"""`f1exp-drive agent=ftg|dreamer [checkpoint=PATH]`: the policy as a ROS 2 driver node.

Subscribes ros.topics.scan / odom / reset / initialpose, publishes ros.topics.drive (see
conf/ros/default.yaml and f1exp/ros/README.md). The model's LiDAR, action scaling and
observation are the observation contract (env.lidar, env.action, env.speed_scale), with a
checkpoint its own (f1exp.evaluation.adoption); the car's limits from vehicle.*. On exit it
publishes a last speed-0 command.
"""

from __future__ import annotations

import gc
import logging
import math
import os
from collections.abc import Callable

import hydra
from hydra.utils import instantiate
from omegaconf import DictConfig

from f1exp.agents.policy import Policy
from f1exp.cli import entry_point
from f1exp.config import CONF_DIR, set_search_root
from f1exp.ros.convert import time_msg
from f1exp.ros.driver import CommandLimits, DriverNode
from f1exp.ros.scan_matching import ScanMatcher
from f1exp.ros.settings import ros_settings
from f1exp.ros.transport import StopOnSignal, Transport, make_transport, spin

log = logging.getLogger(__name__)


def build_driver(cfg: DictConfig, transport: Transport, policy: Policy | None = None) -> DriverNode:
    """The driver node for the composed config; the policy from cfg.agent unless given. The
    observation contract (env.lidar, env.speed_scale, env.action) is built once, here, and
    shared by the node and the policy."""
    from f1exp.agents.build import build_policy, device_of, policy_context
    from f1exp.envs.factory import contract_actions
    from f1exp.sensors.observation import ObservationContract

    contract = ObservationContract.from_env(cfg.env)
    if policy is None:
        threads = cfg.ros.driver.get("torch_threads")
        if threads is not None and cfg.agent.name != "ftg":
            import torch  # before the policy starts torch's thread pools

            torch.set_num_threads(int(threads))

        context = policy_context(cfg, device=device_of(cfg), contract=contract)
        policy = build_policy(cfg, context=context)
    d = cfg.ros.driver
    vehicle = instantiate(cfg.vehicle)
    cap = math.inf if d.max_speed is None else float(d.max_speed)
    limits = CommandLimits(vehicle.s_min, vehicle.s_max, vehicle.v_min, min(vehicle.v_max, cap))
    angles = contract.scan.raw_angles()  # the sensor's beams the model expects
    matcher = ScanMatcher(angles, str(d.scan_mismatch), float(d.angle_tolerance))
    return DriverNode(
        transport,
        policy,
        ros_settings(cfg.ros),
        contract=contract,
        actions=contract_actions(contract),
        limits=limits,
        matcher=matcher,
        watchdog_timeout=float(d.watchdog_timeout),
    )


def set_priority(nice) -> None:
    """ros.driver.nice: the process's scheduling priority (null: leave it)."""
    if nice is None:
        return
    if not isinstance(nice, int) or not -20 <= nice <= 19:
        raise ValueError(f"ros.driver.nice must be null or an integer in [-20, 19], got {nice!r}")
    try:
        os.setpriority(os.PRIO_PROCESS, 0, nice)
    except PermissionError:
        raise PermissionError(
            f"ros.driver.nice={nice}: raising priority needs root or CAP_SYS_NICE "
            "(or use ros.driver.nice=null)"
        ) from None


def run_driver(cfg: DictConfig, should_stop: Callable[[], bool] | None = None) -> None:
    """Drive until `should_stop()` (default: SIGINT or SIGTERM)."""
    from f1exp.evaluation.adoption import adopt_checkpoint_contract
    from f1exp.evaluation.provenance import refuse_ignored_overrides

    refuse_ignored_overrides(cfg)  # before the transport: a wrong command line starts nothing
    cfg = adopt_checkpoint_contract(cfg)  # a checkpoint drives under its own contract
    set_priority(cfg.ros.driver.nice)
    settings = ros_settings(cfg.ros)
    transport = make_transport(
        settings.transport, str(cfg.ros.driver.node_name), settings.domain_id, settings.use_sim_time
    )
    try:
        node = build_driver(cfg, transport)
        # Everything loaded so far (torch, the model, Hydra) lives as long as the node: move it
        # out of the garbage collector's sight, so a collection between two scans walks only
        # what the callbacks allocate instead of every object of the process.
        gc.collect()
        gc.freeze()
        log.info(
            "driving with agent=%s on %s (domain %d): %s -> %s",
            cfg.agent.name,
            type(transport).__name__,
            settings.domain_id,
            settings.topics.scan,
            settings.topics.drive,
        )
        try:
            spin(
                transport,
                float(cfg.ros.driver.watchdog_period),
                node.tick,
                should_stop or StopOnSignal(),
            )
        finally:
            node.publish(node.steer, 0.0, time_msg(transport.msgs, transport.now()))
            log.info("stopped after %d scans", node.scans)
    finally:
        transport.close()


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> None:
    entry_point("f1exp-drive", lambda cfg, run_dir: run_driver(cfg))(cfg)


def main() -> None:
    set_search_root()
    _main()


if __name__ == "__main__":
    main()

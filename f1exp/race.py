"""`f1exp-race [race.drivers=[...]] [race.circuits=[Spielberg,Monza]] [race.seeds=N]`: drivers
racing each other on named circuits, race.seeds races on each.

Each driver is an agent= option (f1exp/agents/drivers.py); one race is f1exp/evaluation/races.py.
Writes races.md and races.csv (a row per car of every race: finishing position, result, laps,
race time, gap to the winner, overtakes, contacts by cause; and the totals per driver: finished,
wins, the share of races finished ahead of each other driver, contacts per race), results.json
(provenance and every race) and races/CIRCUIT_SEED.png (each car's path in its colour) to
race.out or the run directory; with eval.video=true also CIRCUIT_SEED.mp4 and .gif of every
race (eval.video_* as for f1exp-eval; the follow view on the leader). Returns the first
driver's mean finishing position to Hydra. Its config is f1exp's with the preset
experiments/race.yaml, which main() chooses unless the command line names another preset.
"""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path

import hydra
from omegaconf import DictConfig

from f1exp.cli import entry_point
from f1exp.config import CONF_DIR, set_search_root

log = logging.getLogger(__name__)


def race_circuits(cfg: DictConfig) -> list[str | None]:
    """race.circuits: a list of circuit names (track=circuit), or null for the configured track."""
    names = cfg.race.circuits
    if names is None:
        return [None]
    if isinstance(names, str) or not len(names):
        raise ValueError(f"race.circuits must be null or a list of circuit names, got {names}")
    if "folder" not in cfg.track:
        raise ValueError("race.circuits names real circuits: it needs track=circuit")
    return [str(n) for n in names]


def races(cfg: DictConfig, run_dir: Path) -> dict:
    from hydra.core.hydra_config import HydraConfig

    from f1exp.agents.drivers import build_drivers, driver_envs, driver_labels
    from f1exp.envs.multi_car import build_parallel_env
    from f1exp.evaluation.leaderboard import name_circuit
    from f1exp.evaluation.provenance import provenance
    from f1exp.evaluation.race_report import markdown, totals, write_csv
    from f1exp.evaluation.race_video import race_video
    from f1exp.evaluation.races import RaceSettings, grid_order, race_config, run_race
    from f1exp.evaluation.video import safe_name
    from f1exp.sim.render import save_race_png

    nodes = list(cfg.race.drivers)
    if len(nodes) < 1:
        raise ValueError("race.drivers is empty: list the drivers, e.g. [{agent: ftg}]")
    labels = driver_labels(nodes, "race.drivers")
    settings = RaceSettings.from_config(cfg.race)
    seeds = cfg.race.seeds
    if not isinstance(seeds, int) or seeds < 1:
        raise ValueError(f"race.seeds must be an integer >= 1, got {seeds!r}")
    hydra_cfg = HydraConfig.get() if HydraConfig.initialized() else None
    sim = hydra_cfg.runtime.choices.get("sim") if hydra_cfg else None
    out = Path(cfg.race.out) if cfg.race.out is not None else run_dir
    out.mkdir(parents=True, exist_ok=True)
    # eval.video: each race's MP4 and GIF in eval.video_dir, else beside the tables
    video_dir = Path(cfg.eval.video_dir) if cfg.eval.video_dir is not None else out
    title = f"{' vs '.join(labels)} on sim={sim or cfg.sim._target_}, {settings.laps} laps"
    done = []
    for name in race_circuits(cfg):
        one = cfg.copy()
        if name is not None:
            name_circuit(one.track, name)
        one = race_config(one, len(nodes))
        # each driver's car under its own contract (a checkpoint's); built per grid, as a
        # car's contract is its driver's
        envs = driver_envs(one, nodes, "race.drivers")
        drivers = build_drivers(one, nodes, "race.drivers")
        for j in range(seeds):
            seed = int(cfg.seed) + j
            grid = grid_order(settings.grid_order, len(nodes), j, seed)
            env = build_parallel_env(one, car_envs=[envs[g] for g in grid])
            try:
                stem = f"{safe_name(env.track.name)}_{seed}"
                video = race_video(cfg.eval, video_dir, stem, [labels[g] for g in grid], grid,
                                   settings.laps, env.fleet.control_dt)  # fmt: skip
                result = run_race(env, [drivers[g] for g in grid], [labels[g] for g in grid],
                                  settings, seed, on_frame=video)  # fmt: skip
                if video is not None:
                    log.info("video: %s", ", ".join(str(p) for p in video.finish()))
                done.append(result)
                order = ", ".join(f"{c.driver} ({c.result})" for c in result.by_position())
                log.info("%s seed %d: %s", result.circuit, seed, order)
                (out / "races.md").write_text(markdown(done, labels, title))
                write_csv(done, out / "races.csv")
                # one colour per driver over all races (not per grid slot)
                cars = sorted(result.cars, key=lambda c: labels.index(c.driver))
                save_race_png(env.track, [c.trajectory for c in cars], [c.driver for c in cars],
                              out / "races" / f"{safe_name(result.circuit)}_{seed}.png",
                              f"{result.circuit}, seed {seed}")  # fmt: skip
            finally:
                env.close()
    summary = totals(done, labels)
    record = provenance(cfg, sim, ",".join(str(n) for n in race_circuits(cfg)), "cpu")
    record["agent"] = labels  # the drivers (cfg.agent is no driver of a race)
    results = {"provenance": record, "totals": summary, "races": [r.to_json() for r in done]}
    (out / "results.json").write_text(json.dumps(results, indent=2))
    log.info("wrote %s", out / "races.md")
    return summary


def _race(cfg: DictConfig, run_dir: Path) -> float:
    summary = races(cfg, run_dir)
    first = next(iter(summary["drivers"].values()))
    return float(first["mean_position"])


PRESET = "experiments=race"


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base=None)
def _main(cfg: DictConfig) -> float:
    """The first driver's mean finishing position, returned to Hydra (and its sweepers)."""
    return entry_point("f1exp-race", _race)(cfg)


def main() -> None:
    set_search_root()
    if not any(arg.lstrip("+").startswith("experiments=") for arg in sys.argv[1:]):
        sys.argv.insert(1, PRESET)
    _main()


if __name__ == "__main__":
    main()

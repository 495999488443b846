"""What a DreamerV3 world model predicts where its episodes ended: a full checkpoint's replay
(checkpoint.pt, which carries it) replayed through its world model.

    uv run python experiments/terminal_predictions.py RUN/checkpoint.pt [--weights OTHER.pt]
        [--batches 30] [--seed 0]

Samples --batches replay batches (agent.replay.batch x length steps each) and filters them with
the world model (the posterior, as in training), then prints, for the replayed steps that end an
episode (is_terminal: a crash, a car contact the car caused, a wrong way) and for the others,
the mean reward the reward head predicts against the reward received and the continue head's
probability (1 = the episode goes on). A model that has learned how its episodes end predicts
the terminal penalty there and a continue probability near 0; one that has not is blind to what
the actor's imagined returns should avoid. --weights: another checkpoint's weights (the same
architecture) on this checkpoint's replay, e.g. the weights a fine-tune started from.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def predictions(path: Path, weights: Path | None, batches: int, seed: int) -> dict:
    import gymnasium as gym
    import numpy as np
    import torch
    from omegaconf import OmegaConf

    from f1exp.checkpoint import CheckpointError, load_checkpoint
    from f1exp.learners.protocol import build_learner
    from f1exp.sensors.saved_contract import checkpoint_contract

    payload = load_checkpoint(path)
    if "replay" not in payload:
        raise CheckpointError(f"{path} holds no replay: pass a run's checkpoint.pt, not agent.pt")
    cfg = OmegaConf.create(payload["config"])
    cfg.seed = seed  # the replay's sampling
    obs_space = checkpoint_contract(payload, path).observation_space()
    act_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)  # RaceEnv's (steering, speed)
    learner = build_learner(cfg, obs_space, act_space, "cpu")  # as the run's trainer built it
    learner.load_weights((payload if weights is None else load_checkpoint(weights))["agent"])
    learner.load_run_state(payload["replay"])
    agent, replay = learner.agent, learner.replay
    torch.manual_seed(seed)  # the posterior's latent samples: the same figures every run
    rows = {"reward": [], "terminal": [], "predicted": [], "continue": []}
    with torch.no_grad():
        for _ in range(batches):
            batch = agent._to_device(replay.sample("cpu"))
            _, _, (_, _, feat) = agent.wm.loss(batch)
            rows["reward"].append(batch["reward"].flatten())
            rows["terminal"].append(batch["is_terminal"].flatten())
            rows["predicted"].append(agent.wm.reward_mean(feat).flatten())
            rows["continue"].append(agent.wm.continue_prob(feat).flatten())
    cat = {k: torch.cat(v) for k, v in rows.items()}
    out = {"steps": int(cat["reward"].numel())}
    for name, mask in (("terminal", cat["terminal"]), ("other", ~cat["terminal"])):
        n = int(mask.sum())
        out[name] = {"steps": n}
        if n:
            out[name].update(
                reward=float(cat["reward"][mask].mean()),
                predicted=float(cat["predicted"][mask].mean()),
                continue_prob=float(cat["continue"][mask].mean()),
            )
    return out


def table(result: dict) -> str:
    head = f"{'steps':10s} {'count':>7s} {'reward':>9s} {'predicted':>10s} {'continue':>9s}"
    lines = [f"replayed steps: {result['steps']}", head]
    for name in ("terminal", "other"):
        r = result[name]
        if r["steps"]:
            lines.append(f"{name:10s} {r['steps']:7d} {r['reward']:9.3f} {r['predicted']:10.3f} "
                         f"{r['continue_prob']:9.3f}")  # fmt: skip
        else:
            lines.append(f"{name:10s} {0:7d} (none in the sampled batches)")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("checkpoint", type=Path, help="a run's checkpoint.pt (with its replay)")
    parser.add_argument("--weights", type=Path, default=None, help="another checkpoint's weights")
    parser.add_argument("--batches", type=int, default=30)
    parser.add_argument("--seed", type=int, default=0, help="of the replay and latent samples")
    args = parser.parse_args()
    import torch

    torch.set_num_threads(1)
    print(table(predictions(args.checkpoint, args.weights, args.batches, args.seed)))


if __name__ == "__main__":
    main()

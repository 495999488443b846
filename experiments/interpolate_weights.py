"""Interpolate two checkpoints' weights: theta = (1 - alpha) theta_A + alpha theta_B.

    uv run python experiments/interpolate_weights.py A.pt B.pt --alpha 0.5 --out AB.pt

For a fine-tune B of A (the same architecture and observation contract), the weights between
them often keep what both know: WiSE-FT (Wortsman et al., "Robust fine-tuning of zero-shot
models", CVPR 2022) interpolates a fine-tuned model with the one it started from to keep the
start's robustness with the fine-tune's gains. Here the question is whether a policy between a
MuJoCo fine-tune and its fine-tune on both simulators keeps each one's circuits.

Every floating-point tensor of the agent (world model, actor, critic, the slow critic, the
return statistics, and the averaged actor where both keep one, agent.actor_ema) is interpolated;
any other tensor must be equal in both. The written file is
a weights-only checkpoint (as `--weights-only` exports) with B's config, contract and counters,
no evaluation record (it was B's), and `interpolated: {a, b, alpha}` naming its parents.
"""

from __future__ import annotations

import argparse
from pathlib import Path


def interpolate(a: Path, b: Path, alpha: float) -> dict:
    """The checkpoint payload whose agent weights lie `alpha` of the way from A's to B's (the
    averaged actors' too, where both keep one)."""
    from f1exp.checkpoint import CheckpointError, load_checkpoint

    if not 0.0 <= alpha <= 1.0:
        raise ValueError(f"--alpha must lie in [0, 1], got {alpha}")
    first, second = load_checkpoint(a), load_checkpoint(b)
    if first.get("contract") != second.get("contract"):
        raise CheckpointError(f"{a} and {b} observe under different contracts: no interpolation")
    agent = {k: v for k, v in second["agent"].items() if k not in ("optimizer", "actor_ema")}
    agent["modules"] = _lerp(first["agent"]["modules"], second["agent"]["modules"], alpha, a, b)
    ema_a, ema_b = first["agent"].get("actor_ema"), second["agent"].get("actor_ema")
    if ema_a is not None and ema_b is not None:  # else the loading agent starts it afresh
        agent["actor_ema"] = _lerp(ema_a, ema_b, alpha, a, b)
    keep = {k: second[k] for k in ("config", "contract", "counters") if k in second}
    return {**keep, "agent": agent, "interpolated": {"a": str(a), "b": str(b), "alpha": alpha}}


def _lerp(ma: dict, mb: dict, alpha: float, a: Path, b: Path) -> dict:
    """One state dict's floating tensors lerped; every other tensor must be equal in both."""
    import torch

    from f1exp.checkpoint import CheckpointError

    if list(ma) != list(mb):
        differ = sorted(set(ma) ^ set(mb)) or "their order"
        raise CheckpointError(f"{a} and {b} hold different modules ({differ})")
    out = {}
    for key, wa in ma.items():
        wb = mb[key]
        if wa.shape != wb.shape or wa.dtype != wb.dtype:
            raise CheckpointError(
                f"{key}: {tuple(wa.shape)} {wa.dtype} in {a}, {tuple(wb.shape)} {wb.dtype} in {b}"
            )
        if wa.is_floating_point():
            out[key] = torch.lerp(wa, wb, alpha)
        elif torch.equal(wa, wb):
            out[key] = wa.clone()
        else:
            raise CheckpointError(f"{key}: a tensor of {wa.dtype} that differs between {a}, {b}")
    return type(mb)(out)


def main() -> None:
    from f1exp.checkpoint import save_checkpoint

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("a", type=Path, help="checkpoint A (alpha = 0)")
    parser.add_argument("b", type=Path, help="checkpoint B (alpha = 1), of A's architecture")
    parser.add_argument("--alpha", type=float, required=True, help="the share of B, in [0, 1]")
    parser.add_argument("--out", type=Path, required=True, help="the checkpoint to write")
    args = parser.parse_args()
    save_checkpoint(args.out, interpolate(args.a, args.b, args.alpha))
    print(f"wrote {args.out}: {1 - args.alpha:g} x {args.a} + {args.alpha:g} x {args.b}")


if __name__ == "__main__":
    main()

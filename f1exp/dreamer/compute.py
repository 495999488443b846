"""agent.compute_dtype and agent.compute_world_model: the values they take, and what they became.

`compute_dtype` (auto | float32 | bfloat16) is the dtype of the imagination and actor-critic
matmuls; `compute_world_model` (auto | true | false) puts the world model's update in that dtype
too. `auto` is decided on the machine that trains (f1exp/dreamer/dtype_probe.py): bfloat16 pays
only where the CPU multiplies in it natively, and the world model's sequential filter, B rows
per step, gains from it at some sizes and loses at others. A `ComputeChoice` is what a setting
resolved to, why, and on which machine; checkpoints keep it (`state`), so a resumed run on the
same machine keeps its choice without probing again.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import torch

COMPUTE_DTYPES = {"float32": torch.float32, "bfloat16": torch.bfloat16}
AUTO = "auto"


@dataclass(frozen=True)
class Candidate:
    """One way to run the update: its compute dtype and whether the world model uses it."""

    dtype: str
    world_model: bool

    @property
    def name(self) -> str:
        return f"{self.dtype}+world_model" if self.world_model else self.dtype

    @property
    def short(self) -> str:  # as the log line names it
        short = {"float32": "f32", "bfloat16": "bf16"}[self.dtype]
        return f"{short}+wm" if self.world_model else short


FLOAT32 = Candidate("float32", False)
BFLOAT16 = Candidate("bfloat16", False)
BFLOAT16_WM = Candidate("bfloat16", True)


@dataclass(frozen=True)
class ComputeChoice:
    """What the update computes in, and why: `source` is config (both settings explicit),
    rule (the CPU has no fast bfloat16), probe (timed here) or checkpoint (kept on resume)."""

    dtype: str
    world_model: bool
    source: str
    reason: str
    machine: str  # where it was decided (machine_key): a resume elsewhere decides again
    # the probe's estimate of seconds per update, by Candidate.name; its own wall clock
    timings: dict[str, float] = field(default_factory=dict)
    probe_seconds: float = 0.0

    @property
    def candidate(self) -> Candidate:
        return Candidate(self.dtype, self.world_model)

    @property
    def torch_dtype(self) -> torch.dtype:
        return COMPUTE_DTYPES[self.dtype]

    def line(self) -> str:
        """One log line: `compute dtype: bfloat16, world model float32 (probe: ...)`."""
        wm = self.dtype if self.world_model else "float32"
        return f"compute dtype: {self.dtype}, world model {wm} ({self.reason})"

    def hparams(self) -> dict[str, str | bool]:
        """The resolved settings, for TensorBoard's HParams tab."""
        return {"compute_dtype": self.dtype, "compute_world_model": self.world_model}

    def state(self) -> dict[str, Any]:
        """Plain values, for checkpoints (read weights-only) and run.json."""
        return asdict(self)

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> ComputeChoice:
        return cls(**state)


def check_settings(dtype: Any, world_model: Any) -> None:
    """A clear error naming the key for a value neither setting takes."""
    if dtype not in (AUTO, *COMPUTE_DTYPES):
        raise ValueError(
            f"agent.compute_dtype = {dtype!r}: use one of {AUTO}, {', '.join(COMPUTE_DTYPES)}"
        )
    if not (isinstance(world_model, bool) or world_model == AUTO):
        raise ValueError(
            f"agent.compute_world_model = {world_model!r}: use one of {AUTO}, true, false"
        )


def candidates(dtype: str, world_model: bool | str) -> list[Candidate]:
    """The ways of running the update the two settings allow (one: nothing to decide). In
    float32 the world model's setting changes nothing (autocast to float32 is no autocast)."""
    check_settings(dtype, world_model)
    low = [] if dtype == "float32" else [BFLOAT16, BFLOAT16_WM]
    if world_model != AUTO:
        low = [c for c in low if c.world_model == world_model]
    return ([] if dtype == "bfloat16" else [FLOAT32]) + low


def machine_key(device: torch.device) -> str:
    """What the choice depends on: the CPU (or GPU) model, its bfloat16 class, torch threads."""
    if device.type == "cuda":
        return f"{torch.cuda.get_device_name(device)}, cuda"
    from f1exp.machine import cpu_features

    cpu = cpu_features()
    return f"{cpu.model} ({cpu.kind}), {torch.get_num_threads()} torch threads"

"""What CPU this is: its model and the instruction sets that decide whether bfloat16 pays.

bfloat16 matmuls are fast where the CPU has AMX tiles (Intel Sapphire Rapids and later) or
AVX-512 BF16 instructions (AMD Zen 4/5, Intel Cooper Lake); with AVX2 alone every bfloat16
operand is converted in software. The benchmarks print `machine_line()` with every result, and
the agent's `compute_dtype: auto` reads `cpu_features()` (f1exp/dreamer/dtype_probe.py).
"""

from __future__ import annotations

import os
import platform
from dataclasses import dataclass
from pathlib import Path

CPUINFO = Path("/proc/cpuinfo")
# The instruction sets a benchmark's reader needs, as /proc/cpuinfo names them, and as we print them
ISA_FLAGS = {"amx": "amx_bf16", "avx512_bf16": "avx512_bf16", "avx512f": "avx512f", "avx2": "avx2"}


@dataclass(frozen=True)
class CpuFeatures:
    """The CPU's model name and which of the instruction sets that matter it has."""

    model: str
    amx: bool
    avx512_bf16: bool
    avx512f: bool
    avx2: bool

    @property
    def fast_bfloat16(self) -> bool:
        """Hardware bfloat16 matmuls: AMX or AVX-512 BF16."""
        return self.amx or self.avx512_bf16

    @property
    def kind(self) -> str:
        """A short name of the CPU's bfloat16 class, as the README's tables name rows."""
        if self.amx:
            return "AMX"
        if self.avx512_bf16:
            return "AVX-512 BF16"
        return "AVX-512" if self.avx512f else ("AVX2" if self.avx2 else "no AVX2")

    def isa(self) -> str:
        names = {"amx": "AMX", "avx512_bf16": "AVX-512 BF16", "avx512f": "AVX-512F", "avx2": "AVX2"}
        return ", ".join(f"{names[k]} {'yes' if getattr(self, k) else 'no'}" for k in ISA_FLAGS)


def parse_cpuinfo(text: str) -> CpuFeatures:
    """The features of the first processor listed in a /proc/cpuinfo text."""
    model, flags = "", set()
    for line in text.splitlines():
        key, _, value = line.partition(":")
        key = key.strip()
        if key == "model name" and not model:
            model = value.strip()
        elif key == "flags" and not flags:
            flags = set(value.split())
    present = {name: flag in flags for name, flag in ISA_FLAGS.items()}
    return CpuFeatures(model=model or platform.processor() or "unknown CPU", **present)


def cpu_features(path: Path = CPUINFO) -> CpuFeatures:
    """This machine's features (none known where /proc/cpuinfo cannot be read)."""
    try:
        return parse_cpuinfo(path.read_text())
    except OSError:
        return parse_cpuinfo("")


def load_average() -> tuple[float, float, float]:
    return os.getloadavg()


def machine_line(load_before: tuple[float, float, float] | None = None) -> str:
    """One line naming the machine: CPU model, bfloat16-relevant instruction sets, the cores
    this process may use, and the load average before (if given) and now."""
    cpu = cpu_features()
    now = " ".join(f"{x:.2f}" for x in load_average())
    load = f"load average {now}"
    if load_before is not None:
        before = " ".join(f"{x:.2f}" for x in load_before)
        load = f"load average before {before}, after {now}"
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return f"machine: {cpu.model}; {cpu.isa()}; {cores} cores usable; {load}"

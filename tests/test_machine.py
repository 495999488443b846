"""The machine line's fields, from /proc/cpuinfo texts of the CPUs this project has met."""

import re

from f1exp.machine import cpu_features, machine_line, parse_cpuinfo

# Abridged from the two 2-core VMs' /proc/cpuinfo (flags cut to the ones that matter) and an
# AVX2-only desktop part
INTEL_AMX = """processor\t: 0
model name\t: Intel(R) Xeon(R) Processor
flags\t\t: fpu sse2 avx2 avx512f avx512_bf16 amx_bf16 amx_tile amx_int8
"""
AMD_ZEN5 = """processor\t: 0
model name\t: AMD EPYC 9B45
flags\t\t: fpu sse2 avx2 avx512f avx512_bf16 avx512_vnni
"""
AVX2_ONLY = """processor\t: 0
model name\t: Intel(R) Core(TM) i7-8700 CPU @ 3.20GHz
flags\t\t: fpu sse2 avx avx2 fma
processor\t: 1
model name\t: a second processor, not read
flags\t\t: amx_bf16
"""


def test_instruction_sets_from_cpuinfo():
    intel, amd, old = (parse_cpuinfo(t) for t in (INTEL_AMX, AMD_ZEN5, AVX2_ONLY))
    assert (intel.amx, intel.avx512_bf16, intel.avx2, intel.fast_bfloat16) == (1, 1, 1, 1)
    assert intel.kind == "AMX" and intel.model == "Intel(R) Xeon(R) Processor"
    assert (amd.amx, amd.avx512_bf16, amd.fast_bfloat16, amd.kind) == (0, 1, 1, "AVX-512 BF16")
    # only the first processor's lines count
    assert (old.amx, old.avx512f, old.avx2, old.fast_bfloat16, old.kind) == (0, 0, 1, 0, "AVX2")
    assert old.isa() == "AMX no, AVX-512 BF16 no, AVX-512F no, AVX2 yes"


def test_unreadable_cpuinfo_gives_no_features(tmp_path):
    cpu = cpu_features(tmp_path / "absent")
    assert not (cpu.amx or cpu.avx512_bf16 or cpu.avx2) and cpu.model


def test_machine_line_names_model_isa_cores_and_load():
    line = machine_line(load_before=(1.0, 0.5, 0.25))
    cpu = cpu_features()
    assert line.startswith(f"machine: {cpu.model}; {cpu.isa()}; ")
    assert re.search(
        r"; \d+ cores usable; load average before 1.00 0.50 0.25, after [\d. ]+$", line
    )
    assert re.search(r"; load average [\d.]+ [\d.]+ [\d.]+$", machine_line())

"""agent.compute_dtype / compute_world_model: auto takes the faster setting the probe finds
(float32 on a CPU without bfloat16 instructions), explicit values are checked, and checkpoints
keep the choice."""

import pytest
import torch
from omegaconf import OmegaConf

from f1exp import machine
from f1exp.checkpoint import load_checkpoint, save_checkpoint
from f1exp.dreamer import build_agent, dtype_probe
from f1exp.dreamer.compute import BFLOAT16, BFLOAT16_WM, FLOAT32

AMX = machine.CpuFeatures("Test CPU with AMX", amx=True, avx512_bf16=True, avx512f=True, avx2=True)
AVX2 = machine.CpuFeatures("Test CPU, AVX2 only", amx=False, avx512_bf16=False, avx512f=False,
                           avx2=True)  # fmt: skip


def auto_agent(space, helpers, **settings):
    settings = {"compute_dtype": "auto", "compute_world_model": "auto", **settings}
    cfg = helpers.make_cfg(**settings, replay__batch=4, replay__length=16, imag_last=8)
    torch.manual_seed(0)
    return build_agent(cfg, space, helpers.act_space)


@pytest.fixture
def probe(monkeypatch):
    """A CPU with fast bfloat16, and a probe whose part timings the test sets (probe.parts);
    probe.calls counts the probes run."""

    class Stub:
        parts = {}
        calls = 0

        def __call__(self, agent, dtypes, warmup, repeats, seconds):
            self.calls += 1
            return {part: {d: self.parts[part][d] for d in ds} for part, ds in dtypes.items()}

    stub = Stub()
    monkeypatch.setattr(machine, "cpu_features", lambda: AMX)
    monkeypatch.setattr(dtype_probe, "time_parts", stub)
    return stub


# part seconds (world model, actor-critic) by dtype -> the candidate auto must take
CASES = {
    "bfloat16 faster, world model slower in it": ((1.0, 1.1), (2.0, 1.0), BFLOAT16),
    "bfloat16 faster, world model too": ((1.0, 0.8), (2.0, 1.0), BFLOAT16_WM),
    "float32 faster": ((1.0, 1.2), (1.0, 1.3), FLOAT32),
    "bfloat16 within the margin": ((1.0, 1.0), (1.0, 0.99), FLOAT32),
}


@pytest.mark.parametrize("case", CASES)
def test_auto_takes_the_faster_setting_the_probe_finds(space, helpers, probe, case):
    (wm32, wm16), (ac32, ac16), want = CASES[case]
    probe.parts = {
        "world_model": {"float32": wm32, "bfloat16": wm16},
        "actor_critic": {"float32": ac32, "bfloat16": ac16},
    }
    choice = auto_agent(space, helpers).resolve_compute()
    assert choice.candidate == want and choice.source == "probe"
    assert set(choice.timings) == {"float32", "bfloat16", "bfloat16+world_model"}
    assert choice.timings["bfloat16+world_model"] == pytest.approx(wm16 + ac16)
    assert "probe" in choice.line() and "f32" in choice.line()


@pytest.mark.parametrize(
    ("dtype", "world_model", "timed", "want"),
    [
        ("auto", True, ["world_model", "actor_critic"], BFLOAT16_WM),  # f32 or bf16 + wm
        ("auto", False, ["actor_critic"], BFLOAT16),  # the world model's part is alike
        ("bfloat16", "auto", ["world_model"], BFLOAT16_WM),
        ("float32", "auto", [], FLOAT32),  # nothing to decide: no probe
        ("bfloat16", False, [], BFLOAT16),
    ],
)
def test_each_combination_probes_only_what_differs(
    space, helpers, probe, monkeypatch, dtype, world_model, timed, want
):
    probe.parts = {
        "world_model": {"float32": 1.0, "bfloat16": 0.5},
        "actor_critic": {"float32": 2.0, "bfloat16": 1.0},
    }
    seen = []
    stub = probe.__call__

    def record(agent, dtypes, *how):
        seen.extend(dtypes)
        return stub(agent, dtypes, *how)

    monkeypatch.setattr(dtype_probe, "time_parts", record)
    choice = auto_agent(space, helpers, compute_dtype=dtype, compute_world_model=world_model)
    choice = choice.resolve_compute()
    assert choice.candidate == want
    assert sorted(seen) == sorted(timed)
    assert choice.source == ("probe" if timed else "config")


@pytest.mark.parametrize("world_model", ["auto", True, False])
def test_a_cpu_without_bfloat16_takes_float32_without_a_probe(
    space, helpers, probe, monkeypatch, world_model
):
    monkeypatch.setattr(machine, "cpu_features", lambda: AVX2)
    choice = auto_agent(space, helpers, compute_world_model=world_model).resolve_compute()
    assert choice.candidate == FLOAT32 and choice.source == "rule" and probe.calls == 0
    assert "no bfloat16 instructions" in choice.line() and "AVX2" in choice.line()
    explicit = auto_agent(space, helpers, compute_dtype="bfloat16").resolve_compute()
    assert explicit.candidate == BFLOAT16 and probe.calls == 0  # its world model in float32


@pytest.mark.parametrize(
    ("key", "value"), [("compute_dtype", "float16"), ("compute_world_model", "maybe")]
)
def test_an_invalid_setting_names_the_key(space, helpers, key, value):
    cfg = helpers.make_cfg(**{key: value})
    with pytest.raises(ValueError, match=f"agent.{key} = '{value}'"):
        build_agent(cfg, space, helpers.act_space)


def test_the_checkpoint_keeps_the_choice_and_a_resume_here_keeps_it(
    space, helpers, probe, tmp_path, monkeypatch, caplog
):
    probe.parts = {
        "world_model": {"float32": 1.0, "bfloat16": 0.5},
        "actor_critic": {"float32": 2.0, "bfloat16": 1.0},
    }
    agent = auto_agent(space, helpers)
    with caplog.at_level("INFO"):
        agent.train_step(helpers.random_batch(space))  # the first update decides
    assert "compute dtype: bfloat16, world model bfloat16 (probe" in caplog.text
    path = tmp_path / "checkpoint.pt"
    save_checkpoint(path, {"config": {}, "agent": agent.state_dict(), "counters": {}})
    saved = load_checkpoint(path)["agent"]["compute"]
    assert (saved["dtype"], saved["world_model"], saved["source"]) == ("bfloat16", True, "probe")
    assert saved["timings"]["float32"] == pytest.approx(3.0) and saved["probe_seconds"] >= 0
    assert saved["machine"].startswith("Test CPU with AMX")

    resumed = auto_agent(space, helpers)
    resumed.load_state_dict(load_checkpoint(path)["agent"])
    choice = resumed.resolve_compute()
    assert choice.candidate == BFLOAT16_WM and choice.source == "checkpoint"
    assert probe.calls == 1 and choice.timings == saved["timings"]
    again = auto_agent(space, helpers)  # resumed twice: still the first probe's figures
    again.load_state_dict(resumed.state_dict())
    assert "kept from the checkpoint" in again.resolve_compute().line()
    assert again.resolve_compute().line().count("kept") == 1

    monkeypatch.setattr(machine, "cpu_features", lambda: AMX.__class__(**{**vars(AMX),
                        "model": "Another CPU"}))  # fmt: skip
    elsewhere = auto_agent(space, helpers)
    elsewhere.load_state_dict(load_checkpoint(path)["agent"])
    assert elsewhere.resolve_compute().source == "probe" and probe.calls == 2
    explicit = auto_agent(space, helpers, compute_dtype="float32")  # the config decides
    explicit.load_state_dict(load_checkpoint(path)["agent"])
    assert explicit.resolve_compute().candidate == FLOAT32


def test_an_old_checkpoint_loads_with_its_explicit_settings(space, helpers, probe, tmp_path):
    """Checkpoints before auto hold compute_dtype explicitly and lack compute_world_model and
    the agent's compute record: they load, and train as they did, without a probe."""
    cfg = helpers.make_cfg(compute_dtype="bfloat16")
    old = OmegaConf.to_container(cfg, resolve=True)
    old["agent"].pop("compute_world_model")
    old["agent"].pop("dtype_probe")
    torch.manual_seed(0)
    state = build_agent(cfg, space, helpers.act_space).state_dict()
    assert "compute" not in state  # never trained: nothing decided yet
    path = tmp_path / "old.pt"
    save_checkpoint(path, {"config": old, "agent": state, "counters": {}})
    payload = load_checkpoint(path)
    rebuilt = build_agent(OmegaConf.create(payload["config"]), space, helpers.act_space)
    rebuilt.load_state_dict(payload["agent"])
    rebuilt.train_step(helpers.random_batch(space))
    assert rebuilt.compute.candidate == BFLOAT16 and rebuilt.compute.source == "config"
    assert probe.calls == 0


def test_the_real_probe_runs_and_leaves_the_agent_as_it_was(space, helpers, monkeypatch):
    """The probe itself, on a tiny agent (any CPU: bfloat16 is emulated where it is not native):
    timings for every candidate, and the agent's weights and random stream untouched."""
    monkeypatch.setattr(machine, "cpu_features", lambda: AMX)
    agent = auto_agent(
        space, helpers, compile="true", dtype_probe__repeats=1, dtype_probe__seconds=0.0
    )
    before = [p.detach().clone() for p in agent.modules.parameters()]
    rng = torch.get_rng_state()
    choice = agent.resolve_compute()
    assert choice.source == "probe" and all(t > 0 for t in choice.timings.values())
    assert set(choice.timings) == {"float32", "bfloat16", "bfloat16+world_model"}
    assert torch.equal(torch.get_rng_state(), rng) and agent.updates == 0
    for p, q in zip(before, agent.modules.parameters(), strict=True):
        assert torch.equal(p, q)

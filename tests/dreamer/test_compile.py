"""agent.compile: the update switches to torch.compile after compile_after eager updates, and a
compiled update computes what the eager one does (same losses, same new weights)."""

import pytest
import torch

from f1exp.dreamer import build_agent

# The compiling tests are in the integration set; inductor is imported by them alone (seconds
# of every collection otherwise).


def make_agent(space, helpers, **overrides):
    torch.manual_seed(0)
    return build_agent(helpers.make_cfg(**overrides), space, helpers.act_space)


@pytest.mark.integration  # the compiler: tens of seconds per agent
@pytest.mark.parametrize("compile_mlps", [False, True])
def test_compiled_update_matches_the_eager_one(space, helpers, compile_mlps):
    settings = dict(compute_dtype="float32", imag_last=4, compile_mlps=compile_mlps)
    eager = make_agent(space, helpers, compile="false", **settings)
    compiled = make_agent(space, helpers, compile="true", compile_after=1, **settings)
    import torch._inductor.config as inductor_config

    batches = [helpers.random_batch(space, B=3, T=8, seed=s) for s in range(3)]
    # fallback_random: the compiled sampler draws the same numbers as eager (inductor's own
    # generator would otherwise give other, equally valid, samples)
    with inductor_config.patch(fallback_random=True):
        for i, batch in enumerate(batches):
            torch.manual_seed(100 + i)
            want = eager.train_step(batch)
            torch.manual_seed(100 + i)
            got = compiled.train_step(batch)
            assert compiled.compiled == (i >= 1), "compiles after compile_after=1 updates"
            for key in ("loss/world_model", "loss/actor", "loss/critic", "world_model/kl"):
                assert got[key] == pytest.approx(want[key], rel=1e-4, abs=1e-6), (i, key)
    assert "train/compile_seconds" in got and got["train/compile_seconds"] > 0
    assert "train/compile_seconds" not in want
    for p, q in zip(eager.modules.parameters(), compiled.modules.parameters(), strict=True):
        torch.testing.assert_close(q, p, rtol=1e-4, atol=1e-5)


def test_negative_compile_after_names_the_key(space, helpers):
    with pytest.raises(ValueError, match="agent.compile_after"):
        make_agent(space, helpers, compile_after=-1)


@pytest.mark.integration  # dynamo traces the whole update before the compiler is called
def test_a_failing_compiler_leaves_training_eager(space, helpers, caplog, tmp_path, monkeypatch):
    import torch._dynamo
    import torch._inductor.config as inductor_config

    # Nothing compiled before may serve this update: an earlier test's graphs of the same
    # shapes (dynamo's cache on the loop functions) or kernels (inductor's on-disk cache).
    torch._dynamo.reset()
    monkeypatch.setenv("TORCHINDUCTOR_CACHE_DIR", str(tmp_path / "inductor"))
    agent = make_agent(space, helpers, compile="true", compile_after=0, imag_last=4)
    batch = helpers.random_batch(space, B=3, T=8)
    no_compiler = {"cpp.cxx": ("f1exp-no-such-compiler",), "fx_graph_cache": False}
    with inductor_config.patch(no_compiler), caplog.at_level("WARNING"):
        out = agent.train_step(batch)
        agent.train_step(batch)  # and does not try again
    assert "torch.compile failed, training eagerly" in caplog.text
    assert caplog.text.count("torch.compile failed") == 1
    assert not agent.compiled and out["train/updates"] == 1.0
    assert "train/compile_seconds" not in out


def test_a_compile_error_at_a_later_update_falls_back_to_eager(space, helpers, caplog):
    """A recompilation that fails after the first compiled update (a new shape, a lazily
    compiled backward: a C++ compile error from inductor) redoes that update eagerly."""
    from torch._inductor.exc import CppCompileError

    agent = make_agent(space, helpers, compile="false", imag_last=4)
    batch = helpers.random_batch(space, B=3, T=8)
    agent.train_step(batch)
    agent._set_compiled(False)  # imports torch._dynamo; then pretend the compiler ran
    agent.compiled, eager_update, calls = True, agent._update, []

    def failing_once(b):
        calls.append(1)
        if len(calls) == 1:
            raise CppCompileError(["g++"], "error: the compiler failed")
        return eager_update(b)

    agent._update = failing_once
    with caplog.at_level("WARNING"):
        out = agent.train_step(batch)
    assert "torch.compile failed, training eagerly" in caplog.text
    assert len(calls) == 2 and not agent.compiled and agent.compile_failed
    assert out["train/updates"] == 2.0  # the failed attempt changed nothing


@pytest.mark.integration
def test_compiled_bfloat16_world_model_update_matches_the_eager_one(space, helpers):
    """agent.compute_world_model: the filter on weights cast once (torch.func.functional_call)
    compiles, and its world-model loss agrees with eager's to bfloat16 precision."""
    import torch._inductor.config as inductor_config

    settings = dict(compute_dtype="bfloat16", compute_world_model="true", imag_last=4)
    eager = make_agent(space, helpers, compile="false", **settings)
    compiled = make_agent(space, helpers, compile="true", compile_after=0, **settings)
    batch = helpers.random_batch(space, B=3, T=8)
    with inductor_config.patch(fallback_random=True):
        torch.manual_seed(7)
        want = eager.train_step(batch)
        torch.manual_seed(7)
        got = compiled.train_step(batch)
    assert compiled.compiled and not compiled.compile_failed
    for key in ("loss/world_model", "loss/decoder", "world_model/kl"):
        assert got[key] == pytest.approx(want[key], rel=2e-2), key

"""The DreamerV3 defaults are the reference's (danijar/dreamerv3 dreamerv3/configs.yaml, checked
at commit 05699cd, and the paper), except the deliberate deviations listed in
DEVIATIONS, each with its reason. Changing a default in conf/agent/dreamer.yaml (or a model
preset named after a reference size, or the train ratio) fails here until the change is
either undone or listed below with why."""

import pytest
from omegaconf import OmegaConf

from f1exp.config import compose

# agent.<key> as the reference sets it.
REFERENCE = {
    "replay.batch": 16,  # sequences per update
    "replay.length": 64,  # steps per sequence
    "norm": "rms",  # RMSNorm
    "act": "silu",
    "rssm.unimix": 0.01,  # 1 % uniform mix of the latent categoricals
    "rssm.free_nats": 1.0,  # free bits of the dyn and rep KL terms
    "rssm.imglayers": 2,
    "rssm.obslayers": 1,
    "rssm.dynlayers": 1,
    "decoder.layers": 3,
    "reward_head.layers": 1,
    "reward_head.outscale": 0.0,  # zero-initialised output layer
    "continue_head.layers": 1,
    "continue_head.outscale": 1.0,
    "twohot.bins": 255,  # bins = symexp(linspace(-20, 20, 255))
    "twohot.limit": 20.0,
    "actor.layers": 3,
    "actor.outscale": 0.01,
    "actor.minstd": 0.1,  # std = (maxstd - minstd) sigmoid(x + 2) + minstd
    "actor.maxstd": 1.0,
    "critic.layers": 3,
    "critic.outscale": 0.0,  # zero-initialised output layer
    "loss_scales.rec": 1.0,
    "loss_scales.rew": 1.0,
    "loss_scales.con": 1.0,
    "loss_scales.dyn": 1.0,  # dyn = max(1, KL(sg(post) || prior))
    "loss_scales.rep": 0.1,  # rep = max(1, KL(post || sg(prior)))
    "loss_scales.policy": 1.0,
    "loss_scales.value": 1.0,
    "loss_scales.repval": 0.3,  # replayed-value loss
    "imag_length": 15,  # imagination horizon
    "imag_last": 0,  # imagine from every replayed step
    "horizon": 333,  # gamma = 1 - 1 / 333 = 0.997
    "contdisc": True,  # gamma folded into the continue target
    "lam": 0.95,  # lambda of the lambda-returns
    "actent": 3.0e-4,  # entropy bonus
    "actor_grad": "reinforce",  # the REINFORCE gradient for every action type
    "imag_action_clip": False,  # imagined actions reach the world model as the actor drew them
    "actor_ema.rate": 0.0,  # the reference keeps no averaged actor
    "policy.actor": "raw",  # and acts with the trained one
    "slowreg": 1.0,  # critic regulariser towards the slow critic
    "slowtar": False,  # returns bootstrap from the fast critic
    "slow_critic.rate": 0.02,  # EMA rate per update
    "slow_critic.every": 1,
    "retnorm.rate": 0.01,  # S = EMA(P95 - P5), advantage / max(1, S)
    "retnorm.limit": 1.0,
    "retnorm.perclo": 5.0,
    "retnorm.perchi": 95.0,
    "reward_grad": True,
    "repval_loss": True,
    "repval_grad": True,
    "opt.lr": 4.0e-5,
    "opt.eps": 1.0e-20,
    "opt.beta1": 0.9,
    "opt.beta2": 0.999,
    "opt.warmup": 1000,  # updates of linear warm-up
    "opt.clip": "agc",  # adaptive gradient clipping
    "policy.latent": "sample",  # the acting policy samples its posterior latent ...
    "policy.action": "sample",  # ... and its action, in evaluation too
    "opt.agc": 0.3,
}
# The reference's named sizes (conf/model/ presets of the same name).
REFERENCE_SIZES = {
    "size1m": {"deter": 512, "hidden": 64, "stoch": 32, "classes": 4, "units": 64, "blocks": 8},
    "size12m": {
        "deter": 2048,
        "hidden": 256,
        "stoch": 32,
        "classes": 16,
        "units": 256,
        "blocks": 8,
    },
}
REFERENCE_TRAIN_RATIO = 32  # replayed steps per env step (the reference's default)

# The project's deliberate deviations, in one place: key -> (our value, why).
DEVIATIONS = {
    "agent.opt.lr": (1.0e-4, "4e-5 did not learn within a two-core CPU budget (README)"),
    "agent.opt.warmup": (300, "scaled down with the shorter CPU runs (README)"),
    "agent.imag_last": (32, "imagination from the last 32 steps halves the actor-critic cost"),
    "agent.actor_grad": (
        "backprop",
        "DreamerV3's first release for continuous actions (and DreamerV1/V2): far lower "
        "variance, what learned within a CPU budget here; the REINFORCE run collapsed (README)",
    ),
    "agent.policy.action": (
        "mean",
        "evaluation and the car drive with the actor's mean (DreamerV1/V2's evaluation): the "
        "trained driver's most likely command, no action noise on the car",
    ),
    "trainer.train_ratio": (48, "the ratio the default run learned with on two cores (README)"),
}


def expected(key: str, reference):
    return DEVIATIONS[key][0] if key in DEVIATIONS else reference


@pytest.fixture(scope="module")
def cfg():
    return compose(["agent=dreamer"])


@pytest.mark.parametrize("key", sorted(REFERENCE))
def test_agent_default_is_the_reference_or_a_listed_deviation(cfg, key):
    value = OmegaConf.select(cfg.agent, key, default="<missing>")
    want = expected(f"agent.{key}", REFERENCE[key])
    why = DEVIATIONS.get(f"agent.{key}", (None, "the reference's value"))[1]
    assert value == want, (
        f"conf/agent/dreamer.yaml: agent.{key} = {value!r}, expected {want!r} ({why}); "
        "a deliberate change goes into DEVIATIONS with its reason"
    )


@pytest.mark.parametrize("size", sorted(REFERENCE_SIZES))
def test_model_presets_named_after_reference_sizes_have_their_shapes(size):
    model = compose([f"model={size}"]).model
    for key, value in REFERENCE_SIZES[size].items():
        assert model[key] == value, f"conf/model/{size}.yaml: {key} = {model[key]}, ref {value}"


def test_train_ratio_is_the_reference_or_a_listed_deviation():
    ratio = compose([]).trainer.train_ratio
    assert ratio == expected("trainer.train_ratio", REFERENCE_TRAIN_RATIO)


def test_every_deviation_names_a_real_default_and_differs_from_the_reference():
    known = {f"agent.{k}": v for k, v in REFERENCE.items()}
    known["trainer.train_ratio"] = REFERENCE_TRAIN_RATIO
    for key, (ours, why) in DEVIATIONS.items():
        assert key in known, f"DEVIATIONS[{key!r}]: not a reference default listed here"
        assert ours != known[key], f"DEVIATIONS[{key!r}]: the reference's value, not a deviation"
        assert why.strip(), f"DEVIATIONS[{key!r}] needs its reason"

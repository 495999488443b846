"""DreamerAgent: the world model, actor-critic and optimiser behind the trainer's API."""

from __future__ import annotations

import copy
import logging
import os
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any, NamedTuple

import gymnasium as gym
import numpy as np
import torch
from torch import nn

from .behavior import ActorCritic
from .compute import ComputeChoice, candidates, check_settings, machine_key
from .cpu_memory import retain_freed_memory
from .nets import MLP
from .optim import LaProp, count_params
from .settings import node, settings
from .world_model import WorldModel

log = logging.getLogger(__name__)

# torch.compile's cache (inductor's compiled graphs): persistent, instead of its default in /tmp.
COMPILE_CACHE = Path.home() / ".cache" / "f1exp" / "torchinductor"
# Graphs torch.compile may keep per code object (its default, 8, is too few): every RSSM of a
# process shares one filter_step and img_step code object and every MLP one wrapper, each
# instance and grad mode being a variant; past the limit dynamo silently runs the rest eagerly.
COMPILED_VARIANTS = 64
ACTORS = ("raw", "ema")  # agent.policy.actor: the trained actor, or its weights' moving average


class PolicyState(NamedTuple):
    """Recurrent state of the acting policy: RSSM (deter, stoch) and the previous action."""

    deter: torch.Tensor  # (B, deter)
    stoch: torch.Tensor  # (B, stoch, classes)
    action: torch.Tensor  # (B, act_dim), the action sent at the previous step


class DreamerAgent:
    """See f1exp/dreamer/__init__.py for the contract."""

    def __init__(
        self,
        obs_space: gym.spaces.Dict,
        act_space: gym.spaces.Box,
        cfg: Any,
        device: torch.device | str = "cpu",
    ):
        """`cfg`: the root config (its `agent`, `model` and `encoder` nodes)."""
        if not isinstance(act_space, gym.spaces.Box) or len(act_space.shape) != 1:
            raise ValueError(f"DreamerAgent needs a 1-D Box action space, got {act_space}")
        if not (np.allclose(act_space.low, -1.0) and np.allclose(act_space.high, 1.0)):
            raise ValueError(f"actions must be normalised to [-1, 1], got {act_space}")
        act_dim = act_space.shape[0]
        agent, model, encoder = settings(cfg, "agent"), settings(cfg, "model"), node(cfg, "encoder")
        self.cfg = agent
        self.device = torch.device(device)
        self.obs_keys = sorted(obs_space.spaces)
        self.obs_space = dict(obs_space.spaces)
        self.act_dim = act_dim
        self.wm = WorldModel(obs_space, act_dim, agent, model, encoder)
        self.ac = ActorCritic(self.wm.rssm.feat_dim, act_dim, agent, model.units)
        self.modules = nn.ModuleDict(dict(wm=self.wm, ac=self.ac)).to(self.device)
        self.wm.twohot.to(self.device)
        self.actor_ema = self._averaged_actor(agent.actor_ema)
        self.opt = LaProp(self.param_groups(), **agent.opt)
        self.updates = 0
        self.nonfinite_skips = 0
        check_settings(agent.compute_dtype, agent.compute_world_model)
        # What the update computes in: decided at the first update, or by the trainer at start
        # (resolve_compute); acting never needs it, so evaluating and driving never probe.
        self.compute: ComputeChoice | None = None
        if int(agent.compile_after) < 0:
            raise ValueError(f"agent.compile_after must be >= 0, got {agent.compile_after}")
        self.compiled = self.compile_failed = False
        self.compile_seconds = 0.0  # wall clock of the first compiled update (compile + run)
        m = agent.cpu_memory
        if self.device.type == "cpu" and m.retain:
            retain_freed_memory(m.mmap_threshold, m.trim_threshold, m.top_pad)

    def _averaged_actor(self, ema: Any) -> nn.Module | None:
        """agent.actor_ema: an exponential moving average of the actor's weights, for acting
        only (agent.policy.actor=ema); training data is collected with the actor itself. Kept
        outside `modules`, so checkpoints without it load as before."""
        rate = float(ema.rate)
        if not 0.0 <= rate <= 1.0:
            raise ValueError(f"agent.actor_ema.rate must be in [0, 1], got {ema.rate}")
        if rate == 0.0:
            return None
        return copy.deepcopy(self.ac.actor).requires_grad_(False).eval()

    @torch.no_grad()
    def update_actor_ema(self) -> None:
        """theta_ema <- theta_ema + rate (theta - theta_ema), after each applied update."""
        if self.actor_ema is not None:
            ema, live = list(self.actor_ema.parameters()), list(self.ac.actor.parameters())
            torch._foreach_lerp_(ema, live, float(self.cfg.actor_ema.rate))

    def acting_with(self, actor: str) -> DreamerAgent:
        """This agent (`raw`), or a view of it that acts with the averaged actor (`ema`): the
        same world model, no weights copied; for driving only, never for training."""
        if actor not in ACTORS:
            raise ValueError(f"agent.policy.actor must be one of {ACTORS}, got {actor!r}")
        if actor == "raw":
            return self
        if self.actor_ema is None:
            raise ValueError(
                "agent.policy.actor=ema: this agent keeps no averaged actor "
                "(train with agent.actor_ema.rate > 0)"
            )
        view = copy.copy(self)
        view.ac = nn.ModuleDict(dict(actor=self.actor_ema))  # what acting reads: ac.actor
        return view

    def resolve_compute(self) -> ComputeChoice:
        """agent.compute_dtype and agent.compute_world_model as this machine runs them: as
        configured, or for `auto` by the CPU's instruction sets or a probe of a few seconds
        (f1exp/dreamer/dtype_probe.py); logged once."""
        if self.compute is None:
            from .dtype_probe import decide

            self.compute = decide(self)
            log.info(self.compute.line())
        return self.compute

    def autocast(self, enabled: bool = True):
        """Matmuls in the compute dtype (reference: bfloat16 compute, float32 parameters);
        distributions and losses cast their inputs to float32. Always used for imagination and
        the actor-critic (batches of B x T x H rows); for the world model's update only where
        compute_world_model resolved to true, since its sequential filter runs on only B rows
        per step, where bfloat16 pays at size12m but not always at the cpu preset (README
        Results, update cost)."""
        dtype = self.resolve_compute().torch_dtype
        return torch.autocast(
            self.device.type, dtype=dtype, enabled=enabled and dtype != torch.float32
        )

    # ----- parameters -----
    def param_groups(self) -> dict[str, list[nn.Parameter]]:
        return {
            "world_model": list(self.wm.parameters()),
            "actor": list(self.ac.actor.parameters()),
            "critic": list(self.ac.critic.net.parameters()),
        }

    def param_counts(self) -> dict[str, int]:
        """Trainable parameters of world_model, actor, critic (the slow critic copy, a target
        network, is not counted)."""
        return {k: count_params(v) for k, v in self.param_groups().items()}

    def parameters(self):
        """Every trainable parameter (all groups)."""
        return [p for group in self.param_groups().values() for p in group]

    # ----- acting -----
    def initial_state(self, batch: int) -> PolicyState:
        deter, stoch = self.wm.rssm.initial(batch, self.device)
        return PolicyState(deter, stoch, torch.zeros(batch, self.act_dim, device=self.device))

    @torch.inference_mode()
    def policy(
        self,
        obs: Mapping[str, torch.Tensor],
        state: PolicyState,
        is_first: torch.Tensor,
        explore: bool,
    ) -> tuple[torch.Tensor, PolicyState]:
        """One step for B envs. Where is_first, the state is reset before the step. explore=True
        samples the action, False takes the policy mean (the reference always samples). The
        latent is sampled either way, as in the reference. Actions are clipped to [-1, 1]."""
        deter = self.policy_core(state, is_first)
        return self.policy_readout(obs, deter, explore)

    @torch.inference_mode()
    def policy_core(self, state: PolicyState, is_first: torch.Tensor) -> torch.Tensor:
        """The part of `policy` that needs no observation: the next deterministic state."""
        is_first = torch.as_tensor(is_first, dtype=torch.bool, device=self.device)
        return self.wm.rssm.obs_core(state.deter, state.stoch, state.action, is_first)

    @torch.inference_mode()
    def policy_readout(
        self,
        obs: Mapping[str, torch.Tensor],
        deter: torch.Tensor,
        explore: bool,
        uniform: torch.Tensor | None = None,
        noise: torch.Tensor | None = None,
        sample_latent: bool = True,
    ) -> tuple[torch.Tensor, PolicyState]:
        """The rest of `policy`, given `policy_core`'s state: encode, posterior, actor.
        `uniform` (B, stoch) draws the latent sample and `noise` (B, act_dim) the explored
        action's, for a caller with its own seeded generator (else torch's global RNG);
        sample_latent=False takes the posterior's most likely latent instead."""
        obs = {
            k: torch.as_tensor(obs[k], dtype=torch.float32, device=self.device)
            for k in self.wm.encoder.keys
        }
        stoch = self.wm.rssm.obs_posterior(deter, self.wm.encoder(obs), sample_latent, uniform)
        mean, std = self.ac.actor.dist(self.wm.rssm.feat(deter, stoch))
        if explore:
            action = mean + std * (torch.randn_like(mean) if noise is None else noise)
        else:
            action = mean
        action = action.clamp(-1.0, 1.0)
        return action, PolicyState(deter, stoch, action)

    # ----- learning -----
    def _to_device(self, batch: Mapping[str, Any]) -> dict[str, torch.Tensor]:
        need = [*self.obs_keys, "action", "reward", "is_first", "is_terminal"]
        missing = [k for k in need if k not in batch]
        if missing:
            raise KeyError(f"train_step batch lacks {missing} (has {sorted(batch)})")
        out = {}
        for k in need:
            dtype = torch.bool if k.startswith("is_") else torch.float32
            out[k] = torch.as_tensor(batch[k], device=self.device).to(dtype)
        B, T = out["reward"].shape
        if out["action"].shape != (B, T, self.act_dim):
            raise ValueError(
                f"batch action shape {tuple(out['action'].shape)} != {(B, T, self.act_dim)}"
            )
        return out

    def train_step(self, batch: Mapping[str, Any]) -> dict[str, float]:
        """One update of world model, actor and critic on a (B, T) batch; returns metrics.
        If an input, the loss or a gradient is not finite, nothing is updated (weights, optimiser
        moments, return statistics, slow critic) and train/nonfinite_skips counts it."""
        self.resolve_compute()  # before the timer of the first update starts
        if not self.compiled and not self._compile_due():
            return self._with_compile_seconds(self._update(batch))
        first = not self.compiled
        if first:
            self._set_compiled(True)
        # A compile can fail at the first compiled update or at a later recompilation (a new
        # shape, the backward compiled lazily): either way before the optimiser step, so the
        # update is redone eagerly and the run goes on without the compiler.
        from torch._inductor.exc import CppCompileError

        try:
            out = self._update(batch)
            if first:
                self.compile_seconds = out["train/step_seconds"]
        except (torch._dynamo.exc.TorchDynamoException, CppCompileError) as err:
            first_line = str(err).strip().splitlines()[0] if str(err).strip() else repr(err)
            log.warning("agent.compile: torch.compile failed, training eagerly: %s", first_line)
            self._set_compiled(False)
            self.compile_failed = True
            out = self._update(batch)
        return self._with_compile_seconds(out)

    def _with_compile_seconds(self, out: dict[str, float]) -> dict[str, float]:
        if self.compiled:
            out["train/compile_seconds"] = self.compile_seconds
        return out

    def _compile_due(self) -> bool:
        """Whether to switch to torch.compile now: once `compile_after` updates have run eagerly
        (agent.compile), so that short runs and tests never wait for the compiler."""
        return (
            bool(self.cfg.compile)
            and not self.compile_failed
            and (self.updates >= self.cfg.compile_after)
        )

    def _set_compiled(self, enabled: bool) -> None:
        """The RSSM loop bodies (and with agent.compile_mlps every MLP) compiled or eager.
        Compiled kernels are cached on disk (COMPILE_CACHE) for the next run of the same shapes."""
        import torch._dynamo  # here, not at the top: its import alone takes seconds

        os.environ.setdefault("TORCHINDUCTOR_CACHE_DIR", str(COMPILE_CACHE))
        limit = torch._dynamo.config.recompile_limit
        torch._dynamo.config.recompile_limit = max(limit, COMPILED_VARIANTS)
        self.wm.rssm.compile_steps(enabled)
        if self.cfg.compile_mlps:
            for module in self.modules.modules():
                if isinstance(module, MLP):
                    module.compile_training(enabled)
        self.compiled = enabled

    def _update(self, batch: Mapping[str, Any]) -> dict[str, float]:
        start = time.perf_counter()
        batch = self._to_device(batch)
        self.modules.train()
        with self.autocast(enabled=self.compute.world_model):
            wm_loss, metrics, (deter, stoch, feat) = self.wm.loss(batch)
        with self.autocast():
            ac_loss, ac_metrics, ret_stats = self.ac.loss(self.wm, deter, stoch, feat, batch)
        metrics.update(ac_metrics)
        loss = wm_loss + ac_loss
        # A non-finite input can hide behind a finite loss (twohot clips an infinite reward to
        # the outer bin), so the inputs are checked too; one read-back for all (a host sync on
        # GPU: the update has two, this and the optimiser's gradient check).
        checked = [loss.detach(), *(v for v in batch.values() if v.is_floating_point())]
        finite = torch.stack([torch.isfinite(v).all() for v in checked]).all()
        self.opt.zero_grad()
        applied = False
        if bool(finite):
            loss.backward()
            applied, opt_metrics = self.opt.step()
            metrics.update({f"opt/{k}": v for k, v in opt_metrics.items()})
        self.opt.zero_grad()
        if applied:
            self.ac.retnorm.commit(ret_stats)
            slow = self.cfg.slow_critic
            if self.updates % slow.every == 0:
                self.ac.critic.update_slow(slow.rate)
            self.update_actor_ema()
            self.updates += 1
        else:
            self.nonfinite_skips += 1
        metrics["loss/total"] = loss.detach()
        keys = list(metrics)
        values = torch.stack(  # one copy to the host for every metric
            [torch.as_tensor(metrics[k], dtype=torch.float32, device=self.device) for k in keys]
        )
        out = dict(zip(keys, values.detach().cpu().tolist(), strict=True))
        out["train/nonfinite_skips"] = float(self.nonfinite_skips)
        out["train/updates"] = float(self.updates)
        out["train/step_seconds"] = time.perf_counter() - start
        return out

    # ----- checkpoints -----
    def state_dict(self, with_optimizer: bool = True) -> dict:
        """Everything to continue training; `with_optimizer=False`: the weights alone (a policy
        to race, a third of the size)."""
        state = {
            "modules": self.modules.state_dict(),
            "updates": self.updates,
            "nonfinite_skips": self.nonfinite_skips,
        }
        if self.actor_ema is not None:
            state["actor_ema"] = self.actor_ema.state_dict()
        if with_optimizer:
            state["optimizer"] = self.opt.state_dict()
        if self.compute is not None:  # what auto chose and why, for a resumed run and the record
            state["compute"] = self.compute.state()
        return state

    def load_state_dict(self, state: Mapping) -> None:
        """A state without "optimizer" (weights only) leaves the optimiser fresh. Its compute
        choice is kept where this agent has yet to decide one (an `auto` setting) and the
        state's was decided for the same settings on the same machine (CPU model and class,
        torch threads); on another machine `auto` decides again. Explicit settings decide
        for themselves. An averaged actor absent from the state (a checkpoint trained
        without one) starts from the state's actor."""
        self.modules.load_state_dict(state["modules"])
        if self.actor_ema is not None:
            if "actor_ema" in state:
                self.actor_ema.load_state_dict(state["actor_ema"])
            else:
                self.actor_ema.load_state_dict(self.ac.actor.state_dict())
        self._adopt_compute(state.get("compute"))  # absent in checkpoints before auto
        if "optimizer" in state:
            self.opt.load_state_dict(state["optimizer"])
        self.updates = int(state["updates"])
        self.nonfinite_skips = int(state["nonfinite_skips"])

    def _adopt_compute(self, saved: Mapping | None) -> None:
        options = candidates(self.cfg.compute_dtype, self.cfg.compute_world_model)
        if saved is None or self.compute is not None or len(options) == 1:
            return
        kept = ComputeChoice.from_state(dict(saved))
        if kept.machine != machine_key(self.device):
            log.info(
                "compute dtype: the checkpoint's was chosen on %s; deciding again", kept.machine
            )
            return
        if kept.source == "config" or kept.candidate not in options:
            return  # decided under other settings (a resume may change them)
        if kept.source != "checkpoint":
            why = f"kept from the checkpoint, same machine; {kept.reason}"
            kept = ComputeChoice(**{**kept.state(), "source": "checkpoint", "reason": why})
        self.compute = kept
        log.info(self.compute.line())


def build_agent(
    cfg: Any,
    obs_space: gym.spaces.Dict,
    act_space: gym.spaces.Box,
    device: torch.device | str = "cpu",
) -> DreamerAgent:
    """DreamerV3's agent for a root config with `agent`, `model` and `encoder` nodes (the
    learner protocol's adapter, f1exp/dreamer/learner.py, adds its replay and schedule)."""
    return DreamerAgent(obs_space, act_space, cfg, device)


def param_summary(agent: DreamerAgent) -> str:
    """One line of parameter counts, for the trainer to print at start."""
    c = agent.param_counts()
    return (
        f"DreamerV3 parameters: world model {c['world_model']:,}, actor {c['actor']:,}, "
        f"critic {c['critic']:,}, total {sum(c.values()):,}"
    )

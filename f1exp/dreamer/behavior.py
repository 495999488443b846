"""Actor-critic learning in imagination (DreamerV3 sec. 3.2; reference agent.py `imag_loss`,
`repl_loss`, `lambda_return`).

- Imagination starts from every posterior state of the replayed batch (or its last `imag_last`
  steps) and rolls the prior `imag_length` steps with the actor.
- Lambda-returns bootstrap from the critic (the fast one, reference `slowtar: False`).
- The actor's advantage is (R - v) / max(1, S), S an EMA of the 5-95 percentile range of R,
  weighted by the cumulative continue probability, with the entropy bonus actent H[pi]; the
  baseline v always under stop-gradient (`backprop_advantage` says how the first release
  differs). Two estimators (agent.actor_grad):
  - backprop (the default): maximise the return itself, -(R - v) / max(1, S) - actent H[pi],
    its gradient through the frozen world model into the reparameterised actions (DreamerV1/V2,
    and DreamerV3's first release for continuous actions); the actor reads the imagined states
    under stop-gradient, actor(sg(s)), as that release (agent.actor_input_grad=false);
  - reinforce (the current reference for every action type): -(log pi(a) sg(adv) + actent H),
    imagination without any gradient.
- The critic (twohot) regresses R and is regularised towards a slow EMA copy's prediction; the
  replayed-value loss also regresses lambda-returns of the real sequences that bootstrap from
  the imagined returns of their states.
"""

from __future__ import annotations

import copy

import torch
import torch.nn.functional as F
from torch import nn

from .distributions import bounded_normal, normal_entropy, normal_logp
from .nets import frozen
from .world_model import Head


class Actor(Head):
    """feat -> bounded normal (mean, std) over the actions."""

    def __init__(
        self,
        feat: int,
        act_dim: int,
        units: int,
        layers: int,
        outscale: float,
        minstd: float,
        maxstd: float,
        norm: str,
        act: str,
        eps: float,
    ):
        super().__init__(feat, 2 * act_dim, units, layers, outscale, norm, act, eps)
        self.minstd, self.maxstd = minstd, maxstd

    def dist(self, feat: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return bounded_normal(self(feat), self.minstd, self.maxstd)


def lambda_return(
    reward: torch.Tensor,
    value: torch.Tensor,
    term: torch.Tensor,
    last: torch.Tensor,
    disc: float,
    lam: float,
) -> torch.Tensor:
    """TD(lambda) returns of (N, L) sequences, shape (N, L - 1):

        R_t = r_{t+1} + disc (1 - term_{t+1}) [(1 - l_{t+1}) v_{t+1} + l_{t+1} R_{t+1}],
        l_t = lam (1 - last_t),   R_{L-1} = v_{L-1}

    `term` cuts the return (no value after a terminal state); `last` stops the recursion at an
    episode's final step and bootstraps from its value instead (reference `lambda_return`).
    """
    live = (1.0 - term[:, 1:]) * disc
    cont = (1.0 - last[:, 1:]) * lam
    interm = reward[:, 1:] + live * (1.0 - cont) * value[:, 1:]
    ret = value[:, -1]
    rets = []
    for t in reversed(range(interm.shape[1])):
        ret = interm[:, t] + live[:, t] * cont[:, t] * ret
        rets.append(ret)
    return torch.stack(rets[::-1], 1)


class PercentileNormalizer(nn.Module):
    """S = EMA of the (perclo, perchi) percentiles' range, returned as max(limit, hi - lo).

    `candidate` computes the next statistics without storing them, so a training step whose loss
    turns out non-finite can skip `commit` and leave them untouched. No debiasing (reference
    retnorm `debias: False`), so the EMAs start at zero.
    """

    def __init__(self, rate: float, limit: float, perclo: float, perchi: float):
        super().__init__()
        self.rate, self.limit = rate, limit
        self.register_buffer("quantiles", torch.tensor([perclo / 100.0, perchi / 100.0]))
        self.register_buffer("stats", torch.zeros(2))  # EMA of (lo, hi)

    def candidate(self, x: torch.Tensor) -> torch.Tensor:
        q = torch.quantile(x.detach().flatten().float(), self.quantiles.to(x.device))
        return torch.lerp(self.stats, q, self.rate)

    def scale(self, stats: torch.Tensor | None = None) -> torch.Tensor:
        lo, hi = self.stats if stats is None else stats
        return (hi - lo).clamp_min(self.limit)

    def commit(self, stats: torch.Tensor) -> None:
        self.stats.copy_(stats)


class Critic(nn.Module):
    """Twohot value head plus its slow EMA copy."""

    def __init__(
        self,
        feat: int,
        bins: int,
        units: int,
        layers: int,
        outscale: float,
        norm: str,
        act: str,
        eps: float,
    ):
        super().__init__()
        self.net = Head(feat, bins, units, layers, outscale, norm, act, eps)
        self.slow = copy.deepcopy(self.net).requires_grad_(False)

    def forward(self, feat: torch.Tensor) -> torch.Tensor:
        return self.net(feat)

    @torch.no_grad()
    def update_slow(self, rate: float) -> None:
        torch._foreach_lerp_(list(self.slow.parameters()), list(self.net.parameters()), rate)


def backprop_advantage(ret: torch.Tensor, baseline: torch.Tensor, scale: torch.Tensor):
    """(R - sg(v)) / S: what the backprop actor maximises (agent.actor_grad=backprop).

    The baseline v(s_t) is taken under stop-gradient, so the actor's gradient is the
    differentiable return's alone and the baseline only shifts the loss's value. DreamerV3's
    first release differentiates its baseline too (`VFunction.score` on the differentiable
    trajectory), which adds -dv(s_t)/da for the actions that led to s_t: earlier actions are
    also pushed away from states the critic values highly, as if the return to come from there
    were a cost. The REINFORCE estimator (the current reference) has no such question: its
    advantage is a fixed weight."""
    return (ret - baseline.detach()) / scale


class ActorCritic(nn.Module):
    def __init__(self, feat: int, act_dim: int, agent, units: int):
        super().__init__()
        common = dict(norm=agent.norm, act=agent.act, eps=agent.norm_eps)
        a, c = agent.actor, agent.critic
        self.actor = Actor(feat, act_dim, units, a.layers, a.outscale, a.minstd, a.maxstd, **common)
        self.critic = Critic(feat, agent.twohot.bins, units, c.layers, c.outscale, **common)
        r = agent.retnorm
        self.retnorm = PercentileNormalizer(r.rate, r.limit, r.perclo, r.perchi)
        self.cfg = agent
        self.gamma = 1.0 - 1.0 / agent.horizon

    def imagine(self, wm, deter: torch.Tensor, stoch: torch.Tensor, grad: bool = False):
        """Imagined rollouts from (N, D), (N, S, C) starts with actions sampled from the actor:
        feat (H+1, N, F), actions (H, N, A: the actor's draws; the model steps on them clipped
        to [-1, 1] with agent.imag_action_clip) and the actor's (mean, std) (H, N, A) each,
        time-major; with `grad` the samples are reparameterised and the states differentiable
        in them (dynamics backpropagation)."""

        # The reference's first release reads the actor's input under stop-gradient
        # (`actor(sg(feat))`): the return's gradient reaches the actor only through the action
        # it chose at each step, not through its input into earlier steps' actions.
        sg_input = not self.cfg.actor_input_grad
        # agent.imag_action_clip: the world model is fed the action the env would execute (it
        # clips to [-1, 1]), never one beyond the bounds, where the replay has no data and the
        # model extrapolates (steering past the lock, speed past v_max). Beyond the bounds the
        # imagined return's gradient is then zero, as the env's response is flat there.
        clip = self.cfg.imag_action_clip
        dists, samples = [], []

        def policy(feat: torch.Tensor) -> torch.Tensor:
            mean, std = self.actor.dist(feat.detach() if sg_input else feat)
            dists.append((mean, std))
            sample = mean + std * torch.randn_like(mean)
            samples.append(sample)
            return sample.clamp(-1.0, 1.0) if clip else sample

        feat, _ = wm.rssm.imagine(deter, stoch, policy, self.cfg.imag_length, grad=grad)
        mean, std = (torch.stack(x) for x in zip(*dists, strict=True))
        # the samples themselves (REINFORCE's log-likelihood is of what the actor drew)
        return feat, torch.stack(samples), (mean, std)

    def loss(self, wm, deter: torch.Tensor, stoch: torch.Tensor, feat: torch.Tensor, batch):
        """Scaled actor + critic (+ replayed-value) loss, metrics and the new return statistics
        (commit them with `retnorm.commit` once the update is known to be finite)."""
        cfg, scales, twohot = self.cfg, self.cfg.loss_scales, wm.twohot
        B, T = deter.shape[:2]
        K = min(cfg.imag_last or T, T)
        starts = (
            deter[:, -K:].reshape(B * K, -1).detach(),
            stoch[:, -K:].reshape(B * K, *stoch.shape[2:]).detach(),
        )
        if cfg.actor_grad not in ("reinforce", "backprop"):
            raise ValueError(
                f"agent.actor_grad must be reinforce or backprop, got {cfg.actor_grad}"
            )
        backprop = cfg.actor_grad == "backprop"
        # Time-major from here: (H+1, N, ...) over the imagined states, (H, N, ...) over steps.
        # With backprop the world model and critic are frozen while the actor's loss flows
        # through them into the actions (DreamerV1/V2, and DreamerV3's first release for
        # continuous actions, `actor_grad_cont: backprop`); nothing else trains on that path.
        fixed = [*wm.parameters(), *self.critic.parameters()] if backprop else []
        with frozen(fixed):
            img_feat, actions, (mean, std) = self.imagine(wm, *starts, grad=backprop)
            with torch.set_grad_enabled(backprop and torch.is_grad_enabled()):
                # Rewards of the start states and the slow critic's value of the last state are
                # never used (lambda-returns read r_1..r_H; the regulariser covers states 0..H-1).
                # The reward head still reads all H+1 states: slicing its input instead would make
                # the backward write a zero gradient for the whole (H+1, N, F) feature tensor.
                rew = wm.reward_mean(img_feat)[1:]
                con = wm.continue_prob(img_feat)
                val_grad = twohot.mean(self.critic(img_feat)) if backprop else None
        img_feat_sg = img_feat.detach()
        con = con.detach()
        H = actions.shape[0]
        if not backprop or cfg.actor_input_grad:
            # The entropy (and REINFORCE's log-likelihood) must train the actor on the states as
            # fixed inputs: the imagination's own outputs carry no gradient (reinforce) or one
            # into earlier states (actor_input_grad). With backprop on sg(feat) they are exactly
            # these values with this gradient, so the actor is not run twice.
            mean, std = self.actor.dist(img_feat_sg[:-1])
        with torch.no_grad():
            slow = twohot.mean(self.critic.slow(img_feat_sg if cfg.slowtar else img_feat_sg[:-1]))
        val_logits = self.critic(img_feat_sg)
        val = twohot.mean(val_logits.detach())
        tarval = slow if cfg.slowtar else val
        disc = 1.0 if cfg.contdisc else self.gamma
        weight = torch.cumprod(disc * con, 0) / disc
        ret_g = lambda_return(  # batch-major (N, H), as the replayed-value loss needs it
            F.pad(rew, (0, 0, 1, 0)).t(),
            (val_grad if backprop else tarval).t(),
            1.0 - con.t(),
            torch.zeros_like(con.t()),
            disc,
            cfg.lam,
        )
        ret = ret_g.detach()
        ret_t = ret.t()
        stats = self.retnorm.candidate(ret)
        ent = normal_entropy(std)
        w = weight[:-1]
        if backprop:  # maximise the differentiable return itself, eq. (11) of DreamerV2
            adv = backprop_advantage(ret_g.t(), tarval[:-1], self.retnorm.scale(stats))
            policy_loss = (w * -(adv + cfg.actent * ent)).mean()
        else:  # REINFORCE with the advantage as a fixed weight
            adv = (ret_t - tarval[:-1]) / self.retnorm.scale(stats)
            logpi = normal_logp(actions.detach(), mean, std)
            policy_loss = (w * -(logpi * adv + cfg.actent * ent)).mean()
        value_loss = (
            w * twohot.loss(val_logits[:-1], ret_t, slow[:H], scales=(1.0, cfg.slowreg))
        ).mean()
        total = scales.policy * policy_loss + scales.value * value_loss
        metrics = {
            "loss/actor": policy_loss.detach(),
            "loss/critic": value_loss.detach(),
            "actor/entropy": ent.mean().detach(),
            "actor/std": std.mean().detach(),
            "return_scale": self.retnorm.scale(stats),
            "imag/return": ret.mean(),
            "imag/reward": rew.mean(),
            "imag/continue": con.mean(),
            "imag/value": val.mean(),
            "imag/adv_mag": adv.detach().abs().mean(),
            "imag/weight": weight.mean(),
        }
        if cfg.repval_loss:
            repval = self.replay_value_loss(twohot, feat[:, -K:], ret[:, 0].reshape(B, K), batch, K)
            total = total + scales.repval * repval
            metrics["loss/repval"] = repval.detach()
        return total, metrics, stats

    def replay_value_loss(self, twohot, feat: torch.Tensor, boot: torch.Tensor, batch, K: int):
        """Critic regression on lambda-returns of the last K replayed steps, bootstrapping from
        each state's imagined return; the final step of an episode (the step before is_first)
        carries no weight and cuts the recursion (reference `repl_loss`, is_last)."""
        cfg = self.cfg
        is_first = batch["is_first"].float()
        last = torch.cat([is_first[:, 1:], torch.zeros_like(is_first[:, :1])], 1)[:, -K:]
        term = batch["is_terminal"].float()[:, -K:]
        rew = batch["reward"][:, -K:]
        feat = feat if cfg.repval_grad else feat.detach()
        logits = self.critic(feat)
        with torch.no_grad():
            slow = twohot.mean(self.critic.slow(feat))
        ret = lambda_return(rew, boot.detach(), term, last, self.gamma, cfg.lam)
        weight = 1.0 - last[:, :-1]
        loss = twohot.loss(logits[:, :-1], ret, slow[:, :-1], scales=(1.0, cfg.slowreg))
        return (weight * loss).mean()

"""World model: encoder -> RSSM -> decoder, reward and continue heads (DreamerV3 eq. 4-5).

    L = sum_key rec_key + rew + con + 1.0 dyn + 0.1 rep  (loss_scales)
    dyn = max(free, KL(sg(post) || prior)),  rep = max(free, KL(post || sg(prior)))

Batch convention (reference: embodied driver + agent._apply_replay_context): step t holds
obs_t, reward_t (received on arriving at obs_t, 0 at is_first), is_first_t, is_terminal_t and
action_t, the action chosen AFTER observing obs_t. The RSSM step t therefore conditions on
action_{t-1}. Each sampled sequence starts from the zero state: step 0 is treated as is_first
(the reference instead restores a latent stored in replay, `replay_context`; we do not store one).
"""

from __future__ import annotations

from collections.abc import Mapping

import gymnasium as gym
import torch
from torch import nn

from .decoders import build_decoder
from .distributions import binary_nll, categorical_entropy, categorical_kl
from .encoders import build_encoder
from .nets import MLP, Linear
from .rssm import RSSM
from .settings import Settings
from .transforms import TwoHot


def kl_losses(post: torch.Tensor, prior: torch.Tensor, free_nats: float):
    """(dyn, rep, kl) of categorical latents (..., vars, classes), summed over the variables:
    dyn = max(free, KL(sg(post) || prior)) trains the prior, rep = max(free, KL(post || sg(prior)))
    the posterior; below `free` nats both are constant, so they pass no gradient (free bits)."""
    kl = categorical_kl(post.detach(), prior)
    dyn = kl.clamp_min(free_nats)
    rep = categorical_kl(post, prior.detach()).clamp_min(free_nats)
    return dyn, rep, kl.detach()


class Head(nn.Module):
    """MLP then one output layer (reference MLPHead)."""

    def __init__(
        self,
        inp: int,
        out: int,
        units: int,
        layers: int,
        outscale: float,
        norm: str,
        act: str,
        eps: float,
    ):
        super().__init__()
        self.mlp = MLP(inp, units, layers, norm, act, eps)
        self.out = Linear(self.mlp.out_dim, out, outscale=outscale)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.out(self.mlp(x))


class WorldModel(nn.Module):
    def __init__(
        self,
        obs_space: gym.spaces.Dict,
        act_dim: int,
        agent: Settings,
        model: Settings,
        encoder: Mapping,
    ):
        super().__init__()
        common = dict(norm=agent.norm, act=agent.act, eps=agent.norm_eps)
        self.encoder = build_encoder(encoder, obs_space, model.enc_units, **common)
        r = agent.rssm
        self.rssm = RSSM(
            self.encoder.out_dim,
            act_dim,
            model.deter,
            model.hidden,
            model.stoch,
            model.classes,
            model.blocks,
            r.unimix,
            imglayers=r.imglayers,
            obslayers=r.obslayers,
            dynlayers=r.dynlayers,
            batched_weight_grad=r.batched_weight_grad,
            **common,
        )
        feat = self.rssm.feat_dim
        self.decoder = build_decoder(
            encoder.get("decoder"),
            self.encoder,
            feat,
            obs_space,
            model.dec_units,
            agent.decoder.layers,
            outscale=agent.decoder.outscale,
            **common,
        )
        self.reward = Head(
            feat,
            agent.twohot.bins,
            model.units,
            agent.reward_head.layers,
            agent.reward_head.outscale,
            **common,
        )
        self.cont = Head(
            feat, 1, model.units, agent.continue_head.layers, agent.continue_head.outscale, **common
        )
        self.twohot = TwoHot(agent.twohot.bins, agent.twohot.limit)
        self.free_nats = r.free_nats
        self.scales = agent.loss_scales
        self.reward_grad = agent.reward_grad
        # Continue target: 1 - terminal, times gamma when the discount lives in the head.
        self.con_scale = (1.0 - 1.0 / agent.horizon) if agent.contdisc else 1.0

    def encode(self, obs: Mapping[str, torch.Tensor]) -> torch.Tensor:
        """Tokens for (B, T, ...) observations, encoded for all steps in one batch."""
        B, T = next(iter(obs.values())).shape[:2]
        flat = {k: obs[k].reshape(B * T, -1) for k in self.encoder.keys}
        return self.encoder(flat).view(B, T, -1)

    def observe(self, batch: Mapping[str, torch.Tensor]):
        """Posterior states of a (B, T) batch: deter, stoch, post, prior (see RSSM.observe)."""
        action = batch["action"]
        prev_action = torch.cat([torch.zeros_like(action[:, :1]), action[:, :-1]], 1)
        is_first = batch["is_first"].clone()
        is_first[:, 0] = True
        return self.rssm.observe(self.encode(batch), prev_action, is_first)

    def reward_mean(self, feat: torch.Tensor) -> torch.Tensor:
        return self.twohot.mean(self.reward(feat))

    def continue_prob(self, feat: torch.Tensor) -> torch.Tensor:
        return torch.sigmoid(self.cont(feat).squeeze(-1))

    def loss(self, batch: Mapping[str, torch.Tensor]):
        """Returns (scaled total loss, metrics, posterior (deter, stoch, feat) of every step)."""
        deter, stoch, post, prior = self.observe(batch)
        feat = self.rssm.feat(deter, stoch)
        losses = self.decoder.loss(self.decoder(feat), batch)
        rec = sum(losses.values())
        rew_in = feat if self.reward_grad else feat.detach()
        rew = self.twohot.loss(self.reward(rew_in), batch["reward"])
        con_target = (1.0 - batch["is_terminal"].float()) * self.con_scale
        con = binary_nll(self.cont(feat).squeeze(-1), con_target)
        dyn, rep, kl = kl_losses(post, prior, self.free_nats)
        s = self.scales
        total = (
            s.rec * rec.mean()
            + s.rew * rew.mean()
            + s.con * con.mean()
            + s.dyn * dyn.mean()
            + s.rep * rep.mean()
        )
        metrics = {
            "loss/world_model": total.detach(),
            "loss/decoder": rec.mean().detach(),
            "loss/reward": rew.mean().detach(),
            "loss/continue": con.mean().detach(),
            "loss/dyn": dyn.mean().detach(),
            "loss/rep": rep.mean().detach(),
            "world_model/kl": kl.mean(),
            "world_model/prior_entropy": categorical_entropy(prior.detach()).mean(),
            "world_model/post_entropy": categorical_entropy(post.detach()).mean(),
        }
        for key, value in losses.items():
            metrics[f"loss/decoder_{key}"] = value.mean().detach()
        return total, metrics, (deter, stoch, feat)

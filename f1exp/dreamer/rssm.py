"""Recurrent state-space model (DreamerV3 sec. 3; reference code dreamerv3/rssm.py).

State: deterministic `deter` (a block-diagonal GRU) and stochastic `stoch`, `stoch` categorical
variables of `classes` each (one-hot, straight-through gradients, 1 % unimix).

    core:       deter_t = GRU(deter_{t-1}, stoch_{t-1}, action_{t-1})
    posterior:  q(stoch_t | deter_t, tokens_t)        (observe; reads the encoder's tokens)
    prior:      p(stoch_t | deter_t)                  (imagine; never reads observations)

Speed: the sequential loop only holds what must be sequential. Every term that depends on known
inputs alone (the action embedding, the token half of the posterior's first layer) is computed
for all T steps before the loop, the prior of all observed steps after it, and the block kernels
run as one batched matmul. While gradients are taken, the loop's weights get their gradient in
one pass over all T steps after the backward (agent.rssm.batched_weight_grad, loop_grad.py), not
once per step; under autocast (agent.compute_world_model) the loop runs on the weights cast
once to the compute dtype, not at every step. Where is_first is set, deter, stoch and the previous
action are reset to zero before the step (reference `_observe`), so the initial state is all
zeros.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Callable

import torch
from torch import nn

from .distributions import mode_onehot, sample_onehot, unimix_probs
from .loop_grad import LoopWeightGrad
from .nets import BlockLinear, Linear, activation_dtype, make_act, make_norm, tanh

# Reference rssm.py `_core`: update gate = sigmoid(u - 1), biasing the GRU to keep its state.
GRU_UPDATE_BIAS = -1.0


class Layer(nn.Module):
    """Linear -> Norm -> act. `addend`, if given, replaces the bias: it holds the precomputed
    contribution of the layer's other inputs (and their bias), so x (N, inp) needs one addmm."""

    def __init__(
        self,
        inp: int,
        out: int,
        norm: str,
        act: str,
        eps: float,
        fan_in: int | None = None,
        bias: bool = True,
    ):
        super().__init__()
        self.linear = Linear(inp, out, fan_in=fan_in, bias=bias)
        self.norm = make_norm(norm, out, eps)
        self.act = make_act(act)

    def forward(self, x: torch.Tensor, addend: torch.Tensor | None = None) -> torch.Tensor:
        y = self.linear(x) if addend is None else torch.addmm(addend, x, self.linear.weight.t())
        return self.act(self.norm(y))


class RSSM(nn.Module):
    def __init__(
        self,
        token_dim: int,
        act_dim: int,
        deter: int,
        hidden: int,
        stoch: int,
        classes: int,
        blocks: int,
        unimix: float,
        norm: str,
        act: str,
        eps: float,
        imglayers: int,
        obslayers: int,
        dynlayers: int,
        batched_weight_grad: bool = False,
    ):
        super().__init__()
        if deter % blocks:
            raise ValueError(f"model.deter={deter} must be divisible by model.blocks={blocks}")
        for key, n in (
            ("imglayers", imglayers),
            ("obslayers", obslayers),
            ("dynlayers", dynlayers),
        ):
            if n < 1:
                raise ValueError(f"agent.rssm.{key} must be >= 1, got {n}")
        self.deter, self.hidden, self.stoch, self.classes = deter, hidden, stoch, classes
        self.blocks, self.unimix, self.act_dim = blocks, unimix, act_dim
        self.flat_stoch = stoch * classes
        self.feat_dim = deter + self.flat_stoch
        layer = dict(norm=norm, act=act, eps=eps)
        # Core inputs: one Linear-Norm-act per input (reference dynin0/1/2).
        self.in_deter = Layer(deter, hidden, **layer)
        self.in_stoch = Layer(self.flat_stoch, hidden, **layer)
        self.in_action = Layer(act_dim, hidden, **layer)
        # First hidden layer: per block [deter_g, x] -> deter/g. Its x part is shared by all
        # blocks, i.e. one dense map; fan-in counted as the reference's block kernel.
        fan = blocks * (deter // blocks + 3 * hidden)
        self.hid_block = BlockLinear(deter, deter, blocks, fan_in=fan)
        self.hid_shared = Linear(3 * hidden, deter, fan_in=fan, bias=False)
        self.hid_norm = make_norm(norm, deter, eps)
        self.hid_act = make_act(act)
        self.more_hid = nn.ModuleList(
            nn.ModuleDict(
                dict(lin=BlockLinear(deter, deter, blocks), norm=make_norm(norm, deter, eps))
            )
            for _ in range(dynlayers - 1)
        )
        self.gru = BlockLinear(deter, 3 * deter, blocks)
        # Posterior: [deter, tokens] -> hidden; split so the token half runs outside the loop.
        self.post_deter = Layer(deter, hidden, fan_in=deter + token_dim, bias=False, **layer)
        self.post_tokens = Linear(token_dim, hidden, fan_in=deter + token_dim)
        self.post_more = nn.ModuleList(Layer(hidden, hidden, **layer) for _ in range(obslayers - 1))
        self.post_logit = Linear(hidden, self.flat_stoch)
        self.prior_layers = nn.Sequential(
            *[Layer(deter if i == 0 else hidden, hidden, **layer) for i in range(imglayers)]
        )
        self.prior_logit = Linear(hidden, self.flat_stoch)
        self.batched_weight_grad = batched_weight_grad
        self.compile_steps(False)

    def compile_steps(self, enabled: bool) -> None:
        """torch.compile the two loop bodies (filter step with its backward, prior step), with
        fixed shapes: the update's batch never changes. The agent switches this on after
        agent.compile_after eager updates (agent.compile); measured in
        experiments/results/bench_peers.txt."""
        self._filter_step = (
            torch.compile(self.filter_step, dynamic=False) if enabled else self.filter_step
        )
        self._filter_step_with = (
            torch.compile(self.filter_step_with, dynamic=False)
            if enabled
            else self.filter_step_with
        )
        self._img_step = torch.compile(self.img_step, dynamic=False) if enabled else self.img_step

    # ----- state helpers -----
    def initial(self, batch: int, device: torch.device | str) -> tuple[torch.Tensor, torch.Tensor]:
        return (
            torch.zeros(batch, self.deter, device=device),
            torch.zeros(batch, self.stoch, self.classes, device=device),
        )

    @staticmethod
    def feat(deter: torch.Tensor, stoch: torch.Tensor) -> torch.Tensor:
        """Model state fed to every head: [deter, flattened stoch] (reference feat2tensor)."""
        return torch.cat([deter, stoch.flatten(-2).to(deter.dtype)], -1)

    def embed_action(self, action: torch.Tensor) -> torch.Tensor:
        # Reference: action / max(1, |action|) with the divisor under stop-gradient.
        return self.in_action(action / action.detach().abs().clamp_min(1.0))

    # ----- the sequential pieces -----
    def core(self, deter: torch.Tensor, stoch: torch.Tensor, act_emb: torch.Tensor) -> torch.Tensor:
        """One GRU step on (N, deter), (N, stoch, classes) and the action embedding (N, hidden).

        The block products stay block-major (g, N, k): the first layer adds them to the shared
        part through a transposed view, and the gates run block-major until the final lerp
        writes the new state in the flat layout, so no output is copied just to move it.
        """
        g, k = self.blocks, self.deter // self.blocks
        x = torch.cat([self.in_deter(deter), self.in_stoch(stoch.flatten(-2)), act_emb], -1)
        shared = torch.addmm(self.hid_block.bias, x, self.hid_shared.weight.t())
        h = shared.view(-1, g, k) + self.hid_block.grouped(deter).transpose(0, 1)
        h = self.hid_act(self.hid_norm(h.view(-1, self.deter)))
        for layer in self.more_hid:
            h = self.hid_act(layer["norm"](layer["lin"](h)))
        # Per block [reset, candidate, update] (reference flat2group + split).
        gates = self.gru.grouped(h).view(g, -1, 3, k)
        bias = self.gru.grouped_bias().view(g, 1, 3, k).to(gates.dtype)
        reset = torch.sigmoid(gates[:, :, 0] + bias[:, :, 0])
        cand = tanh(reset * (gates[:, :, 1] + bias[:, :, 1]))
        update = torch.sigmoid(gates[:, :, 2] + (bias[:, :, 2] + GRU_UPDATE_BIAS))
        deter = deter.view(-1, g, k)
        new = torch.lerp(
            deter, cand.transpose(0, 1).to(deter.dtype), update.transpose(0, 1).to(deter.dtype)
        )
        return new.reshape(-1, self.deter)

    def posterior_probs(self, deter: torch.Tensor, token_part: torch.Tensor) -> torch.Tensor:
        x = self.post_deter(deter, token_part)
        for layer in self.post_more:
            x = layer(x)
        logits = self.post_logit(x).view(*deter.shape[:-1], self.stoch, self.classes)
        return unimix_probs(logits, self.unimix)

    def prior_probs(self, deter: torch.Tensor) -> torch.Tensor:
        logits = self.prior_logit(self.prior_layers(deter))
        return unimix_probs(logits.view(*deter.shape[:-1], self.stoch, self.classes), self.unimix)

    # ----- sequences -----
    def observe(
        self,
        tokens: torch.Tensor,
        prev_action: torch.Tensor,
        is_first: torch.Tensor,
        state: tuple[torch.Tensor, torch.Tensor] | None = None,
        sample: bool = True,
    ):
        """Filter a sequence: tokens (B, T, E), prev_action (B, T, A) = the action taken before
        step t, is_first (B, T) bool. Returns deter (B, T, D), stoch (B, T, S, C) (one-hot with
        straight-through gradient), posterior probs and prior probs (B, T, S, C)."""
        B, T = is_first.shape
        if state is None:
            state = self.initial(B, tokens.device)
        dtype = activation_dtype(tokens.device.type)
        deter, stoch = (x.to(dtype) for x in state)
        keep = (~is_first).to(dtype).unsqueeze(-1)  # (B, T, 1)
        # Steps where some sequence resets (known up front, so the others skip the masking).
        resets = is_first.any(0).tolist()
        act_emb = self.embed_action(prev_action * keep)
        token_part = self.post_tokens(tokens)
        uniform = torch.rand(B, T, self.stoch, device=tokens.device)
        lwg = self._loop_weight_grad() if sample else None
        if lwg is not None:
            deter = lwg.start(deter)  # before freezing: its node takes the weights' gradient
        deters, stochs, posts = [], [], []
        with lwg.frozen() if lwg is not None else contextlib.nullcontext():
            step = self._filter_step
            if sample and dtype != torch.float32:
                # Under autocast every step would cast every weight again (inside a compiled
                # step too); cast them once here. Frozen (lwg), the copies carry no gradient.
                low = {n: p.to(dtype) for n, p in self.named_parameters()}
                step = functools.partial(self._filter_step_with, low)
            for t in range(T):
                if resets[t]:
                    deter, stoch = deter * keep[:, t], stoch * keep[:, t, None]
                if sample:
                    inputs = (deter, stoch, act_emb[:, t], token_part[:, t], uniform[:, t])
                    if lwg is not None:
                        lwg.record(t, inputs)
                    deter, stoch, post = step(*inputs)
                    if lwg is not None:
                        deter, stoch, post = lwg.tap(t, (deter, stoch, post))
                else:
                    deter = self.core(deter, stoch, act_emb[:, t])
                    post = self.posterior_probs(deter, token_part[:, t])
                    stoch = mode_onehot(post).to(dtype)
                deters.append(deter)
                stochs.append(stoch)
                posts.append(post)
        deter = torch.stack(deters, 1)
        prior = self.prior_probs(deter)
        return deter, torch.stack(stochs, 1), torch.stack(posts, 1), prior

    def _loop_weight_grad(self) -> LoopWeightGrad | None:
        """With batched_weight_grad, while gradients are taken: the filter's weights get their
        gradient in one pass over all steps (f1exp/dreamer/loop_grad.py) instead of per step."""
        if not (self.batched_weight_grad and torch.is_grad_enabled()):
            return None
        lwg = LoopWeightGrad(self._filter_step, list(self.parameters()))
        return lwg if lwg.weights else None

    def filter_step(
        self,
        deter: torch.Tensor,
        stoch: torch.Tensor,
        act_emb: torch.Tensor,
        token_part: torch.Tensor,
        uniform: torch.Tensor,
    ):
        """The body of `observe`: core, posterior, sample (what `compile` compiles)."""
        deter = self.core(deter, stoch, act_emb)
        post = self.posterior_probs(deter, token_part)
        return deter, sample_onehot(post, uniform).to(deter.dtype), post

    forward = filter_step  # one filter step: what functional_call runs in `filter_step_with`

    def filter_step_with(self, params: dict[str, torch.Tensor], *inputs: torch.Tensor):
        """`filter_step` with the given tensors in place of the parameters of the same names."""
        return torch.func.functional_call(self, params, inputs)

    def obs_core(
        self,
        deter: torch.Tensor,
        stoch: torch.Tensor,
        prev_action: torch.Tensor,
        is_first: torch.Tensor,
    ) -> torch.Tensor:
        """The recurrent half of obs_step, h_t = f(h_t-1, z_t-1, a_t-1) (paper eq. 1, sequence
        model): it needs no observation, so a real-time caller can run it before x_t comes."""
        dtype = activation_dtype(deter.device.type)
        keep = (~is_first).to(dtype).unsqueeze(-1)
        return self.core(
            deter.to(dtype) * keep,
            stoch.to(dtype) * keep.unsqueeze(-1),
            self.embed_action(prev_action * keep),
        )

    def obs_posterior(
        self,
        deter: torch.Tensor,
        tokens: torch.Tensor,
        sample: bool = True,
        uniform: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """The observation half: z_t ~ q(z_t | h_t, x_t) (paper eq. 1, encoder), one-hot; the
        sample from `uniform` (B, stoch) when given (a seeded caller), else from torch's RNG;
        sample=False: the most likely class of each variable."""
        post = self.posterior_probs(deter, self.post_tokens(tokens))
        return (sample_onehot(post, uniform) if sample else mode_onehot(post)).to(deter.dtype)

    def img_step(self, deter: torch.Tensor, stoch: torch.Tensor, action: torch.Tensor):
        """One prior step: no observation is read (what `compile` compiles)."""
        deter = self.core(deter, stoch, self.embed_action(action))
        return deter, sample_onehot(self.prior_probs(deter)).to(deter.dtype)

    def imagine(
        self,
        deter: torch.Tensor,
        stoch: torch.Tensor,
        policy: Callable[[torch.Tensor], torch.Tensor],
        horizon: int,
        grad: bool = False,
    ):
        """Roll the prior `horizon` steps from (N, D), (N, S, C) with actions = policy(feat).

        Returns feat (H+1, N, D + S*C), the start state first, and actions (H, N, A), time-major
        so that every time slice is contiguous and heads fold it into one matmul. Only the prior
        is used, so imagination cannot read observations. Without `grad` nothing carries
        gradient (reference: the imagined trajectory is stop-gradient; the actor is re-evaluated
        on it); with `grad` the states are differentiable in the actions, for the actor's
        dynamics-backpropagation gradient (agent.actor_grad=backprop).
        """
        with torch.set_grad_enabled(grad and torch.is_grad_enabled()):
            N, D = deter.shape
            dtype = activation_dtype(deter.device.type)
            deter, stoch = deter.to(dtype), stoch.to(dtype)
            feats = [torch.cat([deter, stoch.flatten(1)], -1)]
            actions = []
            for _ in range(horizon):
                action = policy(feats[-1])
                deter, stoch = self._img_step(deter, stoch, action)
                feats.append(torch.cat([deter, stoch.flatten(1)], -1))
                actions.append(action)
            return torch.stack(feats), torch.stack(actions)

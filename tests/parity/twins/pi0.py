"""pi0's Gemma backbone and action expert in plain torch, written the openpi way: ONE joint forward
over [prefix ++ suffix] in which every token uses its own stream's weights (backbone for the
prefix, expert for the suffix), the Q/K/V of both streams are concatenated on the sequence axis and
attended jointly under the full pi0 mask, and nothing is cached (every flow step reruns the
prefix). No SDK code; importable by tests/parity/pi0/make_fixtures.py and bench/reference.

State-dict names: `Gemma` is lerobot/HF's `layers.N.{input_layernorm, self_attn.{q,k,v,o}_proj,
post_attention_layernorm, mlp.{gate,up,down}_proj}` + `norm`; `Expert` adds `state_proj`,
`action_in_proj`, `action_time_mlp_in`, `action_time_mlp_out`, `action_out_proj`.
"""
import math

import torch
import torch.nn.functional as F
from torch import nn


class RMSNorm(nn.Module):
    """x * rsqrt(mean(x^2) + eps) * (1 + w), in float32; the checkpoint stores w."""

    def __init__(self, dim, eps=1e-6):
        super().__init__()
        self.eps = eps
        self.weight = nn.Parameter(torch.zeros(dim))

    def forward(self, x):
        xf = x.float()
        out = xf * torch.rsqrt(xf.pow(2).mean(-1, keepdim=True) + self.eps)
        return (out * (1.0 + self.weight.float())).to(x.dtype)


class Attention(nn.Module):
    def __init__(self, width, heads, kv_heads, head_dim):
        super().__init__()
        self.q_proj = nn.Linear(width, heads * head_dim, bias=False)
        self.k_proj = nn.Linear(width, kv_heads * head_dim, bias=False)
        self.v_proj = nn.Linear(width, kv_heads * head_dim, bias=False)
        self.o_proj = nn.Linear(heads * head_dim, width, bias=False)


class MLP(nn.Module):
    def __init__(self, width, mlp_dim):
        super().__init__()
        self.gate_proj = nn.Linear(width, mlp_dim, bias=False)
        self.up_proj = nn.Linear(width, mlp_dim, bias=False)
        self.down_proj = nn.Linear(mlp_dim, width, bias=False)

    def forward(self, x):
        return self.down_proj(F.gelu(self.gate_proj(x), approximate="tanh") * self.up_proj(x))


class Layer(nn.Module):
    def __init__(self, width, mlp_dim, heads, kv_heads, head_dim, eps):
        super().__init__()
        self.input_layernorm = RMSNorm(width, eps)
        self.self_attn = Attention(width, heads, kv_heads, head_dim)
        self.post_attention_layernorm = RMSNorm(width, eps)
        self.mlp = MLP(width, mlp_dim)


class Gemma(nn.Module):
    def __init__(self, width, depth, mlp_dim, heads, kv_heads, head_dim, eps=1e-6):
        super().__init__()
        self.width, self.heads, self.kv_heads, self.head_dim = width, heads, kv_heads, head_dim
        self.layers = nn.ModuleList([Layer(width, mlp_dim, heads, kv_heads, head_dim, eps) for _ in range(depth)])
        self.norm = RMSNorm(width, eps)


class Expert(Gemma):
    def __init__(self, width, depth, mlp_dim, heads, kv_heads, head_dim, horizon, action_dim, state_dim,
                 eps=1e-6, min_period=4e-3, max_period=4.0):
        super().__init__(width, depth, mlp_dim, heads, kv_heads, head_dim, eps)
        self.horizon, self.min_period, self.max_period = horizon, min_period, max_period
        self.state_proj = nn.Linear(state_dim, width)
        self.action_in_proj = nn.Linear(action_dim, width)
        self.action_time_mlp_in = nn.Linear(2 * width, width)
        self.action_time_mlp_out = nn.Linear(width, width)
        self.action_out_proj = nn.Linear(width, action_dim)


def apply_rope(x, positions, max_wavelength=10000.0):
    """x [B,N,H,D], positions [B,N]: half-split rotation (openpi `_apply_rope`)."""
    d = x.shape[-1]
    freq_exponents = (2.0 / d) * torch.arange(d // 2, dtype=torch.float32)
    timescale = max_wavelength ** freq_exponents
    radians = positions[..., None].float() / timescale[None, None, :]
    radians = radians[..., None, :]
    sin, cos = torch.sin(radians), torch.cos(radians)
    x1, x2 = torch.split(x.float(), d // 2, dim=-1)
    return torch.cat([x1 * cos - x2 * sin, x2 * cos + x1 * sin], dim=-1).to(x.dtype)


def make_attn_mask(valid, ar):
    """openpi `make_attn_mask`: valid [B,N] bool, ar [N] -> [B,N,N]."""
    cum = torch.cumsum(ar.long(), 0)
    visible = cum[None, :] <= cum[:, None]
    return visible[None] & valid[:, None, :] & valid[:, :, None]


def posemb_sincos(t, dim, min_period, max_period):
    """[B] -> [B,dim]: period = min * (max/min)^linspace(0,1,dim/2), [sin(2 pi t/p), cos(2 pi t/p)]."""
    fraction = torch.linspace(0.0, 1.0, dim // 2, dtype=torch.float64)
    period = min_period * (max_period / min_period) ** fraction
    arg = t.double()[:, None] * (1.0 / period * 2 * math.pi)[None, :]
    return torch.cat([torch.sin(arg), torch.cos(arg)], dim=1).float()


class Pi0(nn.Module):
    def __init__(self, backbone: Gemma, expert: Expert, rope_max_wavelength=10000.0):
        super().__init__()
        self.backbone, self.expert = backbone, expert
        self.rope_max_wavelength = rope_max_wavelength

    def joint_forward(self, prefix_x, prefix_valid, prefix_ar, suffix_x, suffix_valid, suffix_ar):
        """Returns (prefix_out, suffix_out, [(k, v) of the prefix per layer, [B,Hkv,Np,hd]])."""
        streams = [self.backbone, self.expert]
        xs = [prefix_x, suffix_x]
        n_prefix = prefix_x.shape[1]
        valid = torch.cat([prefix_valid, suffix_valid], 1)
        mask = make_attn_mask(valid, torch.cat([prefix_ar, suffix_ar], 0))
        positions = torch.cumsum(valid.long(), 1) - 1
        g = self.backbone
        heads, kv_heads, hd = g.heads, g.kv_heads, g.head_dim
        kv_cache = []
        for l in range(len(g.layers)):
            qs, ks, vs = [], [], []
            for gemma, x in zip(streams, xs):
                layer = gemma.layers[l]
                h = layer.input_layernorm(x)
                b, n, _ = h.shape
                qs.append(layer.self_attn.q_proj(h).view(b, n, heads, hd))
                ks.append(layer.self_attn.k_proj(h).view(b, n, kv_heads, hd))
                vs.append(layer.self_attn.v_proj(h).view(b, n, kv_heads, hd))
            q = apply_rope(torch.cat(qs, 1), positions, self.rope_max_wavelength) * hd ** -0.5
            k = apply_rope(torch.cat(ks, 1), positions, self.rope_max_wavelength)
            v = torch.cat(vs, 1)
            kv_cache.append((k[:, :n_prefix].transpose(1, 2), v[:, :n_prefix].transpose(1, 2)))
            k = k.repeat_interleave(heads // kv_heads, dim=2)
            v = v.repeat_interleave(heads // kv_heads, dim=2)
            logits = torch.einsum("bqhd,bkhd->bhqk", q, k).float()
            logits = torch.where(mask[:, None], logits, torch.tensor(-2.3819763e38))
            probs = torch.softmax(logits, dim=-1)
            enc = torch.einsum("bhqk,bkhd->bqhd", probs, v)
            enc = enc.reshape(enc.shape[0], enc.shape[1], heads * hd)
            out, start = [], 0
            for gemma, x in zip(streams, xs):
                layer = gemma.layers[l]
                n = x.shape[1]
                x = x + layer.self_attn.o_proj(enc[:, start:start + n])
                x = x + layer.mlp(layer.post_attention_layernorm(x))
                out.append(x)
                start += n
            xs = out
        return self.backbone.norm(xs[0]), self.expert.norm(xs[1]), kv_cache

    def embed_suffix(self, state, x_t, t):
        e = self.expert
        time = posemb_sincos(t, e.width, e.min_period, e.max_period)
        actions = e.action_in_proj(x_t)
        mixed = torch.cat([actions, time[:, None, :].expand_as(actions)], dim=2)
        mixed = e.action_time_mlp_out(F.silu(e.action_time_mlp_in(mixed)))
        tokens = torch.cat([e.state_proj(state)[:, None, :], mixed], dim=1)
        valid = torch.ones(tokens.shape[:2], dtype=torch.bool)
        ar = torch.tensor([1, 1] + [0] * (e.horizon - 1))
        return tokens, valid, ar

    def velocity(self, prefix, state, x_t, t):
        """prefix = (x, valid, ar); x_t [B,H,A], t [B] -> v [B,H,A]."""
        suffix = self.embed_suffix(state, x_t, t)
        _, suffix_out, _ = self.joint_forward(*prefix, *suffix)
        return self.expert.action_out_proj(suffix_out[:, -self.expert.horizon:])

    def sample(self, prefix, state, noise, steps=10):
        """Euler from x = noise at t = 1 to t = 0, dt = -1/steps, no cache (prefix rerun each step)."""
        dt = -1.0 / steps
        x, t = noise, 1.0
        for _ in range(steps):
            x = x + dt * self.velocity(prefix, state, x, torch.full((x.shape[0],), t))
            t += dt
        return x

    def loss(self, prefix, state, actions, noise, time):
        tt = time[:, None, None]
        x_t = tt * noise + (1 - tt) * actions
        u = noise - actions
        return (self.velocity(prefix, state, x_t, time) - u).pow(2).mean()

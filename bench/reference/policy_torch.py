"""PyTorch twin of the tiny-scale `omnivtla` policy's act(), on the checkpoint bench_policy saves.

    /usr/bin/python3 bench/reference/policy_torch.py CKPT_DIR [--threads N] [--runs N] [--warmup N]

CKPT_DIR is $VTLA_BENCH_CKPT of bench/bench_policy: config.yaml (the resolved config),
weights.safetensors (encoders.N. / fusion. / action_head.), assets/ (the tokenizer),
example_obs.safetensors (raw observation, prepared/tactile/* and prepared/state, the prompt in the
metadata) and example_actions.safetensors (the C++ chunk for that observation, seed-0 noise).

The model is built from config.yaml in plain torch from the parity twins (tests/parity/twins/vit.py
for encoder.vit / encoder.dual, pi0.py for the backbone and the action expert) plus the text
embedding here (openpi's prompt cleaning, BOS, "\\n", 0-padding, x sqrt(width)). act() is written
out with a KV cache: the encoders and one prefix pass, then `steps` Euler steps of the action
expert over the suffix attending to the cached prefix keys/values; `act_nocache` reruns the whole
joint [prefix ++ suffix] forward at every step (pi0.py's Pi0.sample), the encoders still once.

Noise: the C++ flow head draws torch::randn([B,H,A], CPU generator seeded ActOptions.seed = 0,
float32); torch.randn with a torch.Generator seeded 0 gives the same numbers, drawn here the same way.
Not timed: the tactile rendering (the C++ act renders taxels into tactile images; the twin takes
those images from prepared/tactile/*), the state normalisation (prepared/state) and the end-effector
decode of the chunk. Timed: image conversion, tokenization + embedding, the ViTs, prefix, 10 steps.

Prints the max abs error against example_actions, then the medians of wall time (`py_act_ms=`,
`py_act_nocache_ms=`) and of process CPU time (`py_act_cpu_ms=`, `py_act_nocache_cpu_ms=`).
"""
import argparse
import json
import math
import os
import statistics
import struct
import sys
import time

import torch
import torch.nn.functional as F
import yaml
from torch import nn

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "parity", "twins"))
import pi0  # noqa: E402
import st_io  # noqa: E402
import vit  # noqa: E402


def metadata(path):
    with open(path, "rb") as f:
        n = struct.unpack("<Q", f.read(8))[0]
        return json.loads(f.read(n)).get("__metadata__", {})


# --- encoders -----------------------------------------------------------------------------------

class VitEncoder(nn.Module):
    """encoder.vit: one ViT over every key in `inputs` (stacked on the batch), tokens side by side."""

    def __init__(self, b):
        super().__init__()
        self.inputs = list(b["inputs"])
        self.image_size = int(b.get("image_size", 224))
        flavour = b.get("flavour", "clip")
        overrides = {k: b[k] for k in ("pre_norm", "class_token", "patch_bias") if b.get(k) is not None}
        if b.get("layer_norm_eps") is not None:
            overrides["eps"] = float(b["layer_norm_eps"])
        if b.get("projection_bias") is not None:
            overrides["proj_bias"] = bool(b["projection_bias"])
        if b.get("activation") is not None:
            overrides["activation"] = b["activation"]
        sensors = list(b.get("sensors", ["paxini_gripper", "paxini_hand"]))
        sensor = b.get("sensor", "universal")
        self.sensor_row = 0 if sensor == "universal" else 1 + sensors.index(sensor)
        width = int(b.get("width", 768))
        self.vit = vit.ViT(flavour, self.image_size, int(b.get("patch_size", 14)), width, int(b.get("depth", 12)),
                           int(b.get("heads", 12)), int(b.get("mlp_dim", 0)) or 4 * width, b.get("pooling", "tokens"),
                           int(b.get("projection", 0)), int(b.get("tokens_per_sensor", 5)), len(sensors), **overrides)
        self.width = int(b.get("projection", 0)) or width

    def load(self, tensors):
        self.vit.load_state_dict(tensors, strict=True)

    def forward(self, obs, prompt):
        imgs = []
        for k in self.inputs:
            x = obs[k]
            imgs.append(x.permute(0, 3, 1, 2).float() / 255.0 * 2.0 - 1.0 if x.dtype == torch.uint8 else x.float())
        B, n = imgs[0].shape[0], len(imgs)
        out = self.vit(torch.cat(imgs, 0), self.sensor_row)  # [n*B,T,W]
        T = out.shape[1]
        x = out.reshape(n, B, T, -1).permute(1, 0, 2, 3).reshape(B, n * T, -1)
        return x, torch.ones(B, n * T, dtype=torch.bool), torch.zeros(n * T, dtype=torch.long)


class TextEncoder(nn.Module):
    """encoder.text: pi0 prompt tokens (clean, BOS, text, "\\n", pad 0 + mask), embeddings x sqrt(width)."""

    def __init__(self, b, ckpt):
        super().__init__()
        import sentencepiece
        self.sp = sentencepiece.SentencePieceProcessor(model_file=os.path.join(ckpt, b["tokenizer"]))
        self.width, self.max_length = int(b.get("width", 64)), int(b.get("max_length", 48))
        self.embed_tokens = nn.Embedding(int(b.get("vocab_size", 512)), self.width)

    def load(self, tensors):
        self.load_state_dict(tensors, strict=True)

    def tokens(self, prompt):
        clean = prompt.strip(" \t\n\r\v\f").replace("_", " ").replace("\n", " ")
        ids = ([self.sp.bos_id()] + self.sp.encode(clean) + self.sp.encode("\n"))[:self.max_length]
        n = len(ids)
        return ids + [0] * (self.max_length - n), [True] * n + [False] * (self.max_length - n)

    def forward(self, obs, prompts):
        toks = [self.tokens(p) for p in prompts]
        ids = torch.tensor([t[0] for t in toks])
        valid = torch.tensor([t[1] for t in toks])
        return self.embed_tokens(ids) * math.sqrt(self.width), valid, torch.zeros(self.max_length, dtype=torch.long)


class DualEncoder(nn.Module):
    """encoder.dual: children on the same observation, token sequences concatenated."""

    def __init__(self, b, ckpt):
        super().__init__()
        self.children_ = nn.ModuleList(make_encoder(c, ckpt) for c in b["encoders"])

    def load(self, tensors):
        for i, c in enumerate(self.children_):
            p = f"encoders.{i}."
            c.load({k[len(p):]: v for k, v in tensors.items() if k.startswith(p)})

    def forward(self, obs, prompts):
        parts = [c(obs, prompts) for c in self.children_]
        return tuple(torch.cat([p[i] for p in parts], 1 if i < 2 else 0) for i in range(3))


def make_encoder(b, ckpt):
    kind = b["type"]
    if kind == "encoder.vit":
        return VitEncoder(b)
    if kind == "encoder.text":
        return TextEncoder(b, ckpt)
    if kind == "encoder.dual":
        return DualEncoder(b, ckpt)
    raise ValueError(f"the twin has no {kind}")


# --- policy -------------------------------------------------------------------------------------

def gemma_sizes(b):
    return dict(width=int(b["width"]), depth=int(b["depth"]), mlp_dim=int(b["mlp_dim"]), heads=int(b["heads"]),
                kv_heads=int(b.get("kv_heads", 1)), head_dim=int(b["head_dim"]), eps=float(b.get("rms_eps", 1e-6)))


class Policy(nn.Module):
    def __init__(self, ckpt):
        super().__init__()
        with open(os.path.join(ckpt, "config.yaml")) as f:
            cfg = yaml.safe_load(f)["policy"]
        self.encoders = nn.ModuleList(make_encoder(b, ckpt) for b in cfg["encoders"])
        fb, hb = cfg["fusion"], cfg["action_head"]
        self.steps = int(hb.get("steps", 10))
        backbone = pi0.Gemma(**gemma_sizes(fb))
        expert = pi0.Expert(**gemma_sizes(hb), horizon=int(hb["horizon"]), action_dim=int(hb["action_dim"]),
                            state_dim=int(hb["state_dim"]), min_period=float(hb.get("min_period", 4e-3)),
                            max_period=float(hb.get("max_period", 4.0)))
        self.pi0 = pi0.Pi0(backbone, expert, float(fb.get("rope_max_wavelength", 10000.0)))
        w = st_io.load(os.path.join(ckpt, "weights.safetensors"))
        part = lambda p: {k[len(p):]: v for k, v in w.items() if k.startswith(p)}
        for i, e in enumerate(self.encoders):
            e.load(part(f"encoders.{i}."))
        backbone.load_state_dict(part("fusion."), strict=True)
        expert.load_state_dict(part("action_head."), strict=True)

    def prefix(self, obs, prompts):
        groups = [e(obs, prompts) for e in self.encoders]
        return tuple(torch.cat([g[i] for g in groups], 1 if i < 2 else 0) for i in range(3))

    def prefix_kv(self, x, valid, ar):
        """The backbone's one prefix pass: per layer (k, v) [B,Hkv,N,hd] with RoPE on k."""
        g, rw = self.pi0.backbone, self.pi0.rope_max_wavelength
        mask = pi0.make_attn_mask(valid, ar)
        positions = torch.cumsum(valid.long(), 1) - 1
        cache = []
        for l, layer in enumerate(g.layers):
            last = l == len(g.layers) - 1
            h = layer.input_layernorm(x)
            b, n, _ = h.shape
            k = pi0.apply_rope(layer.self_attn.k_proj(h).view(b, n, g.kv_heads, g.head_dim), positions, rw)
            v = layer.self_attn.v_proj(h).view(b, n, g.kv_heads, g.head_dim)
            cache.append((k, v))
            if last:
                break  # the last layer only contributes keys and values
            q = pi0.apply_rope(layer.self_attn.q_proj(h).view(b, n, g.heads, g.head_dim), positions, rw)
            x = x + layer.self_attn.o_proj(attend(q, k, v, mask, g.heads // g.kv_heads))
            x = x + layer.mlp(layer.post_attention_layernorm(x))
        return cache

    def cached_velocity(self, cache, valid, ar, state, x_t, t):
        e, rw = self.pi0.expert, self.pi0.rope_max_wavelength
        x, s_valid, s_ar = self.pi0.embed_suffix(state, x_t, t)
        n_prefix, S = valid.shape[1], x.shape[1]
        all_valid = torch.cat([valid, s_valid], 1)
        mask = pi0.make_attn_mask(all_valid, torch.cat([ar, s_ar], 0))[:, n_prefix:]
        positions = valid.long().sum(1, keepdim=True) + torch.arange(S)[None]
        for layer, (pk, pv) in zip(e.layers, cache):
            h = layer.input_layernorm(x)
            b, n, _ = h.shape
            q = pi0.apply_rope(layer.self_attn.q_proj(h).view(b, n, e.heads, e.head_dim), positions, rw)
            k = pi0.apply_rope(layer.self_attn.k_proj(h).view(b, n, e.kv_heads, e.head_dim), positions, rw)
            v = layer.self_attn.v_proj(h).view(b, n, e.kv_heads, e.head_dim)
            k, v = torch.cat([pk, k], 1), torch.cat([pv, v], 1)
            x = x + layer.self_attn.o_proj(attend(q, k, v, mask, e.heads // e.kv_heads))
            x = x + layer.mlp(layer.post_attention_layernorm(x))
        return e.action_out_proj(e.norm(x)[:, -e.horizon:])

    def noise(self, batch, seed):
        e = self.pi0.expert
        return torch.randn(batch, e.horizon, e.action_in_proj.in_features, generator=torch.Generator().manual_seed(seed))

    def act(self, obs, prompts, state, seed=0):
        x, valid, ar = self.prefix(obs, prompts)
        cache = self.prefix_kv(x, valid, ar)
        a, t, dt = self.noise(x.shape[0], seed), 1.0, -1.0 / self.steps
        for _ in range(self.steps):
            a = a + dt * self.cached_velocity(cache, valid, ar, state, a, torch.full((a.shape[0],), t))
            t += dt
        return a

    def act_nocache(self, obs, prompts, state, seed=0):
        prefix = self.prefix(obs, prompts)
        return self.pi0.sample(prefix, state, self.noise(prefix[0].shape[0], seed), self.steps)


def attend(q, k, v, mask, groups):
    """q [B,Nq,H,hd], k/v [B,Nk,Hkv,hd] (multi-query by repeat), mask [B,Nq,Nk] -> [B,Nq,H*hd]."""
    k, v = k.repeat_interleave(groups, dim=2), v.repeat_interleave(groups, dim=2)
    logits = torch.einsum("bqhd,bkhd->bhqk", q, k) * q.shape[-1] ** -0.5
    probs = torch.softmax(logits.masked_fill(~mask[:, None], -1e30), dim=-1)
    out = torch.einsum("bhqk,bkhd->bqhd", probs, v)
    return out.reshape(out.shape[0], out.shape[1], -1)


def median_ms(fn, runs, warmup):
    """Medians (ms) of wall time and of process CPU time (all threads) over `runs` calls."""
    for _ in range(warmup):
        fn()
    wall, cpu = [], []
    for _ in range(runs):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append((time.perf_counter() - t0) * 1e3)
        cpu.append((time.process_time() - c0) * 1e3)
    return statistics.median(wall), statistics.median(cpu)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ckpt")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--warmup", type=int, default=5)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    policy = Policy(args.ckpt).eval()
    with torch.inference_mode():
        raw = st_io.load(os.path.join(args.ckpt, "example_obs.safetensors"))
        prompts = [metadata(os.path.join(args.ckpt, "example_obs.safetensors"))["prompt"]]
        obs = {k: v for k, v in raw.items() if k.startswith("images/")}
        obs.update({k[len("prepared/"):]: v for k, v in raw.items() if k.startswith("prepared/tactile/")})
        state = raw["prepared/state"].float()
        ref = st_io.load(os.path.join(args.ckpt, "example_actions.safetensors"))["actions"]
        A = ref.shape[2]
        cached = policy.act(obs, prompts, state)[..., :A]
        nocache = policy.act_nocache(obs, prompts, state)[..., :A]
        err = (cached - ref).abs().max().item()
        err_nc = (nocache - ref).abs().max().item()
        print(f"py_max_abs_err={err:.3e} py_nocache_max_abs_err={err_nc:.3e} (tolerance 1e-4)")
        t_act = median_ms(lambda: policy.act(obs, prompts, state), args.runs, args.warmup)
        t_nc = median_ms(lambda: policy.act_nocache(obs, prompts, state), args.runs, args.warmup)
    print(f"py_threads={torch.get_num_threads()} py_act_ms={t_act[0]:.3f} py_act_nocache_ms={t_nc[0]:.3f} "
          f"py_act_cpu_ms={t_act[1]:.3f} py_act_nocache_cpu_ms={t_nc[1]:.3f}")
    sys.exit(0 if max(err, err_nc) <= 1e-4 else 1)


if __name__ == "__main__":
    main()

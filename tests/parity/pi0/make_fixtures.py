"""Regenerates tests/fixtures/parity/pi0/ from the plain-torch twin (tests/parity/twins/pi0.py):
    /usr/bin/python3 tests/parity/pi0/make_fixtures.py
Tiny sizes (backbone width 48, expert width 32, depth 2, 2 heads, 1 KV head, head_dim 16). Writes
  fusion_weights.safetensors  backbone state dict (fusion.prefix_transformer names)
  head_weights.safetensors    expert state dict (action_head.flow_matching names)
  io.safetensors              inputs and the twin's outputs (names below)
The prefix has two groups, some invalid tokens (different per batch element) and a non-zero ar
mark inside the second group, so masks and positions are exercised."""
import os
import sys

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "twins"))
import pi0  # noqa: E402
import st_io  # noqa: E402

OUT = os.path.join(HERE, "..", "..", "fixtures", "parity", "pi0")
SIZES = dict(depth=2, heads=2, kv_heads=1, head_dim=16)
BACKBONE = dict(width=48, mlp_dim=64, **SIZES)
EXPERT = dict(width=32, mlp_dim=48, **SIZES)
HORIZON, ACTION_DIM, STATE_DIM, BATCH, STEPS = 4, 3, 5, 2, 10


def randomise(module, gen):
    # Non-trivial norm weights too, so (1 + w) is exercised.
    with torch.no_grad():
        for name, p in module.named_parameters():
            std = 0.1 if name.endswith("layernorm.weight") or name == "norm.weight" else 0.15
            p.copy_(torch.randn(p.shape, generator=gen) * std)


def main():
    torch.manual_seed(0)
    gen = torch.Generator().manual_seed(1234)
    backbone = pi0.Gemma(**BACKBONE)
    expert = pi0.Expert(**EXPERT, horizon=HORIZON, action_dim=ACTION_DIM, state_dim=STATE_DIM)
    randomise(backbone, gen)
    randomise(expert, gen)
    model = pi0.Pi0(backbone, expert).eval()

    W = BACKBONE["width"]
    img_x = torch.randn(BATCH, 5, W, generator=gen)
    img_valid = torch.tensor([[True, True, True, True, True], [True, True, False, True, False]])
    img_ar = torch.zeros(5, dtype=torch.long)
    lang_x = torch.randn(BATCH, 4, W, generator=gen)
    lang_valid = torch.tensor([[True, True, True, False], [True, True, True, True]])
    lang_ar = torch.tensor([0, 0, 1, 0])
    prefix = (torch.cat([img_x, lang_x], 1), torch.cat([img_valid, lang_valid], 1), torch.cat([img_ar, lang_ar]))

    state = torch.randn(BATCH, STATE_DIM, generator=gen)
    x_t = torch.randn(BATCH, HORIZON, ACTION_DIM, generator=gen)
    t = torch.tensor([0.73, 0.21])
    noise = torch.randn(BATCH, HORIZON, ACTION_DIM, generator=gen)
    actions = torch.randn(BATCH, HORIZON, ACTION_DIM, generator=gen)
    loss_noise = torch.randn(BATCH, HORIZON, ACTION_DIM, generator=gen)
    loss_time = torch.tensor([0.35, 0.9])

    with torch.no_grad():
        # The prefix K/V as the joint forward computes them (with a suffix present).
        suffix = model.embed_suffix(state, x_t, t)
        _, _, kv = model.joint_forward(*prefix, *suffix)
        velocity = model.velocity(prefix, state, x_t, t)
        sample = model.sample(prefix, state, noise, STEPS)
        loss = model.loss(prefix, state, actions, loss_noise, loss_time)

    io = dict(img_x=img_x, img_valid=img_valid, img_ar=img_ar, lang_x=lang_x, lang_valid=lang_valid,
              lang_ar=lang_ar, state=state, x_t=x_t, t=t, noise=noise, actions=actions,
              loss_noise=loss_noise, loss_time=loss_time, velocity=velocity, sample=sample,
              loss=loss.reshape(1))
    for l, (k, v) in enumerate(kv):
        io[f"keys.{l}"] = k.contiguous()
        io[f"values.{l}"] = v.contiguous()
    os.makedirs(OUT, exist_ok=True)
    st_io.save(backbone.state_dict(), os.path.join(OUT, "fusion_weights.safetensors"))
    st_io.save(expert.state_dict(), os.path.join(OUT, "head_weights.safetensors"))
    st_io.save(io, os.path.join(OUT, "io.safetensors"), metadata=dict(steps=STEPS))
    print("loss", loss.item(), "sample[0,0]", sample[0, 0].tolist())


if __name__ == "__main__":
    main()

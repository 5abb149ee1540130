"""PyTorch twin of `vtla train`'s optimiser steps for a pi0-family policy (tiny `vla_pi0`).

    /usr/bin/python3 bench/reference/train_torch.py CKPT_DIR [--threads N] [--steps N] [--warmup N] [--batch B]

CKPT_DIR is a `vtla train` checkpoint (config.yaml, weights.safetensors, assets/): the model is the
same one (built by bench/reference/policy_torch.py's Policy from the parity twins, the checkpoint's
weights loaded). One step is what the C++ trainer does per batch: the encoders and the joint
prefix + suffix forward of pi0's flow-matching loss (time ~ U(0,1) here; the C++ head draws pi0's
Beta time, which costs the same), backward, global-norm clipping at 1.0, AdamW with the tiny
`train_pi0` values (betas 0.9 / 0.95, eps 1e-8, weight decay 1e-10, lr 2.5e-4) and an EMA of the
weights (decay 0.99). The data are in memory: 8 batches of random camera images (uint8), states,
normalised action chunks and the tasks' prompt, cycled; no augmentation (compare_train.sh turns the
C++ run's off too).

Prints `py_samples_per_s=` (batch x timed steps / wall time of the timed steps, after `warmup`
untimed steps) and `py_threads=`.
"""
import argparse
import os
import sys
import time

import torch
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from policy_torch import Policy  # noqa: E402


def make_batches(cfg, batch, count, gen):
    head = cfg["action_head"]
    cameras, size = [], 64
    for b in cfg["encoders"]:
        if b["type"] == "encoder.vit":
            cameras += [k for k in b["inputs"] if k.startswith("images/")]
            size = int(b.get("image_size", 224))
    out = []
    for _ in range(count):
        obs = {k: torch.randint(0, 256, (batch, size, size, 3), dtype=torch.uint8, generator=gen) for k in cameras}
        out.append(dict(obs=obs, prompts=["pick up the can and place it on the plate"] * batch,
                        state=torch.randn(batch, int(head["state_dim"]), generator=gen),
                        actions=torch.randn(batch, int(head["horizon"]), int(head["action_dim"]), generator=gen)))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("ckpt")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--batch", type=int, default=32)
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    with open(os.path.join(args.ckpt, "config.yaml")) as f:
        cfg = yaml.safe_load(f)["policy"]
    policy = Policy(args.ckpt).train()
    params = [p for p in policy.parameters() if p.requires_grad]
    opt = torch.optim.AdamW(params, lr=2.5e-4, betas=(0.9, 0.95), eps=1e-8, weight_decay=1e-10)
    ema = [p.detach().clone() for p in params]
    gen = torch.Generator().manual_seed(0)
    batches = make_batches(cfg, args.batch, 8, gen)

    def step(i):
        b = batches[i % len(batches)]
        prefix = policy.prefix(b["obs"], b["prompts"])
        noise = torch.randn(b["actions"].shape, generator=gen)
        t = torch.rand(args.batch, generator=gen) * 0.999 + 0.001
        loss = policy.pi0.loss(prefix, b["state"], b["actions"], noise, t)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(params, 1.0)
        opt.step()
        with torch.no_grad():
            torch._foreach_mul_(ema, 0.99)
            torch._foreach_add_(ema, [p.detach() for p in params], alpha=0.01)
        return loss.item()

    for i in range(args.warmup):
        step(i)
    t0 = time.perf_counter()
    for i in range(args.steps):
        last = step(args.warmup + i)
    wall = time.perf_counter() - t0
    print(f"py_threads={torch.get_num_threads()} py_samples_per_s={args.batch * args.steps / wall:.2f} "
          f"py_last_loss={last:.4f}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Writes tests/fixtures/parity/contrastive/cases.safetensors: small fixed inputs (N = 6 samples,
D = 8), and for each case its loss and the gradient of the loss with respect to every input and
parameter, from the twins in tests/parity/twins/contrastive.py. float64, so the C++ test's 1e-5
bound measures the implementation, not rounding.
Run with Debian's python3-torch: /usr/bin/python3 tests/parity/contrastive/make_fixtures.py"""
import math
import os
import sys

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "twins"))
import contrastive as C  # noqa: E402
import st_io  # noqa: E402

OUT = os.path.join(HERE, "..", "..", "fixtures", "parity", "contrastive", "cases.safetensors")
N, D = 6, 8


def leaf(x):
    return x.clone().double().requires_grad_(True)


def main():
    g = torch.Generator().manual_seed(13)
    rnd = lambda *s: torch.randn(*s, generator=g, dtype=torch.float64)  # noqa: E731
    # b is a noisy copy of a so positives score higher than negatives, as after some training.
    a = rnd(N, D)
    inputs = {"a": a, "b": a + 0.8 * rnd(N, D), "t": a + 1.2 * rnd(N, D),
              "labels": torch.tensor([1, 0, 1, 0, 0, 1], dtype=torch.float64),
              "head_weight": rnd(1, D) * 0.5, "head_bias": rnd(1) * 0.1}
    scalars = {"clip_scale": math.log(1 / 0.07), "siglip_t_init": math.log(10), "siglip_b_init": -10.0,
               "siglip_t": 1.3, "siglip_b": -2.5}
    out = {f"in/{k}": v for k, v in inputs.items()}
    out.update({f"in/{k}": torch.tensor(v, dtype=torch.float64) for k, v in scalars.items()})

    def case(name, fn, leaves):
        xs = {k: leaf(v) for k, v in leaves.items()}
        loss = fn(**xs)
        loss.backward()
        out[f"{name}/loss"] = loss.detach().reshape(1)
        for k, x in xs.items():
            out[f"{name}/grad/{k}"] = x.grad.detach().reshape(x.shape) if x.dim() else x.grad.detach().reshape(1)

    s = lambda k: torch.tensor(scalars[k], dtype=torch.float64)  # noqa: E731
    case("info_nce", lambda a, b, scale: C.info_nce(a, b, scale),
         {"a": inputs["a"], "b": inputs["b"], "scale": s("clip_scale")})
    case("clip", lambda a, b, scale: C.clip_loss(a, b, scale),
         {"a": inputs["a"], "b": inputs["b"], "scale": s("clip_scale")})
    case("siglip_init", lambda a, b, t, bias: C.siglip_loss(a, b, t, bias),
         {"a": inputs["a"], "b": inputs["b"], "t": s("siglip_t_init"), "bias": s("siglip_b_init")})
    case("siglip", lambda a, b, t, bias: C.siglip_loss(a, b, t, bias),
         {"a": inputs["a"], "b": inputs["b"], "t": s("siglip_t"), "bias": s("siglip_b")})
    case("trimodal_default", lambda v, l, t, scale: C.trimodal_loss(v, l, t, scale),
         {"v": inputs["a"], "l": inputs["b"], "t": inputs["t"], "scale": s("clip_scale")})
    case("trimodal_weighted", lambda v, l, t, scale: C.trimodal_loss(v, l, t, scale, 0.5, 0.7, 0.3),
         {"v": inputs["a"], "l": inputs["b"], "t": inputs["t"], "scale": s("clip_scale")})
    case("cross_sensor", lambda anchor, candidate, w, bias: C.cross_sensor_bce(anchor, candidate, inputs["labels"], w, bias),
         {"anchor": inputs["a"], "candidate": inputs["t"], "w": inputs["head_weight"], "bias": inputs["head_bias"]})
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    st_io.save(out, OUT, metadata={"generator": "tests/parity/contrastive/make_fixtures.py"})
    print(f"wrote {OUT}: {len(out)} tensors")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Writes tests/fixtures/parity/vit/: inputs.safetensors (the images every case encodes),
outputs.safetensors (each case's expected tokens, "<case>" or "<case>/<sensor>") and per case a
weights file in the layout the C++ test loads: the plugin's own names, HF CLIP/SigLIP names, or
torchvision's. Tiny sizes: image 32, patch 8, width 32, depth 2.
Run with Debian's python3-torch: /usr/bin/python3 tests/parity/vit/make_fixtures.py"""
import os
import sys

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "twins"))
import st_io  # noqa: E402
import vit  # noqa: E402
from torchvision.models.vision_transformer import VisionTransformer  # noqa: E402

OUT = os.path.join(HERE, "..", "..", "fixtures", "parity", "vit")
B, S = 2, 32


def images(seed=1):
    g = torch.Generator().manual_seed(seed)
    u8 = torch.randint(0, 256, (B, S, S, 3), dtype=torch.uint8, generator=g)  # images/base, HWC uint8
    fl = torch.rand(B, 3, S, S, generator=g) * 2 - 1                          # images/wrist, CHW float
    return u8, fl, u8.permute(0, 3, 1, 2).float() / 255 * 2 - 1


OUTPUTS = {}


def write(case, weights, outputs):
    st_io.save(weights, os.path.join(OUT, f"{case}_weights.safetensors"))
    OUTPUTS.update(outputs)


@torch.no_grad()
def twin_case(case, seed, layout, sensor_rows=None, **kw):
    torch.manual_seed(seed)
    m = vit.ViT(mlp_dim=64, **kw).eval()
    _, fl, u8f = images()
    io = {}
    if sensor_rows is None:
        io[case] = torch.cat([m(u8f), m(fl)], 1)
    else:
        for name, row in sensor_rows.items():
            io[f"{case}/{name}"] = torch.cat([m(u8f, row), m(fl, row)], 1)
    sd = {k: v for k, v in m.state_dict().items()}
    if layout == "hf_clip":
        sd = vit.to_hf(sd, clip=True)
    elif layout == "hf_siglip":
        sd = vit.to_hf(sd, clip=False)
    write(case, sd, io)


@torch.no_grad()
def torchvision_case(seed):
    torch.manual_seed(seed)
    m = VisionTransformer(image_size=32, patch_size=8, num_layers=2, num_heads=2, hidden_dim=32, mlp_dim=64,
                          num_classes=10).eval()
    _, fl, u8f = images()

    def tokens(x):  # torchvision's forward up to the final encoder.ln, all tokens
        x = m._process_input(x)
        x = torch.cat([m.class_token.expand(x.shape[0], -1, -1), x], 1)
        return m.encoder(x)

    io = {"torchvision": torch.cat([tokens(u8f), tokens(fl)], 1)}
    write("torchvision", dict(m.state_dict()), io)  # heads.head included: the plugin drops it


def main():
    os.makedirs(OUT, exist_ok=True)
    twin_case("clip", 10, "hf_clip", flavour="clip", projection=16)
    twin_case("siglip", 20, "hf_siglip", flavour="siglip")
    twin_case("siglip_map", 30, "hf_siglip", flavour="siglip", pooling="map", projection=48)
    twin_case("tac", 40, "sdk", sensor_rows={"paxini_hand": 2, "universal": 0}, flavour="tac", pooling="cls")
    torchvision_case(50)
    u8, fl, _ = images()
    st_io.save({"images/base": u8, "images/wrist": fl}, os.path.join(OUT, "inputs.safetensors"))
    st_io.save(OUTPUTS, os.path.join(OUT, "outputs.safetensors"))
    total = sum(os.path.getsize(os.path.join(OUT, f)) for f in os.listdir(OUT))
    print(f"wrote {len(os.listdir(OUT))} files, {total} bytes, to {os.path.normpath(OUT)}")


if __name__ == "__main__":
    main()

"""Generates tests/fixtures/parity/dp/*.safetensors from the plain-PyTorch twins in
tests/parity/twins/dp.py (fixed seeds, tiny widths so the files stay small):
  resnet.safetensors  one encoder.resnet camera (width 4, group_size 4, 8 keypoints, out 8, 64 px):
                      backbone weights under torchvision's names (`tv.conv1.weight` ...), the
                      keypoint conv and projection (`own.*`), a uint8 image batch and the features.
  unet.safetensors    ConditionalUnet1D (A 4, H 8, global 6, down_dims [16, 32], kernel 5, groups 8,
                      dsed 16) weights under DP's names (`w.*`), epsilon at fixed (x_t, t, cond), the
                      DDPM loss at fixed (actions, noise, t), alphas_cumprod, and an 8-step DDIM sample
                      under fixed noise.
Run with Debian's python3-torch:  /usr/bin/python3 tests/parity/dp/make_fixtures.py"""
import os
import sys

import torch

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "twins"))
import dp  # noqa: E402
import st_io  # noqa: E402

OUT = os.path.join(HERE, "..", "..", "fixtures", "parity", "dp")


def resnet():
    torch.manual_seed(0)
    net = dp.CameraNet(width=4, group_size=4, num_kp=8, out_width=8).eval()
    # Check the layout claim: at width 64 the trunk has torchvision resnet18's names and shapes (less fc).
    trunk64, tv = dp.resnet18_gn(64, 16)
    tv_sd = {k: v.shape for k, v in tv.state_dict().items() if not k.startswith("fc.")}
    assert {k: v.shape for k, v in trunk64.state_dict().items()} == tv_sd, "trunk names differ from torchvision"
    image = torch.randint(0, 256, (2, 64, 64, 3), dtype=torch.uint8)
    with torch.no_grad():
        features = net(dp.image_to_float(image))
    t = {"image": image, "features": features}
    for k, v in net.backbone.state_dict().items():
        t["tv." + k] = v
    for k, v in net.state_dict().items():
        if not k.startswith("backbone."):
            t["own." + k] = v
    st_io.save(t, os.path.join(OUT, "resnet.safetensors"))
    return sum(p.numel() for p in net.parameters())


def unet():
    torch.manual_seed(1)
    A, H, G, T = 4, 8, 6, 100
    net = dp.ConditionalUnet1D(A, G, diffusion_step_embed_dim=16, down_dims=(16, 32), kernel_size=5, n_groups=8).eval()
    ac = dp.squaredcos_cap_v2_alphas_cumprod(T)
    x_t = torch.randn(2, H, A)
    t = torch.tensor([3, 77])
    cond = torch.randn(2, G)
    actions = torch.rand(2, H, A) * 2 - 1
    noise = torch.randn(2, H, A)
    sample_noise = torch.randn(2, H, A)
    with torch.no_grad():
        eps = net(x_t, t, cond)
        loss = torch.nn.functional.mse_loss(net(dp.add_noise(ac, actions, noise, t), t, cond), noise)
        sample = dp.ddim_sample(net, sample_noise, cond, T, 8, clip=True)
    out = {"x_t": x_t, "t": t, "cond": cond, "eps": eps, "actions": actions, "noise": noise, "loss": loss.reshape(1),
           "alphas_cumprod": ac, "sample_noise": sample_noise, "sample": sample}
    for k, v in net.state_dict().items():
        out["w." + k] = v
    st_io.save(out, os.path.join(OUT, "unet.safetensors"))
    return sum(p.numel() for p in net.parameters())


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    print("resnet camera params", resnet())
    print("unet params", unet())
    for f in sorted(os.listdir(OUT)):
        print(f, os.path.getsize(os.path.join(OUT, f)), "bytes")

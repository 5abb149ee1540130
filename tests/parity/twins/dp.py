"""Plain-PyTorch twins of the Diffusion Policy plugins (no SDK code): the GroupNorm ResNet-18 trunk
(torchvision's own blocks), robomimic-style spatial softmax, DP's ConditionalUnet1D written from
the architecture of real-stanford/diffusion_policy (Conv1d -> GroupNorm(8) -> Mish blocks, FiLM
conditioning, docs/models/dp.md), and the squaredcos_cap_v2 DDPM/DDIM arithmetic as
diffusers' schedulers compute it for DP's settings. Used by tests/parity/dp/make_fixtures.py and
importable by bench/reference."""
import math
from collections import OrderedDict

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F
import torchvision
from torchvision.models.resnet import BasicBlock, conv1x1


# ---- ResNet-18 with GroupNorm ----

def resnet18_gn(width=64, group_size=16):
    """ResNet-18 conv1..layer4 (no avgpool, no fc), BatchNorm -> GroupNorm(c // group_size, c).
    width 64 is torchvision.models.resnet18 exactly; other widths reuse torchvision's BasicBlock
    with the same module names."""
    norm = lambda c: nn.GroupNorm(c // group_size, c)
    if width == 64:
        net = torchvision.models.resnet18(weights=None, norm_layer=norm)
        return _trunk(net), net
    net = torchvision.models.resnet18(weights=None, norm_layer=norm)  # for the layout, then rebuilt
    net.conv1 = nn.Conv2d(3, width, 7, 2, 3, bias=False)
    net.bn1 = norm(width)
    inplanes = width
    for stage in range(4):
        planes = width << stage
        stride = 1 if stage == 0 else 2
        down = None
        if stride != 1 or inplanes != planes:
            down = nn.Sequential(conv1x1(inplanes, planes, stride), norm(planes))
        blocks = [BasicBlock(inplanes, planes, stride, down, norm_layer=norm), BasicBlock(planes, planes, norm_layer=norm)]
        setattr(net, f"layer{stage + 1}", nn.Sequential(*blocks))
        inplanes = planes
    net.fc = nn.Linear(8 * width, 1000)
    return _trunk(net), net


def _trunk(net):
    """conv1 .. layer4 of a torchvision ResNet, keeping its child names."""
    return nn.Sequential(OrderedDict(list(net.named_children())[:-2]))


class SpatialSoftmax(nn.Module):
    """robomimic SpatialSoftmax (temperature 1, no noise): 1x1 conv -> softmax over H*W ->
    expected (x, y) in [-1, 1] -> [B, 2K] as (x0, y0, x1, y1, ...)."""

    def __init__(self, in_channels, num_kp):
        super().__init__()
        conv = nn.Conv2d(in_channels, num_kp, kernel_size=1)  # robomimic's `nets`, held as its tensors
        self.weight, self.bias = conv.weight, conv.bias
        self.num_kp = num_kp

    def forward(self, feature):
        f = F.conv2d(feature, self.weight, self.bias)
        b, k, h, w = f.shape
        pos_x, pos_y = np.meshgrid(np.linspace(-1.0, 1.0, w), np.linspace(-1.0, 1.0, h))
        pos_x = torch.from_numpy(pos_x.reshape(1, h * w)).float()
        pos_y = torch.from_numpy(pos_y.reshape(1, h * w)).float()
        attention = F.softmax(f.reshape(-1, h * w), dim=-1)
        ex = torch.sum(pos_x * attention, dim=1, keepdim=True)
        ey = torch.sum(pos_y * attention, dim=1, keepdim=True)
        return torch.cat([ex, ey], 1).view(b, k * 2)


class CameraNet(nn.Module):
    """One camera of encoder.resnet: trunk -> spatial softmax -> Linear(2K, out)."""

    def __init__(self, width=64, group_size=16, num_kp=32, out_width=64):
        super().__init__()
        self.backbone, _ = resnet18_gn(width, group_size)
        self.keypoints = SpatialSoftmax(8 * width, num_kp)
        self.proj = nn.Linear(2 * num_kp, out_width)

    def forward(self, image):  # float [B,3,H,W] in [-1,1]
        return self.proj(self.keypoints(self.backbone(image)))


def image_to_float(u8):
    """uint8 [B,H,W,3] -> float [B,3,H,W] in [-1,1], as the SDK does (x / 255 * 2 - 1)."""
    return u8.permute(0, 3, 1, 2).float() / 255.0 * 2.0 - 1.0


# ---- ConditionalUnet1D (FiLM) ----

class SinusoidalPosEmb(nn.Module):
    def __init__(self, dim):
        super().__init__()
        self.dim = dim

    def forward(self, x):
        half = self.dim // 2
        emb = math.log(10000) / (half - 1)
        emb = torch.exp(torch.arange(half, device=x.device) * -emb)
        emb = x[:, None] * emb[None, :]
        return torch.cat((emb.sin(), emb.cos()), dim=-1)


class Conv1dBlock(nn.Module):
    def __init__(self, inp, out, kernel, n_groups=8):
        super().__init__()
        self.block = nn.Sequential(nn.Conv1d(inp, out, kernel, padding=kernel // 2), nn.GroupNorm(n_groups, out), nn.Mish())

    def forward(self, x):
        return self.block(x)


class ConditionalResidualBlock1D(nn.Module):
    def __init__(self, inp, out, cond_dim, kernel, n_groups):
        super().__init__()
        self.blocks = nn.ModuleList([Conv1dBlock(inp, out, kernel, n_groups), Conv1dBlock(out, out, kernel, n_groups)])
        self.out_channels = out
        self.cond_encoder = nn.Sequential(nn.Mish(), nn.Linear(cond_dim, out * 2), nn.Unflatten(-1, (-1, 1)))
        self.residual_conv = nn.Conv1d(inp, out, 1) if inp != out else nn.Identity()

    def forward(self, x, cond):
        out = self.blocks[0](x)
        embed = self.cond_encoder(cond).reshape(cond.shape[0], 2, self.out_channels, 1)
        out = embed[:, 0] * out + embed[:, 1]
        out = self.blocks[1](out)
        return out + self.residual_conv(x)


class Downsample1d(nn.Module):
    def __init__(self, dim):
        super().__init__()
        self.conv = nn.Conv1d(dim, dim, 3, 2, 1)

    def forward(self, x):
        return self.conv(x)


class Upsample1d(nn.Module):
    def __init__(self, dim):
        super().__init__()
        self.conv = nn.ConvTranspose1d(dim, dim, 4, 2, 1)

    def forward(self, x):
        return self.conv(x)


class ConditionalUnet1D(nn.Module):
    def __init__(self, input_dim, global_cond_dim, diffusion_step_embed_dim=128, down_dims=(256, 512, 1024),
                 kernel_size=5, n_groups=8):
        super().__init__()
        all_dims = [input_dim] + list(down_dims)
        dsed = diffusion_step_embed_dim
        self.diffusion_step_encoder = nn.Sequential(SinusoidalPosEmb(dsed), nn.Linear(dsed, dsed * 4), nn.Mish(),
                                                    nn.Linear(dsed * 4, dsed))
        cond_dim = dsed + global_cond_dim
        in_out = list(zip(all_dims[:-1], all_dims[1:]))
        mid = all_dims[-1]
        block = lambda i, o: ConditionalResidualBlock1D(i, o, cond_dim, kernel_size, n_groups)
        self.mid_modules = nn.ModuleList([block(mid, mid), block(mid, mid)])
        self.down_modules = nn.ModuleList([
            nn.ModuleList([block(i, o), block(o, o), Downsample1d(o) if k < len(in_out) - 1 else nn.Identity()])
            for k, (i, o) in enumerate(in_out)])
        self.up_modules = nn.ModuleList([
            nn.ModuleList([block(o * 2, i), block(i, i), Upsample1d(i)]) for (i, o) in reversed(in_out[1:])])
        self.final_conv = nn.Sequential(Conv1dBlock(down_dims[0], down_dims[0], kernel_size, n_groups),
                                        nn.Conv1d(down_dims[0], input_dim, 1))

    def forward(self, sample, timestep, global_cond):  # sample [B,H,A], timestep [B] or scalar
        x = sample.transpose(1, 2)
        t = torch.as_tensor(timestep)
        if t.dim() == 0:
            t = t[None]
        t = t.expand(sample.shape[0])
        cond = torch.cat([self.diffusion_step_encoder(t), global_cond], dim=-1)
        h = []
        for res1, res2, down in self.down_modules:
            x = res2(res1(x, cond), cond)
            h.append(x)
            x = down(x)
        for m in self.mid_modules:
            x = m(x, cond)
        for res1, res2, up in self.up_modules:
            x = torch.cat((x, h.pop()), dim=1)
            x = up(res2(res1(x, cond), cond))
        return self.final_conv(x).transpose(1, 2)


# ---- DDPM / DDIM (diffusers, DP's settings) ----

def squaredcos_cap_v2_alphas_cumprod(train_steps=100, max_beta=0.999):
    alpha_bar = lambda t: math.cos((t + 0.008) / 1.008 * math.pi / 2) ** 2
    betas = [min(1 - alpha_bar((i + 1) / train_steps) / alpha_bar(i / train_steps), max_beta) for i in range(train_steps)]
    betas = torch.tensor(betas, dtype=torch.float32)
    return torch.cumprod(1.0 - betas, dim=0)


def add_noise(alphas_cumprod, x0, noise, t):
    a = alphas_cumprod[t].reshape(-1, 1, 1)
    return a ** 0.5 * x0 + (1 - a) ** 0.5 * noise


def ddim_timesteps(train_steps, steps):
    ratio = train_steps // steps
    return (np.arange(0, steps) * ratio).round()[::-1].copy().astype(np.int64)


def ddim_step(alphas_cumprod, eps, t, x, train_steps, steps, clip=True):
    prev = t - train_steps // steps
    a_t = alphas_cumprod[t]
    a_prev = alphas_cumprod[prev] if prev >= 0 else torch.tensor(1.0)
    beta_t = 1 - a_t
    x0 = (x - beta_t ** 0.5 * eps) / a_t ** 0.5
    if clip:
        x0 = x0.clamp(-1.0, 1.0)
    return a_prev ** 0.5 * x0 + (1 - a_prev) ** 0.5 * eps


def ddim_sample(model, noise, global_cond, train_steps=100, steps=8, clip=True):
    ac = squaredcos_cap_v2_alphas_cumprod(train_steps)
    x = noise
    for t in ddim_timesteps(train_steps, steps):
        eps = model(x, torch.tensor(int(t)), global_cond)
        x = ddim_step(ac, eps, int(t), x, train_steps, steps, clip)
    return x

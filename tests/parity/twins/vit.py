"""PyTorch twin of encoder.vit (plain torch, no SDK code): CLIP, SigLIP (with the MAP head) and
AnyTouch-style tactile flavours, with state_dict names equal to the plugin's own names
(cls_token, patch_embed, pos_embed, sensor_tokens, pre_norm, blocks.N.{norm1,attn.{q,k,v,proj},
norm2,mlp.{fc1,fc2}}, post_norm, head.*, proj). Written from the HF CLIP/SigLIP and AnyTouch
descriptions; importable by bench/reference."""
import math

import torch
import torch.nn as nn
import torch.nn.functional as F

FLAVOURS = {
    "clip": dict(activation="quick_gelu", pre_norm=True, class_token=True, patch_bias=False, eps=1e-5, proj_bias=False),
    "tac": dict(activation="quick_gelu", pre_norm=True, class_token=True, patch_bias=False, eps=1e-5, proj_bias=False),
    "siglip": dict(activation="gelu_tanh", pre_norm=False, class_token=False, patch_bias=True, eps=1e-6, proj_bias=True),
}


def activate(name, x):
    if name == "quick_gelu":
        return x * torch.sigmoid(1.702 * x)
    if name == "gelu_tanh":
        return F.gelu(x, approximate="tanh")
    if name == "gelu":
        return F.gelu(x)
    raise ValueError(name)


class Attention(nn.Module):
    def __init__(self, width, heads):
        super().__init__()
        self.heads = heads
        self.q, self.k, self.v, self.proj = (nn.Linear(width, width) for _ in range(4))

    def forward(self, x):
        B, N, D = x.shape
        h = self.heads
        split = lambda t: t.reshape(B, N, h, D // h).transpose(1, 2)
        q, k, v = split(self.q(x)), split(self.k(x)), split(self.v(x))
        a = torch.softmax(q @ k.transpose(-1, -2) / math.sqrt(D // h), dim=-1)
        return self.proj((a @ v).transpose(1, 2).reshape(B, N, D))


class Mlp(nn.Module):
    def __init__(self, width, hidden, activation):
        super().__init__()
        self.activation = activation
        self.fc1, self.fc2 = nn.Linear(width, hidden), nn.Linear(hidden, width)

    def forward(self, x):
        return self.fc2(activate(self.activation, self.fc1(x)))


class Block(nn.Module):
    def __init__(self, width, heads, mlp_dim, activation, eps):
        super().__init__()
        self.norm1 = nn.LayerNorm(width, eps=eps)
        self.attn = Attention(width, heads)
        self.norm2 = nn.LayerNorm(width, eps=eps)
        self.mlp = Mlp(width, mlp_dim, activation)

    def forward(self, x):
        x = x + self.attn(self.norm1(x))
        return x + self.mlp(self.norm2(x))


class MapHead(nn.Module):
    """HF SiglipMultiheadAttentionPoolingHead."""

    def __init__(self, width, heads, mlp_dim, activation, eps):
        super().__init__()
        self.probe = nn.Parameter(torch.randn(1, 1, width))
        self.attention = nn.MultiheadAttention(width, heads, batch_first=True)
        self.layernorm = nn.LayerNorm(width, eps=eps)
        self.mlp = Mlp(width, mlp_dim, activation)

    def forward(self, x):
        h = self.attention(self.probe.repeat(x.shape[0], 1, 1), x, x)[0]
        return h + self.mlp(self.layernorm(h))


class ViT(nn.Module):
    def __init__(self, flavour="clip", image_size=32, patch_size=8, width=32, depth=2, heads=2, mlp_dim=None,
                 pooling="tokens", projection=0, tokens_per_sensor=5, n_sensors=2, **overrides):
        super().__init__()
        f = dict(FLAVOURS[flavour], **overrides)
        self.f, self.pooling = f, pooling
        mlp_dim = mlp_dim or 4 * width
        n = (image_size // patch_size) ** 2
        self.n_patches = n
        if f["class_token"]:
            self.cls_token = nn.Parameter(torch.randn(width) * 0.02)
        self.patch_embed = nn.Conv2d(3, width, patch_size, patch_size, bias=f["patch_bias"])
        self.pos_embed = nn.Parameter(torch.randn(n + (1 if f["class_token"] else 0), width) * 0.02)
        self.tokens_per_sensor = tokens_per_sensor if flavour == "tac" else 0
        if self.tokens_per_sensor:
            # row 0 = universal, rows 1.. = the named sensors
            self.sensor_tokens = nn.Parameter(torch.randn(n_sensors + 1, tokens_per_sensor, width) * 0.02)
        if f["pre_norm"]:
            self.pre_norm = nn.LayerNorm(width, eps=f["eps"])
        self.blocks = nn.ModuleList(Block(width, heads, mlp_dim, f["activation"], f["eps"]) for _ in range(depth))
        self.post_norm = nn.LayerNorm(width, eps=f["eps"])
        if pooling == "map":
            self.head = MapHead(width, heads, mlp_dim, f["activation"], f["eps"])
        if projection:
            self.proj = nn.Linear(width, projection, bias=f["proj_bias"])
        self.projection = projection

    def forward(self, images, sensor_row=0):
        """images: float [B,3,S,S] in [-1,1]; sensor_row: int or [B] long (tac)."""
        x = self.patch_embed(images).flatten(2).transpose(1, 2)
        B, _, D = x.shape
        c = 1 if self.f["class_token"] else 0
        if c:
            x = torch.cat([self.cls_token.reshape(1, 1, D).expand(B, 1, D), x], 1)
        x = x + self.pos_embed.unsqueeze(0)
        if self.tokens_per_sensor:
            rows = torch.as_tensor(sensor_row).expand(B)
            x = torch.cat([x[:, :c], self.sensor_tokens[rows], x[:, c:]], 1)
        if self.f["pre_norm"]:
            x = self.pre_norm(x)
        for b in self.blocks:
            x = b(x)
        x = self.post_norm(x)
        if self.pooling == "cls":
            x = x[:, :1]
        elif self.pooling == "mean":
            x = x[:, c + self.tokens_per_sensor:].mean(1, keepdim=True)
        elif self.pooling == "map":
            x = self.head(x)
        if self.projection:
            x = self.proj(x)
        return x


# The plugin's names -> HF CLIPVisionModel / SiglipVisionModel names (for fixtures in HF layout).
def to_hf(state, clip=True):
    out = {}
    for k, v in state.items():
        n = k
        n = n.replace("cls_token", "embeddings.class_embedding")
        n = n.replace("patch_embed.", "embeddings.patch_embedding.")
        if n == "pos_embed":
            n = "embeddings.position_embedding.weight"
        n = n.replace("pre_norm.", "pre_layrnorm.").replace("post_norm.", "post_layernorm.")
        if n.startswith("blocks."):
            n = "encoder.layers." + n[len("blocks."):]
            n = n.replace(".attn.proj.", ".self_attn.out_proj.")
            for p in "qkv":
                n = n.replace(f".attn.{p}.", f".self_attn.{p}_proj.")
            n = n.replace(".norm1.", ".layer_norm1.").replace(".norm2.", ".layer_norm2.")
        if n.startswith("proj.") and clip:
            out["visual_projection." + n[len("proj."):]] = v
            continue
        out["vision_model." + n] = v
    return out

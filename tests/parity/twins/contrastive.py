"""PyTorch twins of the contrastive objectives (sdk/include/vtla/train/contrastive.hpp), written
from their definitions: CLIP's symmetric InfoNCE (open_clip), SigLIP's sigmoid loss, the OmniVTLA
tri-modal loss and AnyTouch's cross-sensor matching BCE. Plain torch, no SDK code."""
import torch
import torch.nn.functional as F


def _norm(x):
    return F.normalize(x, p=2, dim=1)


def info_nce(a, b, logit_scale):
    logits = logit_scale.exp() * _norm(a) @ _norm(b).t()
    return F.cross_entropy(logits, torch.arange(a.shape[0]))


def clip_loss(a, b, logit_scale):
    return (info_nce(a, b, logit_scale) + info_nce(b, a, logit_scale)) / 2


def siglip_loss(a, b, t_prime, bias):
    n = a.shape[0]
    logits = t_prime.exp() * _norm(a) @ _norm(b).t() + bias
    z = 2 * torch.eye(n) - 1
    return -F.logsigmoid(z * logits).sum() / n


def trimodal_loss(v, l, t, logit_scale, a_vl=0.2, a_vt=1.0, a_tl=1.0):
    return (a_vl * (info_nce(v, l, logit_scale) + info_nce(l, v, logit_scale)) / 2
            + a_vt * (info_nce(v, t, logit_scale) + info_nce(t, v, logit_scale)) / 2
            + a_tl * (info_nce(t, l, logit_scale) + info_nce(l, t, logit_scale)) / 2)


def cross_sensor_bce(anchor, candidate, labels, weight, bias):
    logits = F.linear(_norm(anchor) * _norm(candidate), weight, bias).squeeze(1)
    return F.binary_cross_entropy_with_logits(logits, labels)

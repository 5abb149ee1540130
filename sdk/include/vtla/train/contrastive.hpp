#pragma once
// Contrastive objectives for representation learning (docs/representations.md): CLIP's symmetric
// InfoNCE, SigLIP's pairwise sigmoid loss, the OmniVTLA tri-modal alignment loss built from
// CLIP's, and AnyTouch's cross-sensor matching BCE. Every function L2-normalises the features it
// is given (rows of [N, D]), so callers pass raw encoder outputs; row i of each input is one
// sample (an image with its caption, a tactile frame with its video frame and object text).
#include <string>

#include <torch/nn/modules/linear.h>
#include <torch/types.h>

#include "vtla/export.hpp"

namespace vtla::train {

class ProcessGroup;

// CLIP's temperature: logit scale s' with s = exp(s') multiplying cosine similarities; initialised
// to ln(1/0.07) and clamped to [0, ln 100] after every optimiser step (open_clip).
inline constexpr double kClipLogitScaleInit = 2.6592600369327779;  // ln(1/0.07)
inline constexpr double kClipLogitScaleMax = 4.6051701859880914;   // ln(100)
// SigLIP's temperature t' (t = exp(t')) and bias b: initialised to ln 10 and -10.
inline constexpr double kSiglipTemperatureInit = 2.3025850929940457;  // ln(10)
inline constexpr double kSiglipBiasInit = -10.0;

// One InfoNCE direction: cross-entropy of exp(logit_scale) * norm(a) norm(b)^T against the
// diagonal (a_i's positive is b_i), averaged over the N rows.
VTLA_API torch::Tensor info_nce(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& logit_scale);
// CLIP: (info_nce(a, b) + info_nce(b, a)) / 2. `logit_scale` is a 0-d tensor (the parameter s').
VTLA_API torch::Tensor clip_loss(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& logit_scale);
// SigLIP: -sum_ij log_sigmoid(z_ij (exp(t') norm(a_i).norm(b_j) + bias)) / N, z = +1 on i == j and
// -1 elsewhere. `t_prime` and `bias` are 0-d tensors.
VTLA_API torch::Tensor siglip_loss(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& t_prime,
                                   const torch::Tensor& bias);

// The tri-modal loss's weights; the defaults are AnyTouch's released script values.
struct VTLA_API TriModalWeights {
  double vision_language = 0.2;  // alpha_VL
  double vision_touch = 1.0;     // alpha_VT
  double touch_language = 1.0;   // alpha_TL
};
// alpha_VL (L_V->L + L_L->V)/2 + alpha_VT (L_V->T + L_T->V)/2 + alpha_TL (L_T->L + L_L->T)/2, each
// direction an info_nce with the one shared logit scale (the OmniVTLA paper's equation; AnyTouch's
// released code leaves the touch-language term unhalved).
VTLA_API torch::Tensor trimodal_loss(const torch::Tensor& vision, const torch::Tensor& language, const torch::Tensor& touch,
                                     const torch::Tensor& logit_scale, const TriModalWeights& weights = {});

// Cross-sensor matching: head(norm(anchor) * norm(candidate)) is the logit that the candidate is
// the same object touched by another sensor; binary cross-entropy with logits against `labels`
// ([N], 1 for a positive pair, 0 for another object), averaged over the N pairs. `head` is
// Linear(D, 1).
VTLA_API torch::Tensor cross_sensor_bce(const torch::Tensor& anchor, const torch::Tensor& candidate,
                                        const torch::Tensor& labels, torch::nn::Linear& head);

// Data parallel (open_clip's gather): every rank's [N, D] features in rank order, so each rank
// computes the loss over the global batch of world x N. The other ranks' rows are copies without
// gradient; the local rows keep theirs, multiplied by the world size in the backward pass, so that
// the trainer's gradient average over the ranks (GradientBuckets::average) gives every parameter,
// before the gather (an encoder) and after it (a temperature), the gradient of the 1-process step
// on the global batch. N and D must be equal on all ranks; `what` names the call in errors.
VTLA_API torch::Tensor gather_features(const torch::Tensor& local, ProcessGroup& group, const std::string& what);

// Clamps CLIP's logit scale into [0, ln 100] in place, without recording the operation for autograd.
VTLA_API void clamp_logit_scale_(torch::Tensor& logit_scale);

}  // namespace vtla::train

// Contrastive objectives (vtla/train/contrastive.hpp).
#include "vtla/train/contrastive.hpp"

#include <torch/torch.h>

#include "vtla/core/error.hpp"
#include "vtla/train/process_group.hpp"

namespace vtla::train {

namespace {

namespace F = torch::nn::functional;

std::string shape_of(const torch::Tensor& t) { return shape_string(t.sizes().vec()); }

// Both [N, D] with the same N and D (a pair of towers' outputs for the same N samples).
void check_pair(const char* what, const torch::Tensor& a, const torch::Tensor& b) {
  if (a.dim() != 2 || b.dim() != 2 || a.size(0) != b.size(0) || a.size(1) != b.size(1) || a.size(0) == 0)
    throw Error(what, "expected two [N, D] feature batches of the same shape with N > 0, got " + shape_of(a) + " and " +
                          shape_of(b));
}

void check_scalar(const char* what, const char* name, const torch::Tensor& t) {
  if (t.numel() != 1) throw Error(what, std::string(name) + " must hold one value, got shape " + shape_of(t));
}

torch::Tensor normalized(const torch::Tensor& x) { return F::normalize(x, F::NormalizeFuncOptions().p(2).dim(1)); }

torch::Tensor diagonal_targets(const torch::Tensor& x) {
  return torch::arange(x.size(0), torch::TensorOptions().dtype(torch::kLong).device(x.device()));
}

// exp(logit_scale) * norm(a) norm(b)^T: [N, N] scaled cosine similarities.
torch::Tensor similarity_logits(const char* what, const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& logit_scale) {
  check_pair(what, a, b);
  check_scalar(what, "logit_scale", logit_scale);
  return logit_scale.reshape({}).exp() * torch::matmul(normalized(a), normalized(b).t());
}

}  // namespace

torch::Tensor info_nce(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& logit_scale) {
  return F::cross_entropy(similarity_logits("info_nce", a, b, logit_scale), diagonal_targets(a));
}

torch::Tensor clip_loss(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& logit_scale) {
  // One similarity matrix serves both directions (its transpose is b against a).
  const torch::Tensor logits = similarity_logits("clip_loss", a, b, logit_scale);
  const torch::Tensor targets = diagonal_targets(a);
  return (F::cross_entropy(logits, targets) + F::cross_entropy(logits.t(), targets)) / 2;
}

torch::Tensor siglip_loss(const torch::Tensor& a, const torch::Tensor& b, const torch::Tensor& t_prime,
                          const torch::Tensor& bias) {
  check_scalar("siglip_loss", "bias", bias);
  const int64_t n = a.size(0);
  const torch::Tensor logits = similarity_logits("siglip_loss", a, b, t_prime) + bias.reshape({});
  const torch::Tensor signs = 2 * torch::eye(n, logits.options()) - 1;  // +1 on the diagonal, -1 elsewhere
  return -F::logsigmoid(signs * logits).sum() / static_cast<double>(n);
}

torch::Tensor trimodal_loss(const torch::Tensor& vision, const torch::Tensor& language, const torch::Tensor& touch,
                            const torch::Tensor& logit_scale, const TriModalWeights& w) {
  check_pair("trimodal_loss (vision, language)", vision, language);
  check_pair("trimodal_loss (vision, touch)", vision, touch);
  return w.vision_language * clip_loss(vision, language, logit_scale) + w.vision_touch * clip_loss(vision, touch, logit_scale) +
         w.touch_language * clip_loss(touch, language, logit_scale);
}

torch::Tensor cross_sensor_bce(const torch::Tensor& anchor, const torch::Tensor& candidate, const torch::Tensor& labels,
                               torch::nn::Linear& head) {
  check_pair("cross_sensor_bce", anchor, candidate);
  if (labels.dim() != 1 || labels.size(0) != anchor.size(0))
    throw Error("cross_sensor_bce", "labels must be [" + std::to_string(anchor.size(0)) + "], got " + shape_of(labels));
  if (head->weight.size(0) != 1 || head->weight.size(1) != anchor.size(1))
    throw Error("cross_sensor_bce", "head must be Linear(" + std::to_string(anchor.size(1)) + ", 1), got weight " +
                                        shape_of(head->weight));
  const torch::Tensor logits = head->forward(normalized(anchor) * normalized(candidate)).squeeze(1);
  return F::binary_cross_entropy_with_logits(logits, labels.to(logits.dtype()));
}

namespace {

// Identity forward, gradient times `scale` backward.
struct ScaleGradient : torch::autograd::Function<ScaleGradient> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x, double scale) {
    ctx->saved_data["scale"] = scale;
    return x.clone();
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx, torch::autograd::variable_list grad) {
    // One gradient per forward argument: `scale` is a number, so it gets none (an undefined tensor).
    return {grad[0] * ctx->saved_data["scale"].toDouble(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor gather_features(const torch::Tensor& local, ProcessGroup& group, const std::string& what) {
  if (local.dim() != 2) throw Error(what, "expected [N, D] features, got " + shape_of(local));
  const int64_t world = group.world(), rank = group.rank(), n = local.size(0);
  // The shapes first: a rank with another N or D would make the sum below mix rows. Every rank
  // sees the same sum, which equals world x its own shape on all of them only when all agree.
  std::vector<torch::Tensor> shape = {torch::tensor(local.sizes().vec(), torch::kDouble)};
  group.allreduce_sum(shape, what + " (shapes)");
  if (!shape[0].equal(torch::tensor(local.sizes().vec(), torch::kDouble) * world))
    throw Error(what, "ranks hold features of different shapes (this rank " + shape_of(local) + ")");
  // Each rank writes its rows into its slot of a zero tensor; the sum over ranks fills them all.
  std::vector<torch::Tensor> all = {torch::zeros({world * n, local.size(1)}, local.options().requires_grad(false))};
  all[0].narrow(0, rank * n, n).copy_(local.detach());
  group.allreduce_sum(all, what);
  std::vector<torch::Tensor> parts;
  if (rank > 0) parts.push_back(all[0].narrow(0, 0, rank * n));
  parts.push_back(ScaleGradient::apply(local, static_cast<double>(world)));
  if (rank + 1 < world) parts.push_back(all[0].narrow(0, (rank + 1) * n, (world - rank - 1) * n));
  return torch::cat(parts, 0);
}

void clamp_logit_scale_(torch::Tensor& logit_scale) {
  torch::NoGradGuard no_grad;
  logit_scale.clamp_(0.0, kClipLogitScaleMax);
}

}  // namespace vtla::train

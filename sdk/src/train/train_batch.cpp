// EpisodeBatch -> Observation + action chunks, with camera augmentation (train_batch.hpp).
#include "vtla/train/train_batch.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "vtla/core/error.hpp"
#include "vtla/train/augment.hpp"
#include "train/seed_mix.hpp"

namespace vtla::train {

namespace {

// The dataset array a policy key reads ("images/base" -> base_rgb, ...): one of the two set, or
// neither when the data lacks it.
struct Source {
  const ByteArray* bytes = nullptr;
  const FloatArray* floats = nullptr;
};

Source source_of(const EpisodeBatch& b, const std::string& key) {
  Source r;
  if (key == "images/base") r.bytes = b.base_rgb.empty() ? nullptr : &b.base_rgb;
  else if (key == "images/wrist") r.bytes = b.wrist_rgb.empty() ? nullptr : &b.wrist_rgb;
  else if (key == "state") r.floats = &b.state;
  else if (key.rfind("tactile/", 0) == 0) {
    const auto it = b.tactile.find(key.substr(8));
    if (it != b.tactile.end()) r.floats = &it->second;
  }
  return r;
}

std::string what_it_has(const EpisodeBatch& b) {
  std::string s = "state";
  if (!b.base_rgb.empty()) s += ", images/base";
  if (!b.wrist_rgb.empty()) s += ", images/wrist";
  for (const auto& [g, a] : b.tactile) s += ", tactile/" + g;
  return s;
}

}  // namespace

TrainBatch make_train_batch(const EpisodeBatch& b, const std::vector<ObservationKey>& keys, const AugmentSpec* augment,
                            uint64_t seed, int64_t first_position) {
  const int64_t B = b.actions.shape.at(0);
  if (b.state.shape.size() != 3 || b.state.shape[1] < 1)
    throw Error("training batch", "state is " + shape_string(b.state.shape) + ", expected [B, n_obs_steps, S]");
  // One observation step: [B, ...] tensors; more: [B, T, ...] (Policy::history()).
  const int64_t T = b.state.shape[1];
  const std::vector<int64_t> lead = T == 1 ? std::vector<int64_t>{B} : std::vector<int64_t>{B, T};
  TrainBatch out;
  out.size = B;
  for (size_t key_index = 0; key_index < keys.size(); ++key_index) {
    const ObservationKey& k = keys[key_index];
    const auto src = source_of(b, k.key);
    if (!src.bytes && !src.floats)
      throw Error("training batch", "the policy reads '" + k.key + "'; the data has " + what_it_has(b));
    std::vector<int64_t> shape = lead;
    if (k.key.rfind("images/", 0) == 0) {
      const ByteArray& a = *src.bytes;  // [B, T, H, W, 3]
      const int64_t H = a.shape[2], W = a.shape[3];
      shape.insert(shape.end(), {H, W, 3});
      torch::Tensor t = torch::empty(shape, torch::kUInt8);
      const size_t n = static_cast<size_t>(H * W * 3);
      const bool wrist = augment && std::find(augment->wrist_cameras.begin(), augment->wrist_cameras.end(), k.key) != augment->wrist_cameras.end();
      for (int64_t i = 0; i < B; ++i) {
        // One draw per (sample, camera), applied to each of its T steps: one consistent view.
        std::mt19937_64 rng(detail::mix(seed, static_cast<uint64_t>(first_position + i), key_index));
        const AugmentDraw draw = augment ? draw_augmentation(*augment, wrist, rng) : AugmentDraw{};
        for (int64_t s = 0; s < T; ++s) {
          const size_t at = static_cast<size_t>(i * T + s) * n;
          const uint8_t* from = a.data.data() + at;
          uint8_t* to = t.data_ptr<uint8_t>() + at;
          if (augment) augment_image(from, static_cast<int>(H), static_cast<int>(W), draw, to);
          else std::copy_n(from, n, to);
        }
      }
      out.obs.images[k.key] = t;
      continue;
    }
    const FloatArray& a = *src.floats;  // [B, T, ...]
    shape.insert(shape.end(), a.shape.begin() + 2, a.shape.end());
    torch::Tensor t = torch::from_blob(const_cast<float*>(a.data.data()), shape, torch::kFloat32).clone();
    if (k.key == "state") out.obs.state = t;
    else out.obs.tactile[k.key] = t;
  }
  out.obs.prompt = b.prompts;
  out.actions = torch::from_blob(const_cast<float*>(b.actions.data.data()), b.actions.shape, torch::kFloat32).clone();
  return out;
}

void check_dataset_fits(const EpisodeDataset& dataset, const std::string& path, const std::vector<ObservationKey>& keys,
                        int64_t action_dim) {
  // Every number must be finite (checked first: re-basing a chunk would trip over a NaN with a
  // message that names no file): a NaN in a demonstration would poison the statistics and the loss.
  for (size_t e = 0; e < dataset.demos().size(); ++e) {
    const Episode& ep = dataset.episode(e);
    auto check = [&](const FloatArray& a, const std::string& what) {
      const int64_t row = a.row_size();
      for (size_t i = 0; i < a.data.size(); ++i)
        if (!std::isfinite(a.data[i]))
          throw Error(path + ":/data/" + dataset.demos()[e] + "/" + what,
                      "holds a non-finite value (" + std::to_string(a.data[i]) + ") at step " + std::to_string(static_cast<int64_t>(i) / row));
    };
    check(ep.actions, "actions");
    check(ep.state, "obs/state");
    if (!ep.robot_q.empty()) check(ep.robot_q, "obs/robot_q");
    for (const auto& [g, a] : ep.tactile) check(a, "obs/tactile/" + g);
  }
  const EpisodeBatch b = dataset.get_batch({0});
  for (const ObservationKey& k : keys) {
    const auto src = source_of(b, k.key);
    if (!src.bytes && !src.floats)
      throw Error(path, "the policy reads '" + k.key + "'; the demonstrations have " + what_it_has(b) +
                            " (a file recorded for another task or effector?)");
    const std::vector<int64_t>& s = src.bytes ? src.bytes->shape : src.floats->shape;  // [1, n_obs, ...]
    const std::vector<int64_t> per_step(s.begin() + 2, s.end());
    if (per_step != k.shape)
      throw Error(path, "'" + k.key + "' is " + shape_string(per_step) + " per step; the policy expects " + shape_string(k.shape));
  }
  const int64_t A = b.actions.shape.at(2);
  if (A != action_dim)
    throw Error(path, "actions are " + std::to_string(A) + "-D; the policy's effector has " + std::to_string(action_dim) + "-D actions");
}

}  // namespace vtla::train

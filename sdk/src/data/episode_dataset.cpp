// EpisodeDataset: (episode, t) samples with observation history and padded action chunks.
#include "vtla/data/episode_dataset.hpp"

#include <algorithm>
#include <cstring>

#include "vtla/core/error.hpp"
#include "vtla/data/chunk_frames.hpp"

namespace vtla {

namespace {

// Copies rows `idx` (indices into the leading axis of `src`) into a new array [idx.size(), ...].
template <typename T>
Array<T> gather_rows(const Array<T>& src, const std::vector<int64_t>& idx) {
  Array<T> out;
  if (src.empty()) return out;
  out.shape = src.shape;
  out.shape[0] = static_cast<int64_t>(idx.size());
  const int64_t row = src.row_size();
  out.data.resize(static_cast<size_t>(row) * idx.size());
  for (size_t i = 0; i < idx.size(); ++i)
    std::copy_n(src.row(idx[i]), row, out.data.data() + static_cast<int64_t>(i) * row);
  return out;
}

// Stacks same-shaped arrays along a new leading axis.
template <typename T, typename Get>
Array<T> stack(size_t n, Get get) {
  Array<T> out;
  const Array<T>& first = get(0);
  if (first.empty()) return out;
  out.shape.push_back(static_cast<int64_t>(n));
  out.shape.insert(out.shape.end(), first.shape.begin(), first.shape.end());
  out.data.reserve(first.data.size() * n);
  for (size_t i = 0; i < n; ++i) {
    const Array<T>& a = get(i);
    out.data.insert(out.data.end(), a.data.begin(), a.data.end());
  }
  return out;
}

std::vector<int64_t> tail_shape(const std::vector<int64_t>& s) { return s.empty() ? s : std::vector<int64_t>(s.begin() + 1, s.end()); }

}  // namespace

EpisodeDataset::EpisodeDataset(const std::string& path, EpisodeDatasetOptions options)
    : path_(path), options_(std::move(options)) {
  if (options_.n_obs_steps < 1) throw Error(path, "n_obs_steps must be >= 1");
  if (options_.horizon < 1) throw Error(path, "horizon must be >= 1");
  rebase_ = options_.effector && chunk_frame(*options_.effector) != ChunkFrame::Absolute;
  EpisodeReader reader(path);
  names_ = options_.demos.empty() ? reader.demos() : options_.demos;
  if (names_.empty()) throw Error(path, "no demos to load");
  for (const std::string& name : names_) {
    Episode ep = reader.read(name, options_.load_images);
    if (!episodes_.empty()) {
      // Batches stack samples from different episodes, so every per-step shape must agree.
      const Episode& ref = episodes_.front();
      auto check = [&](const std::vector<int64_t>& a, const std::vector<int64_t>& b, const std::string& what) {
        if (tail_shape(a) != tail_shape(b))
          throw Error(path + ":/data/" + name, what + " per-step shape " + shape_string(tail_shape(a)) + " differs from " +
                                                   names_.front() + "'s " + shape_string(tail_shape(b)));
      };
      check(ep.state.shape, ref.state.shape, "obs/state");
      check(ep.actions.shape, ref.actions.shape, "actions");
      check(ep.base_rgb.shape, ref.base_rgb.shape, "obs/base_rgb");
      check(ep.wrist_rgb.shape, ref.wrist_rgb.shape, "obs/wrist_rgb");
      if (ep.tactile.size() != ref.tactile.size())
        throw Error(path + ":/data/" + name, "tactile groups differ from " + names_.front() + "'s");
      for (const auto& [g, a] : ref.tactile) {
        auto it = ep.tactile.find(g);
        if (it == ep.tactile.end()) throw Error(path + ":/data/" + name, "missing tactile group '" + g + "'");
        check(it->second.shape, a.shape, "obs/tactile/" + g);
      }
    }
    if (rebase_) check_rebase(ep, name);
    const int64_t e = static_cast<int64_t>(episodes_.size());
    for (int64_t t = 0; t < ep.length(); ++t) index_.emplace_back(e, t);
    episodes_.push_back(std::move(ep));
  }
}

std::pair<int64_t, int64_t> EpisodeDataset::locate(size_t i) const {
  if (i >= index_.size())
    throw Error(path_, "sample index " + std::to_string(i) + " out of range (size " + std::to_string(index_.size()) + ")");
  return index_[i];
}

EpisodeSample EpisodeDataset::get(size_t i) const {
  const auto [e, t] = locate(i);
  const Episode& ep = episodes_[static_cast<size_t>(e)];
  const int64_t T = ep.length();
  EpisodeSample s;
  s.episode = e;
  s.t = t;
  s.prompt = ep.attrs.prompt;

  // History t-n+1 .. t, clamped at 0 (the first frame repeats before the episode starts).
  const int64_t n = options_.n_obs_steps;
  std::vector<int64_t> obs_idx(static_cast<size_t>(n));
  s.obs_is_pad.resize(static_cast<size_t>(n));
  for (int64_t k = 0; k < n; ++k) {
    const int64_t src = t - (n - 1) + k;
    obs_idx[static_cast<size_t>(k)] = std::max<int64_t>(src, 0);
    s.obs_is_pad[static_cast<size_t>(k)] = src < 0 ? 1 : 0;
  }
  s.state = gather_rows(ep.state, obs_idx);
  s.base_rgb = gather_rows(ep.base_rgb, obs_idx);
  s.wrist_rgb = gather_rows(ep.wrist_rgb, obs_idx);
  for (const auto& [g, a] : ep.tactile) s.tactile[g] = gather_rows(a, obs_idx);

  // Chunk t .. t+H-1, clamped at T-1 (the last action repeats after the episode ends).
  const int64_t H = options_.horizon;
  std::vector<int64_t> act_idx(static_cast<size_t>(H));
  s.action_is_pad.resize(static_cast<size_t>(H));
  for (int64_t k = 0; k < H; ++k) {
    const int64_t src = t + k;
    act_idx[static_cast<size_t>(k)] = std::min<int64_t>(src, T - 1);
    s.action_is_pad[static_cast<size_t>(k)] = src >= T ? 1 : 0;
  }
  s.actions = gather_rows(ep.actions, act_idx);
  if (rebase_) rebase(ep, act_idx, s.actions);
  return s;
}

void EpisodeDataset::check_rebase(const Episode& ep, const std::string& name) const {
  const EndEffector& eef = *options_.effector;
  const std::string where = path_ + ":/data/" + name;
  const int64_t q = eef.arm_chain().dof() + static_cast<int64_t>(eef.effector_joint_names().size());
  if (ep.robot_q.empty())
    throw Error(where, std::string("has no obs/robot_q: re-basing action chunks into the effector's '") +
                           chunk_frame_name(chunk_frame(eef)) + "' frame needs the recorded joints (record the "
                           "demonstrations again with `vtla datagen demos`)");
  if (ep.robot_q.shape[1] != q)
    throw Error(where + "/obs/robot_q", "has " + std::to_string(ep.robot_q.shape[1]) + " joints per step; the effector has " +
                                           std::to_string(q));
  if (ep.actions.shape[1] != eef.action_space().dim)
    throw Error(where + "/actions", "has " + std::to_string(ep.actions.shape[1]) + " dims per step; the effector's actions have " +
                                        std::to_string(eef.action_space().dim));
}

void EpisodeDataset::rebase(const Episode& ep, const std::vector<int64_t>& steps, FloatArray& actions) const {
  const EndEffector& eef = *options_.effector;
  const int64_t H = static_cast<int64_t>(steps.size()), A = actions.shape[1], Q = ep.robot_q.shape[1];
  Eigen::MatrixXd recorded(H, A);
  std::vector<RobotState> states;
  states.reserve(steps.size());
  for (int64_t k = 0; k < H; ++k) {
    for (int64_t j = 0; j < A; ++j) recorded(k, j) = actions.data[static_cast<size_t>(k * A + j)];
    states.push_back(robot_state_from_q(eef, ep.robot_q.row(steps[static_cast<size_t>(k)]), Q));
  }
  const Eigen::MatrixXd out = rebase_chunk(eef, recorded, states);
  for (int64_t k = 0; k < H; ++k)
    for (int64_t j = 0; j < A; ++j) actions.data[static_cast<size_t>(k * A + j)] = static_cast<float>(out(k, j));
}

EpisodeBatch EpisodeDataset::get_batch(const std::vector<size_t>& indices) const {
  if (indices.empty()) throw Error(path_, "get_batch() needs at least one index");
  std::vector<EpisodeSample> samples;
  samples.reserve(indices.size());
  for (size_t i : indices) samples.push_back(get(i));
  const size_t B = samples.size();
  EpisodeBatch b;
  b.indices = indices;
  b.state = stack<float>(B, [&](size_t i) -> const FloatArray& { return samples[i].state; });
  b.actions = stack<float>(B, [&](size_t i) -> const FloatArray& { return samples[i].actions; });
  b.base_rgb = stack<uint8_t>(B, [&](size_t i) -> const ByteArray& { return samples[i].base_rgb; });
  b.wrist_rgb = stack<uint8_t>(B, [&](size_t i) -> const ByteArray& { return samples[i].wrist_rgb; });
  for (const auto& kv : samples[0].tactile) {
    const std::string& g = kv.first;
    b.tactile[g] = stack<float>(B, [&](size_t i) -> const FloatArray& { return samples[i].tactile.at(g); });
  }
  std::vector<ByteArray> obs_pad(B), act_pad(B);
  for (size_t i = 0; i < B; ++i) {
    obs_pad[i] = ByteArray({static_cast<int64_t>(samples[i].obs_is_pad.size())}, samples[i].obs_is_pad);
    act_pad[i] = ByteArray({static_cast<int64_t>(samples[i].action_is_pad.size())}, samples[i].action_is_pad);
  }
  b.obs_is_pad = stack<uint8_t>(B, [&](size_t i) -> const ByteArray& { return obs_pad[i]; });
  b.action_is_pad = stack<uint8_t>(B, [&](size_t i) -> const ByteArray& { return act_pad[i]; });
  for (const auto& s : samples) b.prompts.push_back(s.prompt);
  return b;
}

NormStats EpisodeDataset::compute_stats() const {
  const Episode& ref = episodes_.front();
  StatsAccumulator st(static_cast<size_t>(ref.state.shape[1]));
  StatsAccumulator ac(static_cast<size_t>(ref.actions.shape[1]));
  for (const Episode& ep : episodes_)
    for (int64_t t = 0; t < ep.length(); ++t) {
      st.add(ep.state.row(t));
      if (!rebase_) ac.add(ep.actions.row(t));
    }
  if (rebase_)  // the non-padded steps of every chunk, as get() re-bases them (no images copied)
    for (const Episode& ep : episodes_)
      for (int64_t t = 0; t < ep.length(); ++t) {
        std::vector<int64_t> steps;
        for (int64_t k = t; k < std::min(ep.length(), t + options_.horizon); ++k) steps.push_back(k);
        FloatArray chunk = gather_rows(ep.actions, steps);
        rebase(ep, steps, chunk);
        for (size_t k = 0; k < steps.size(); ++k) ac.add(chunk.row(static_cast<int64_t>(k)));
      }
  NormStats s;
  s.state = st.finish();
  s.actions = ac.finish();
  s.count = ac.count();
  return s;
}

}  // namespace vtla

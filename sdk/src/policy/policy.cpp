#include "vtla/policy/policy.hpp"

#include <chrono>
#include <cmath>
#include <functional>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include "policy/policy_impl.hpp"
#include "vtla/core/action_head.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/registry.hpp"
#include "policy/weight_sources.hpp"
#include "vtla/policy/pretrained_weights.hpp"

namespace vtla {

namespace {

constexpr double kStdEps = 1e-6;  // pi0's z-score: (x - mean) / (std + 1e-6)

torch::Tensor vec(const std::vector<float>& v) { return torch::tensor(v, torch::kFloat32); }

// Appends the time since the last mark to ActOptions::timings (a no-op without one).
class StageClock {
 public:
  explicit StageClock(std::vector<StageTime>* out) : out_(out), last_(std::chrono::steady_clock::now()) {}
  void mark(const std::string& stage) {
    if (!out_) return;
    const auto now = std::chrono::steady_clock::now();
    out_->push_back({stage, std::chrono::duration<double, std::milli>(now - last_).count()});
    last_ = now;
  }

 private:
  std::vector<StageTime>* out_;
  std::chrono::steady_clock::time_point last_;
};

// "encoder.0 encoder.vit": the stage name of a composed module.
std::string stage_name(const Composition& c, const std::string& kind, size_t index) {
  size_t seen = 0;
  for (const ModuleInfo& m : c.modules())
    if (m.kind == kind && seen++ == index) return kind + (kind == "encoder" ? "." + std::to_string(index) : "") + " " + m.type;
  return kind;
}

// A history observation's [B,T,...] tensors as [B*T,...] (prompts and image masks repeated per
// step), so the encoders see each step as one batch element.
Observation flatten_history(const Observation& raw, int64_t T) {
  Observation out;
  int64_t batch = -1;
  auto flat = [&](const std::string& key, const torch::Tensor& t) -> torch::Tensor {
    if (!t.defined()) return t;
    if (t.dim() < 2 || t.size(1) != T)
      throw Error("observation", "'" + key + "': the policy reads " + std::to_string(T) +
                                     " observation steps (policy.observation.history), so [B," + std::to_string(T) +
                                     ",...] oldest first; got " + shape_string(shape_of(t)));
    if (batch < 0) batch = t.size(0);
    else if (t.size(0) != batch)
      throw Error("observation", "'" + key + "' has batch " + std::to_string(t.size(0)) + ", other keys have " + std::to_string(batch));
    std::vector<int64_t> shape = {t.size(0) * T};
    shape.insert(shape.end(), t.sizes().begin() + 2, t.sizes().end());
    return t.reshape(shape);
  };
  for (const auto& [k, v] : raw.images) out.images[k] = flat(k, v);
  for (const auto& [k, v] : raw.tactile) out.tactile[k] = flat(k, v);
  out.state = flat("state", raw.state);
  for (const auto& [k, m] : raw.image_masks) out.image_masks[k] = m.repeat_interleave(T);
  for (const std::string& p : raw.prompt) out.prompt.insert(out.prompt.end(), static_cast<size_t>(T), p);
  return out;
}

// Encoder outputs over [B*T] elements -> one group per (step, encoder), step-major, oldest first:
// what a fusion taking T steps reads (Diffusion Policy's order: all features of step 0, then 1).
std::vector<Tokens> groups_by_step(const std::vector<Tokens>& groups, int64_t T) {
  std::vector<Tokens> out;
  for (int64_t t = 0; t < T; ++t)
    for (const Tokens& g : groups) {
      const int64_t B = g.batch() / T, L = g.length(), W = g.width();
      Tokens s;
      s.x = g.x.reshape({B, T, L, W}).select(1, t);
      if (g.valid.defined()) s.valid = g.valid.reshape({B, T, L}).select(1, t);
      s.ar = g.ar;
      s.source = g.source + " (step t-" + std::to_string(T - 1 - t) + ")";
      out.push_back(std::move(s));
    }
  return out;
}

// Loads every recorded `init:` source into its module.
void load_init_sources(Composition& c, const std::string& weights_dir) {
  for (const InitSource& src : c.init_sources()) {
    const std::string file = detail::init_file(src, weights_dir);
    if (file.empty()) continue;  // scratch
    TensorMap tensors = detail::load_init(src, file);
    try {
      if (src.block.rfind("policy.encoders.", 0) == 0) {
        auto& enc = c.encoders().at(std::stoul(src.block.substr(std::string("policy.encoders.").size())));
        load_pretrained_encoder(*enc, std::move(tensors), "init '" + src.init.as_string() + "'", src.prefix);
      } else if (src.block == "policy.fusion") {
        c.fusion()->load_state_dict(tensors, src.prefix.empty());
      } else if (src.block == "policy.action_head") {
        c.action_head()->load_state_dict(tensors, src.prefix.empty());
      } else {
        throw Error("init: is not supported on " + src.block);
      }
    } catch (const Error& e) {
      throw e.with_context(src.init.loc().str() + ": " + src.block + ": loading " + file);
    }
  }
}

}  // namespace

ConfigNode load_variant(const std::string& path, const std::string& scale, const std::vector<std::string>& overrides) {
  return expand_presets(load_config(path, overrides, scale));
}

Policy::Policy(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Policy::Policy(Policy&&) noexcept = default;
Policy& Policy::operator=(Policy&&) noexcept = default;
Policy::~Policy() = default;

Policy Policy::from_config(const std::string& path, PluginRegistry& registry, const PolicyOptions& options) {
  try {
    return from_node(load_variant(path, options.scale, options.overrides), registry, options);
  } catch (const Error& e) {
    if (std::string(e.what()).find(path) != std::string::npos) throw;
    throw e.with_context(path);
  }
}

Policy Policy::from_node(const ConfigNode& config, PluginRegistry& registry, const PolicyOptions& options) {
  auto impl = std::make_unique<Impl>();
  ComposeOptions co;
  co.meta = options.meta;
  co.random_init = true;  // scratch blocks start random; loaded sources overwrite theirs
  const ConfigNode expanded = expand_presets(config);
  apply_runtime(runtime_options(expanded));  // before composing: random init runs on these threads
  impl->composition = Composition::compose(expanded, registry, co);
  Composition& c = impl->composition;
  if (!c.fusion() || !c.action_head())
    throw Error("policy", "a Policy needs policy.fusion and policy.action_head (this config composes only " +
                              std::to_string(c.modules().size()) + " module(s))");
  impl->config = c.checked_config();
  const ConfigNode& policy = impl->config.at("policy");
  impl->spec = detail::ObservationSpec::from_config(policy.at("observation"));
  std::vector<detail::KeyRead> reads;
  for (size_t i = 0; i < c.encoders().size(); ++i) {
    const Encoder& enc = *c.encoders()[i];
    std::vector<std::string> forces;
    for (const auto& k : enc.input_keys()) {
      const TactileForm form = k.rfind("tactile/", 0) == 0 ? enc.tactile_form(k) : TactileForm::Image;
      if (form == TactileForm::Forces) {
        // The declared group gives the taxel count and pad order the forces are checked against.
        if (!impl->spec.find_tactile(k)) {
          const ConfigNode& block = policy.at("encoders")[i];
          throw Error(block.loc().str() + ": policy.encoders." + std::to_string(i) + " (" + block.at("type").as_string() +
                      ") reads '" + k + "' as raw forces, but policy.observation.tactile (" +
                      impl->spec.tactile_block().loc().str() + ") does not declare it; add {key: " + k +
                      ", layout: <sensors/....yaml>} so its taxel count and pad order are known");
        }
        forces.push_back(k);
      }
      reads.push_back({k, form});
    }
    impl->forces_keys.push_back(std::move(forces));
  }
  impl->spec.restrict_to(reads);
  {
    // The fusion must be built for the observation history (its input width depends on it).
    const ConfigNode& fusion = policy.at("fusion");
    const int64_t T = impl->spec.history();
    const int64_t takes = fusion.has("history") ? fusion.at("history").as_int() : 1;
    if (takes != T)
      throw Error(fusion.loc().str() + ": policy.fusion (" + fusion.at("type").as_string() + ") takes " + std::to_string(takes) +
                  " observation step(s) but policy.observation.history is " + std::to_string(T) +
                  (fusion.has("history") ? "; set both to the same value (and size the head's conditioning for it)"
                                         : ": this fusion has no history key (fusion.concat has one)"));
  }
  const ConfigNode& head = policy.at("action_head");
  impl->head_state_dim = head.get_int("state_dim", -1);
  impl->meta = options.meta;
  impl->assets = collect_assets(impl->config, registry);
  const int64_t ee_state = c.end_effector()->state_dim();
  const int64_t ee_action = c.end_effector()->action_space().dim;
  if (c.action_head()->action_dim() < ee_action)
    throw Error(head.loc().str() + ": action_head.action_dim " + std::to_string(c.action_head()->action_dim()) +
                " is smaller than the end-effector's action dim " + std::to_string(ee_action));
  if (impl->head_state_dim >= 0 && impl->head_state_dim != 0 && impl->head_state_dim < ee_state)
    throw Error(head.loc().str() + ": action_head.state_dim " + std::to_string(impl->head_state_dim) +
                " is smaller than the end-effector's state dim " + std::to_string(ee_state));
  if (!options.meta && !options.random_init) load_init_sources(c, options.weights_dir);
  return Policy(std::move(impl));
}

const Composition& Policy::composition() const { return impl_->composition; }
const ConfigNode& Policy::config() const { return impl_->config; }
int64_t Policy::action_dim() const { return impl_->composition.end_effector()->action_space().dim; }
int64_t Policy::state_dim() const { return impl_->composition.end_effector()->state_dim(); }
int64_t Policy::horizon() const { return impl_->composition.action_head()->horizon(); }
int64_t Policy::history() const { return impl_->spec.history(); }
const std::optional<NormStats>& Policy::norm_stats() const { return impl_->stats; }

void Policy::set_norm_stats(const NormStats& stats) {
  if (stats.state.dims() != static_cast<size_t>(state_dim()) || stats.actions.dims() != static_cast<size_t>(action_dim()))
    throw Error("norm stats", "state/actions have " + std::to_string(stats.state.dims()) + "/" +
                                  std::to_string(stats.actions.dims()) + " dims; the policy's end-effector has " +
                                  std::to_string(state_dim()) + "/" + std::to_string(action_dim()));
  impl_->stats = stats;
}

std::vector<ObservationKey> Policy::observation_keys() const { return impl_->spec.keys(state_dim()); }

Observation Policy::example_observation(int64_t batch, uint64_t seed, std::vector<RobotState>* robot_states) const {
  Observation o = impl_->spec.example(batch, seed);
  const EndEffector& ee = *impl_->composition.end_effector();
  std::mt19937_64 rng(seed ^ 0x5eedULL);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  torch::Tensor state = torch::empty({batch, state_dim()}, torch::kFloat32);
  for (int64_t b = 0; b < batch; ++b) {
    RobotState rs;
    rs.arm_q = Eigen::VectorXd::Zero(ee.arm_chain().dof());
    for (int i = 0; i < rs.arm_q.size(); ++i) rs.arm_q[i] = u(rng);
    rs.effector_q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ee.effector_joint_names().size()));
    Eigen::VectorXd s = ee.encode_state(rs);
    for (int64_t i = 0; i < state_dim(); ++i) state[b][i] = static_cast<float>(s[i]);
    if (robot_states) robot_states->push_back(rs);
  }
  o.state = state;
  std::string prompt = impl_->spec.default_prompt().empty() ? "pick up the object" : impl_->spec.default_prompt();
  o.prompt.assign(static_cast<size_t>(batch), prompt);
  if (history() == 1) return o;
  // T steps of a robot standing still: other images and forces at each step, the same state.
  std::vector<Observation> steps;
  for (int64_t t = 0; t + 1 < history(); ++t) {
    Observation step = impl_->spec.example(batch, seed + 0x9E3779B9ULL * static_cast<uint64_t>(t + 1));
    step.state = o.state;
    step.prompt = o.prompt;
    steps.push_back(std::move(step));
  }
  steps.push_back(std::move(o));
  return stack_history(steps);
}

torch::Tensor Policy::Impl::normalised_state(const Observation& obs, int64_t ee_state) const {
  if (ee_state == 0) return {};
  if (!obs.state.defined()) throw Error("observation", "missing 'state' [B," + std::to_string(ee_state) + "]");
  const torch::Tensor& s = obs.state;
  if (s.dim() != 2 || s.size(1) != ee_state)
    throw Error("state", "expected [B," + std::to_string(ee_state) + "], got " + shape_string(shape_of(s)));
  torch::Tensor sf = s.to(torch::kFloat32);
  torch::Tensor finite = torch::isfinite(sf);
  if (!finite.all().item<bool>()) {
    auto bad = torch::nonzero(finite.logical_not())[0];
    throw Error("state", "value at [" + std::to_string(bad[0].item<int64_t>()) + "," +
                             std::to_string(bad[1].item<int64_t>()) + "] is not finite (" +
                             std::to_string(sf[bad[0]][bad[1]].item<double>()) + ")");
  }
  if (stats) sf = (sf - vec(stats->state.mean)) / (vec(stats->state.std) + kStdEps);
  return sf;
}

torch::Tensor Policy::Impl::head_state(const torch::Tensor& state) const {
  if (!state.defined() || head_state_dim <= state.size(1)) return state;
  return torch::constant_pad_nd(state, {0, head_state_dim - state.size(1)}, 0.0);
}

detail::PreparedObservation Policy::Impl::prepared(const Observation& raw, torch::Tensor& state) const {
  detail::PreparedObservation p = spec.prepare(raw);
  state = normalised_state(raw, composition.end_effector()->state_dim());
  p.obs.state = state;
  return p;
}

Context Policy::Impl::context(const Observation& raw, torch::Tensor& state, bool use_cache,
                               std::vector<StageTime>* timings) {
  if (meta) throw Error("policy", "built on the meta device for inspection; compose without meta to run it");
  StageClock clock(timings);
  const int64_t T = spec.history();
  const detail::PreparedObservation obs = prepared(T > 1 ? flatten_history(raw, T) : raw, state);
  if (T > 1 && state.defined()) state = state.reshape({-1, T, state.size(1)}).select(1, T - 1);  // the head's: the newest
  clock.mark("prepare");
  std::vector<Tokens> groups;
  const auto& encoders = composition.encoders();
  for (size_t i = 0; i < encoders.size(); ++i) {
    // Each encoder sees its tactile groups in its own form (a view: the tensors are shared).
    Tokens t = forces_keys[i].empty() ? encoders[i]->encode(obs.obs) : encoders[i]->encode(obs.view(forces_keys[i]));
    t.check();
    groups.push_back(std::move(t));
    if (timings) clock.mark(stage_name(composition, "encoder", i));
  }
  if (T > 1) groups = groups_by_step(groups, T);
  Context ctx = composition.fusion()->fuse(groups);
  if (timings) clock.mark(stage_name(composition, "fusion", 0));
  if (!use_cache) {
    // Every step runs the prefix pass again; the first step uses the pass just made, so a
    // k-step sample costs k prefix passes, as a model without a cache would.
    Fusion* fusion = composition.fusion().get();
    auto first = std::make_shared<Context>(ctx);
    ctx.recompute = [fusion, groups, first]() mutable {
      if (first) {
        Context c = *first;
        first.reset();
        return c;
      }
      return fusion->fuse(groups);
    };
  }
  return ctx;
}

Observation Policy::prepare(const Observation& raw) const {
  torch::Tensor state;
  return impl_->prepared(raw, state).obs;
}

Observation Policy::prepare(const Observation& raw, size_t encoder) const {
  if (encoder >= impl_->forces_keys.size())
    throw Error("prepare", "encoder " + std::to_string(encoder) + " out of range: the policy has " +
                               std::to_string(impl_->forces_keys.size()) + " encoders");
  torch::Tensor state;
  return impl_->prepared(raw, state).view(impl_->forces_keys[encoder]);
}

torch::Tensor Policy::predict(const Observation& obs, const ActOptions& options) {
  // Inference mode, not just no-grad: no version counters or autograd metadata on any tensor made
  // here (the result is an inference tensor: read it, copy it; in-place use outside needs .clone()).
  c10::InferenceMode inference;
  torch::Tensor state;
  Context ctx = impl_->context(obs, state, options.use_cache, options.timings);
  StageClock clock(options.timings);
  torch::Generator gen = at::detail::createCPUGenerator(options.seed);
  torch::Tensor a = impl_->composition.action_head()->sample(ctx, impl_->head_state(state), gen, options.steps);
  if (options.timings) clock.mark(stage_name(impl_->composition, "action_head", 0));
  return a.narrow(2, 0, action_dim());
}

torch::Tensor Policy::raw_actions(const torch::Tensor& normalised) const {
  torch::Tensor raw = normalised.to(torch::kFloat64);
  if (impl_->stats) raw = raw * (vec(impl_->stats->actions.std).to(torch::kFloat64) + kStdEps) +
                          vec(impl_->stats->actions.mean).to(torch::kFloat64);
  return raw;
}

ActionChunk Policy::act(const Observation& obs, const std::vector<RobotState>& current, const ActOptions& options) {
  c10::InferenceMode inference;
  ActionChunk chunk;
  chunk.actions = predict(obs, options);
  StageClock clock(options.timings);
  const int64_t B = chunk.actions.size(0), H = chunk.actions.size(1), A = chunk.actions.size(2);
  if (!current.empty() && static_cast<int64_t>(current.size()) != B)
    throw Error("act", std::to_string(current.size()) + " robot states for a batch of " + std::to_string(B));
  torch::Tensor raw = raw_actions(chunk.actions).contiguous();
  const EndEffector& ee = *impl_->composition.end_effector();
  for (int64_t b = 0; b < B; ++b) {
    Eigen::MatrixXd m(H, A);
    const double* p = raw[b].data_ptr<double>();
    for (int64_t h = 0; h < H; ++h)
      for (int64_t j = 0; j < A; ++j) m(h, j) = p[h * A + j];
    RobotState rs;
    if (!current.empty()) {
      rs = current[static_cast<size_t>(b)];
    } else {
      rs.arm_q = Eigen::VectorXd::Zero(ee.arm_chain().dof());
      rs.effector_q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ee.effector_joint_names().size()));
    }
    chunk.commands.push_back(options.solve_ik ? ee.decode(m, rs) : ee.decode_poses(m, rs));
  }
  clock.mark("decode");
  return chunk;
}

torch::Tensor Policy::loss(const Observation& obs, const torch::Tensor& actions, torch::Generator& rng) {
  const int64_t A = action_dim(), H = horizon();
  if (actions.dim() != 3 || actions.size(1) != H || actions.size(2) != A)
    throw Error("actions", "expected [B," + std::to_string(H) + "," + std::to_string(A) + "], got " +
                               shape_string(shape_of(actions)));
  torch::Tensor state;
  Context ctx = impl_->context(obs, state, /*use_cache=*/true, nullptr);
  torch::Tensor a = actions.to(torch::kFloat32);
  if (impl_->stats) a = (a - vec(impl_->stats->actions.mean)) / (vec(impl_->stats->actions.std) + kStdEps);
  const int64_t head_a = impl_->composition.action_head()->action_dim();
  if (head_a > A) a = torch::constant_pad_nd(a, {0, head_a - A}, 0.0);
  return impl_->composition.action_head()->loss(ctx, impl_->head_state(state), a, rng);
}

std::vector<std::pair<std::string, Module*>> Policy::Impl::modules() const {
  std::vector<std::pair<std::string, Module*>> out;
  for (size_t i = 0; i < composition.encoders().size(); ++i)
    out.emplace_back("encoders." + std::to_string(i) + ".", composition.encoders()[i].get());
  out.emplace_back("fusion.", composition.fusion().get());
  out.emplace_back("action_head.", composition.action_head().get());
  return out;
}

TensorMap Policy::state_dict() const {
  TensorMap out;
  for (const auto& [prefix, m] : impl_->modules())
    for (auto& [k, v] : m->state_dict()) out[prefix + k] = v;
  return out;
}

void Policy::load_state_dict(const TensorMap& tensors, bool strict) {
  std::vector<std::string> unexpected;
  std::vector<std::pair<std::string, TensorMap>> parts;
  for (const auto& [prefix, m] : impl_->modules()) parts.emplace_back(prefix, TensorMap{});
  for (const auto& [k, v] : tensors) {
    bool placed = false;
    for (auto& [prefix, part] : parts)
      if (k.rfind(prefix, 0) == 0) {
        part[k.substr(prefix.size())] = v;
        placed = true;
        break;
      }
    if (!placed) unexpected.push_back(k);
  }
  if (strict && !unexpected.empty())
    throw Error("load_state_dict (strict)", "unexpected '" + unexpected.front() + "'" +
                                                (unexpected.size() > 1 ? " and " + std::to_string(unexpected.size() - 1) + " more" : ""));
  auto mods = impl_->modules();
  for (size_t i = 0; i < mods.size(); ++i) {
    try {
      mods[i].second->load_state_dict(parts[i].second, strict);
    } catch (const Error& e) {
      throw e.with_context("module '" + mods[i].first.substr(0, mods[i].first.size() - 1) + "'");
    }
  }
}

std::vector<torch::Tensor> Policy::parameters(bool trainable_only) const {
  std::vector<torch::Tensor> out;
  for (const auto& [prefix, m] : impl_->modules())
    for (const auto& p : m->parameters(true))
      if (!trainable_only || p.requires_grad()) out.push_back(p);
  return out;
}

std::vector<std::pair<std::string, torch::Tensor>> Policy::named_parameters(bool trainable_only) const {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& [prefix, m] : impl_->modules())
    for (const auto& p : m->named_parameters(true))
      if (!trainable_only || p.value().requires_grad()) out.emplace_back(prefix + p.key(), p.value());
  return out;
}

void Policy::train(bool on) {
  for (const auto& [prefix, m] : impl_->modules()) m->train(on);
}

Observation stack_history(const std::vector<Observation>& steps) {
  if (steps.empty()) throw Error("stack_history", "no observation steps");
  const Observation& newest = steps.back();
  auto stack = [&](const std::string& key, const std::function<const torch::Tensor*(const Observation&)>& get) {
    std::vector<torch::Tensor> ts;
    for (size_t i = 0; i < steps.size(); ++i) {
      const torch::Tensor* t = get(steps[i]);
      if (!t || !t->defined()) throw Error("stack_history", "step " + std::to_string(i) + " lacks '" + key + "'");
      if (!ts.empty() && t->sizes() != ts.front().sizes())
        throw Error("stack_history", "'" + key + "' is " + shape_string(shape_of(*t)) + " at step " + std::to_string(i) +
                                         " but " + shape_string(shape_of(ts.front())) + " at step 0");
      ts.push_back(*t);
    }
    return torch::stack(ts, 1);
  };
  auto in = [](const std::map<std::string, torch::Tensor>& m, const std::string& k) -> const torch::Tensor* {
    const auto it = m.find(k);
    return it == m.end() ? nullptr : &it->second;
  };
  Observation out;
  for (const auto& [k, v] : newest.images) out.images[k] = stack(k, [&](const Observation& o) { return in(o.images, k); });
  for (const auto& [k, v] : newest.tactile) out.tactile[k] = stack(k, [&](const Observation& o) { return in(o.tactile, k); });
  if (newest.state.defined()) out.state = stack("state", [](const Observation& o) { return &o.state; });
  out.image_masks = newest.image_masks;
  out.prompt = newest.prompt;
  return out;
}

}  // namespace vtla

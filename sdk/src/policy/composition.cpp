#include "vtla/policy/composition.hpp"

#include <iomanip>
#include <sstream>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "vtla/core/action_head.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/param_schema.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/policy/threading.hpp"

namespace vtla {

namespace {

constexpr VtlaParamSpec kTopLevel[] = {
    Param("name", "string").def("unnamed").doc("variant name, e.g. omnivtla"),
    Param("description", "string").def("\"\"").doc("one line about the variant"),
    Param("scale", "choice").choices("tiny|paper|custom").def("custom").doc("which scale file this variant sits on"),
    Param("runtime", "map").def("{}").doc("device, dtype, threads, seed"),
    Param("policy", "map").required().doc("the composition: encoders, fusion, action_head, end_effector"),
    Param("train", "map").def("{}").doc("the training recipe: optimizer, schedule, clipping, EMA, augmentation, validation, checkpoints (docs/training.md)"),
};

constexpr VtlaParamSpec kRuntime[] = {
    Param("device", "choice").choices("cpu|cuda|meta").def("cpu").doc("where parameters live"),
    Param("dtype", "choice").choices("float32|float64|bfloat16|float16").def("float32").doc("parameter dtype"),
    Param("threads", "int").def("1").min(1).max(256).doc("LibTorch intra-op threads (and OpenBLAS threads)"),
    Param("seed", "int").def("0").min(0).doc("seed for random initialisation"),
};

constexpr VtlaParamSpec kPolicy[] = {
    Param("encoders", "component_list").def("[]").doc("observation encoders, in token order"),
    Param("fusion", "component").doc("token fusion (prefix transformer or concat)"),
    Param("action_head", "component").doc("flow matching, diffusion or regression head"),
    Param("end_effector", "component").required().doc("action space and robot kinematics"),
    Param("observation", "map").def("{}").doc("what the Policy reads: cameras, image_size, tactile groups, prompt (docs/configs.md)"),
};

template <size_t N>
ParamSchema schema(const char* owner, const VtlaParamSpec (&p)[N]) {
  return ParamSchema{owner, p, N};
}

torch::Dtype dtype_of(const std::string& s) {
  if (s == "float64") return torch::kFloat64;
  if (s == "bfloat16") return torch::kBFloat16;
  if (s == "float16") return torch::kFloat16;
  return torch::kFloat32;
}

template <class T>
ModuleInfo info_of(const std::string& name, const char* kind, const ConfigNode& block, const PluginRegistry& reg,
                   const T& object) {
  ModuleInfo m;
  m.name = name;
  m.kind = kind;
  m.type = block.at("type").as_string();
  const PluginTypeInfo& t = reg.find(kind, m.type);
  m.version = t.version;
  m.library = t.library_path;
  if constexpr (std::is_base_of_v<Module, T>) {
    m.params = object.parameter_count(false);
    m.trainable = object.parameter_count(true);
  }
  return m;
}

// Removes the composer's keys (init, weight_map) from a block and its nested blocks, recording
// where each sat: nested blocks are the values (or list elements) of a block's keys that are maps
// with `type:`, and their state-dict prefix is "<key>." or "<key>.<i>.".
void strip_init(ConfigNode& block, const std::string& top, const std::string& prefix, std::vector<InitSource>& out) {
  if (!block.is_map()) return;
  InitSource src{top, prefix, ConfigNode(), ConfigNode()};
  if (const ConfigNode* i = block.find("init")) src.init = *i;
  if (const ConfigNode* w = block.find("weight_map")) src.weight_map = *w;
  if (!src.init.is_null() || !src.weight_map.is_null()) {
    if (src.init.is_null())
      throw Error(src.weight_map.loc().str() + ": weight_map given without init: (the file it maps)");
    out.push_back(src);
  }
  block.erase("init");
  block.erase("weight_map");
  for (const auto& key : block.keys()) {
    ConfigNode& v = block.at(key);
    if (v.is_map() && v.has("type")) strip_init(v, top, prefix + key + ".", out);
    if (v.is_sequence())
      for (size_t j = 0; j < v.size(); ++j)
        if (v[j].is_map() && v[j].has("type")) strip_init(v[j], top, prefix + key + "." + std::to_string(j) + ".", out);
  }
}

uint64_t block_seed(uint64_t seed, uint64_t index) {  // splitmix64: blocks never share a stream
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

ConfigNode check_composition_config(const ConfigNode& config, const PluginRegistry& registry) {
  ConfigNode checked = check_params(config, schema("<variant>", kTopLevel));
  checked.set("runtime", check_params(checked.at("runtime"), schema("runtime", kRuntime)));
  // Nested blocks are checked against their plugin's schema here, so every error has its file:line;
  // an unknown type gets the registry's error, which lists the known types of that kind.
  auto lookup = [&registry](const std::string& type) -> std::optional<ParamSchema> {
    if (auto s = registry.schema_of(type)) return s;
    registry.find(type.substr(0, type.find('.')), type);  // throws the listing
    return std::nullopt;
  };
  checked.set("policy", check_params(checked.at("policy"), schema("policy", kPolicy), lookup));
  return checked;
}

RuntimeOptions runtime_options(const ConfigNode& config) {
  ConfigNode rt = check_params(config.has("runtime") ? config.at("runtime") : ConfigNode::map(), schema("runtime", kRuntime));
  RuntimeOptions o;
  o.device = rt.at("device").as_string();
  o.dtype = rt.at("dtype").as_string();
  o.threads = static_cast<int>(rt.at("threads").as_int());
  o.seed = static_cast<uint64_t>(rt.at("seed").as_int());
  return o;
}

void apply_runtime(const RuntimeOptions& options) { set_threads(options.threads); }

BuildOptions build_options(const RuntimeOptions& runtime, const ComposeOptions& options) {
  BuildOptions b;
  torch::Device device = options.meta ? torch::Device(torch::kMeta) : torch::Device(runtime.device);
  b.tensor_options = torch::TensorOptions().dtype(dtype_of(runtime.dtype)).device(device);
  b.random_init = options.random_init;
  b.seed = runtime.seed;
  return b;
}

Composition Composition::compose(const ConfigNode& config, PluginRegistry& registry, const ComposeOptions& options) {
  ConfigNode expanded = expand_presets(config);
  Composition c;
  if (ConfigNode* policy = expanded.find("policy")) {
    if (ConfigNode* encs = policy->find("encoders"); encs && encs->is_sequence())
      for (size_t i = 0; i < encs->size(); ++i) strip_init((*encs)[i], "policy.encoders." + std::to_string(i), "", c.init_sources_);
    for (const char* k : {"fusion", "action_head", "end_effector"})
      if (ConfigNode* b = policy->find(k)) strip_init(*b, std::string("policy.") + k, "", c.init_sources_);
  }
  ConfigNode checked = check_composition_config(expanded, registry);
  c.checked_ = checked;
  c.name_ = checked.at("name").as_string();
  c.scale_ = checked.at("scale").as_string();
  c.runtime_ = runtime_options(checked);
  if (c.runtime_.device == "meta" && !options.meta)
    throw Error(checked.at("runtime").at("device").loc().str(), "device 'meta' only counts parameters; use it with inspect");
  BuildOptions build = build_options(c.runtime_, options);
  const ConfigNode& policy = checked.at("policy");

  const ConfigNode& encoders = policy.at("encoders");
  for (size_t i = 0; i < encoders.size(); ++i) {
    BuildOptions b = build;
    b.seed = block_seed(build.seed, i);
    auto enc = registry.create_encoder(encoders[i], b);
    ModuleInfo m = info_of("policy.encoders." + std::to_string(i), Encoder::kKind, encoders[i], registry, *enc);
    m.summary = "reads " + [&] {
      std::string keys;
      for (const auto& k : enc->input_keys()) keys += (keys.empty() ? "" : ", ") + k;
      return keys;
    }() + "; width " + std::to_string(enc->output_width());
    c.modules_.push_back(m);
    c.encoders_.push_back(std::move(enc));
  }
  if (const ConfigNode* f = policy.find("fusion")) {
    BuildOptions b = build;
    b.seed = block_seed(build.seed, 1000);
    c.fusion_ = registry.create_fusion(*f, b);
    ModuleInfo m = info_of("policy.fusion", Fusion::kKind, *f, registry, *c.fusion_);
    m.summary = "width " + std::to_string(c.fusion_->width());
    c.modules_.push_back(m);
  }
  if (const ConfigNode* h = policy.find("action_head")) {
    BuildOptions b = build;
    b.seed = block_seed(build.seed, 1001);
    c.action_head_ = registry.create_action_head(*h, b);
    ModuleInfo m = info_of("policy.action_head", ActionHead::kKind, *h, registry, *c.action_head_);
    m.summary = "horizon " + std::to_string(c.action_head_->horizon()) + ", action dim " +
                std::to_string(c.action_head_->action_dim());
    c.modules_.push_back(m);
  }
  const ConfigNode& ee = policy.at("end_effector");
  c.end_effector_ = registry.create_end_effector(ee, build);
  ModuleInfo m = info_of("policy.end_effector", EndEffector::kKind, ee, registry, *c.end_effector_);
  m.summary = c.end_effector_->summary();
  c.modules_.push_back(m);
  return c;
}

int64_t Composition::total_params() const {
  int64_t n = 0;
  for (const auto& m : modules_) n += m.params;
  return n;
}

int64_t Composition::trainable_params() const {
  int64_t n = 0;
  for (const auto& m : modules_) n += m.trainable;
  return n;
}

namespace {
std::string human(int64_t n) {
  std::ostringstream os;
  if (n >= 1000000000) os << std::fixed << std::setprecision(2) << n / 1e9 << "B";
  else if (n >= 1000000) os << std::fixed << std::setprecision(2) << n / 1e6 << "M";
  else if (n >= 1000) os << std::fixed << std::setprecision(1) << n / 1e3 << "K";
  else os << n;
  return os.str();
}
}  // namespace

std::string format_inspection(const Composition& c) {
  std::ostringstream os;
  os << c.name() << " (scale " << c.scale() << ", " << c.runtime().dtype << " on " << c.runtime().device << ")\n";
  size_t wn = 4, wt = 4;
  for (const auto& m : c.modules()) {
    wn = std::max(wn, m.name.size());
    wt = std::max(wt, m.type.size());
  }
  os << "  " << std::left << std::setw(wn) << "module" << "  " << std::setw(wt) << "type" << "  " << std::right
     << std::setw(14) << "params" << "  " << std::setw(14) << "trainable" << "  summary\n";
  for (const auto& m : c.modules())
    os << "  " << std::left << std::setw(wn) << m.name << "  " << std::setw(wt) << m.type << "  " << std::right
       << std::setw(14) << m.params << "  " << std::setw(14) << m.trainable << "  " << m.summary << "\n";
  os << "total parameters: " << c.total_params() << " (" << human(c.total_params()) << "), trainable "
     << c.trainable_params() << " (" << human(c.trainable_params()) << ")\n";
  return os.str();
}

std::string inspection_json(const Composition& c) {
  nlohmann::json j;
  j["name"] = c.name();
  j["scale"] = c.scale();
  j["total_params"] = c.total_params();
  j["trainable_params"] = c.trainable_params();
  j["modules"] = nlohmann::json::array();
  for (const auto& m : c.modules())
    j["modules"].push_back({{"name", m.name}, {"kind", m.kind}, {"type", m.type}, {"version", m.version},
                            {"library", m.library}, {"params", m.params}, {"trainable", m.trainable},
                            {"summary", m.summary}});
  return j.dump(2);
}

}  // namespace vtla

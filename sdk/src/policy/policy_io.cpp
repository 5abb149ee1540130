// Policy::save / Policy::load: a self-contained checkpoint directory.
//   config.yaml               the resolved config (presets expanded, defaults filled)
//   weights.safetensors       every module's tensors, "encoders.N.", "fusion.", "action_head."
//   norm_stats.safetensors    when the policy has statistics
//   assets/                   the files the config names (URDF, tokenizer, sensor layouts)
#include <filesystem>
#include <fstream>

#include "data/atomic_dir.hpp"
#include "policy/policy_impl.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/param_schema.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/tensor_io.hpp"

namespace fs = std::filesystem;

namespace vtla {

namespace {

void collect_block(const ConfigNode& block, const std::string& dotted, const PluginRegistry& registry,
                   std::vector<std::pair<std::string, std::string>>& out) {
  if (!block.is_map() || !block.has("type")) return;
  auto schema = registry.schema_of(block.at("type").as_string());
  if (!schema) return;
  for (size_t i = 0; i < schema->n_params; ++i) {
    const VtlaParamSpec& p = schema->params[i];
    const ConfigNode* v = block.find(p.name);
    if (!v || !p.type) continue;
    const std::string type = p.type;
    const std::string key = dotted + "." + p.name;
    if (type == "path" && v->is_scalar() && !v->as_string().empty()) {
      try {
        out.emplace_back(key, fs::absolute(resolve_config_path(*v, default_config_dirs())).string());
      } catch (const Error&) {
        // A path that does not resolve stays as written; the plugin reports it when it needs it.
      }
    } else if (type == "component") {
      collect_block(*v, key, registry, out);
    } else if (type == "component_list" && v->is_sequence()) {
      for (size_t j = 0; j < v->size(); ++j) collect_block((*v)[j], key + "." + std::to_string(j), registry, out);
    }
  }
}

ConfigNode* find_mutable(ConfigNode& root, const std::string& dotted) {
  ConfigNode* node = &root;
  size_t start = 0;
  while (node && start <= dotted.size()) {
    size_t dot = dotted.find('.', start);
    std::string part = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (node->is_sequence()) node = &(*node)[std::stoul(part)];
    else node = node->find(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return node;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> collect_assets(const ConfigNode& config, const PluginRegistry& registry) {
  std::vector<std::pair<std::string, std::string>> out;
  const ConfigNode& policy = config.at("policy");
  const ConfigNode& encs = policy.at("encoders");
  for (size_t i = 0; i < encs.size(); ++i) collect_block(encs[i], "policy.encoders." + std::to_string(i), registry, out);
  for (const char* k : {"fusion", "action_head", "end_effector"})
    if (const ConfigNode* b = policy.find(k)) collect_block(*b, std::string("policy.") + k, registry, out);
  if (const ConfigNode* tac = policy.find_path("observation.tactile"); tac && tac->is_sequence())
    for (size_t i = 0; i < tac->size(); ++i)
      if (const ConfigNode* l = (*tac)[i].find("layout"))
        out.emplace_back("policy.observation.tactile." + std::to_string(i) + ".layout",
                         fs::absolute(resolve_config_path(*l, default_config_dirs())).string());
  return out;
}

void Policy::save(const std::string& dir) const {
  const fs::path target = fs::path(dir).lexically_normal();
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  try {
    fs::create_directories(parent);
    // Built under a hidden temp name beside the target and swapped into place in one step: a
    // reader (or a kill) sees the whole old directory or the whole new one (data/atomic_dir.hpp).
    data::AtomicDir out(target.string());
    const fs::path tmp = out.temp_path();
    fs::create_directories(tmp / "assets");
    ConfigNode cfg = impl_->config;
    std::map<std::string, std::string> copied;  // asset name -> source
    for (const auto& [key, path] : impl_->assets) {
      std::string name = fs::path(path).filename().string();
      for (int k = 1; copied.count(name) && copied[name] != path; ++k)
        name = std::to_string(k) + "_" + fs::path(path).filename().string();
      if (!copied.count(name)) fs::copy_file(path, tmp / "assets" / name, fs::copy_options::overwrite_existing);
      copied[name] = path;
      if (ConfigNode* v = find_mutable(cfg, key)) *v = ConfigNode::scalar("assets/" + name);
    }
    {
      std::ofstream f(tmp / "config.yaml");
      f << "# Written by vtla Policy::save: the resolved config of this checkpoint.\n" << to_yaml(cfg);
      if (!f) throw Error("cannot write " + (tmp / "config.yaml").string());
    }
    save_tensors((tmp / "weights.safetensors").string(), state_dict(),
                 {{"format", "vtla-policy"}, {"version", "1"}, {"name", impl_->composition.name()}});
    if (impl_->stats) impl_->stats->save((tmp / "norm_stats.safetensors").string());
    out.commit();
  } catch (const fs::filesystem_error& e) {
    throw Error("saving policy to " + dir, e.what());
  } catch (const Error& e) {
    throw e.with_context("saving policy to " + dir);
  }
}

Policy Policy::load(const std::string& dir, PluginRegistry& registry) {
  const fs::path root(dir);
  const fs::path config = root / "config.yaml", weights = root / "weights.safetensors";
  std::error_code ec;
  if (!fs::is_regular_file(config, ec) || !fs::is_regular_file(weights, ec))
    throw Error(dir, "not a policy checkpoint: needs config.yaml and weights.safetensors (written by `vtla train` or Policy::save)");
  PolicyOptions o;
  o.random_init = true;  // every tensor comes from weights.safetensors below
  Policy p = from_node(load_config(config.string()), registry, o);
  try {
    p.load_state_dict(load_tensors(weights.string()), /*strict=*/true);
  } catch (const Error& e) {
    throw e.with_context(weights.string());
  }
  if (fs::is_regular_file(root / "norm_stats.safetensors", ec))
    p.set_norm_stats(NormStats::load((root / "norm_stats.safetensors").string()));
  return p;
}

}  // namespace vtla

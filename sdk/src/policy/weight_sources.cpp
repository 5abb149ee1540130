#include "policy/weight_sources.hpp"
#include "vtla/policy/pretrained_weights.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/core/weight_map.hpp"

namespace fs = std::filesystem;

namespace vtla::detail {

namespace {

struct NamedSource {
  const char* name;
  const char* file;
  const char* produced_by;
};

// The named sources and the commands of this SDK's representation-learning stage that write them.
constexpr NamedSource kNamed[] = {
    {"pretrained-siglip", "siglip_vision.safetensors", "`vtla pretrain vision --arch siglip --out <dir>`"},
    {"pretrained-clip", "clip_vision.safetensors", "`vtla pretrain vision --arch clip --out <dir>`"},
    {"tac-vit", "tac_vit_mae.safetensors", "`vtla pretrain tactile-mae --data <objtac> --out <dir>` (stage 1, MAE)"},
    {"sa-vit", "sa_vit.safetensors", "`vtla align --data <objtac> --out <dir>` (stage 2, tri-modal alignment)"},
};

std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

}  // namespace

std::string weights_dir(const std::string& dir) {
  if (!dir.empty()) return dir;
  if (auto v = env("VTLA_WEIGHTS_DIR"); !v.empty()) return v;
  if (auto v = env("XDG_CACHE_HOME"); !v.empty()) return (fs::path(v) / "vtla" / "weights").string();
  if (auto v = env("HOME"); !v.empty()) return (fs::path(v) / ".cache" / "vtla" / "weights").string();
  return ".vtla-weights";
}

std::vector<std::string> weights_search_path(const std::string& dir) {
  std::vector<std::string> out{weights_dir(dir)};
  // The committed tiny encoders: models/encoders beside each config directory (the source tree's
  // configs/ and the installed share/vtla/configs); VTLA_WEIGHTS_FALLBACK=0 searches the weights
  // directory alone (to be sure a run uses weights it produced).
  if (env("VTLA_WEIGHTS_FALLBACK") == "0") return out;
  for (const auto& c : default_config_dirs()) {
    const fs::path m = fs::path(c).parent_path() / "models" / "encoders";
    std::error_code ec;
    if (fs::is_directory(m, ec) && std::find(out.begin(), out.end(), m.string()) == out.end()) out.push_back(m.string());
  }
  return out;
}

std::string init_file(const InitSource& source, const std::string& dir) {
  const std::string& value = source.init.as_string();
  if (value == "scratch") return "";
  for (const auto& n : kNamed) {
    if (value != n.name) continue;
    const std::vector<std::string> search = weights_search_path(dir);
    std::string tried;
    for (const auto& d : search) {
      const fs::path p = fs::path(d) / n.file;
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return p.string();
      tried += (tried.empty() ? "" : ", ") + p.string();
    }
    throw Error(source.init.loc().str() + ": " + source.block + (source.prefix.empty() ? "" : " (" + source.prefix + ")") +
                ": init '" + value + "' needs " + n.file + ", which is in none of: " + tried +
                "; it is produced by " + n.produced_by + " (or pass --random-init to compose with fresh weights)");
  }
  if (value.find(".safetensors") == std::string::npos) {
    std::string names = "scratch";
    for (const auto& n : kNamed) names += std::string(", ") + n.name;
    throw Error(source.init.loc().str() + ": init '" + value + "' is neither a known source (" + names +
                ") nor a .safetensors path");
  }
  return resolve_config_path(source.init, default_config_dirs());
}

TensorMap load_init(const InitSource& source, const std::string& file) {
  TensorMap tensors = load_tensors(file);
  if (!source.weight_map.is_null())
    tensors = WeightMap::from_yaml_file(resolve_config_path(source.weight_map, default_config_dirs())).apply(tensors);
  if (source.prefix.empty()) return tensors;
  TensorMap out;
  for (auto& [k, v] : tensors) out[source.prefix + k] = v;
  return out;
}

}  // namespace vtla::detail

namespace vtla {

std::string find_named_weights(const std::string& file, const std::string& dir) {
  std::string tried;
  for (const auto& d : detail::weights_search_path(dir)) {
    const fs::path p = fs::path(d) / file;
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p.string();
    tried += (tried.empty() ? "" : ", ") + d;
  }
  std::string msg = "not found in the weights folders (" + tried + "; --weights-dir or $VTLA_WEIGHTS_DIR)";
  for (const auto& n : detail::kNamed)
    if (file == n.file) msg += "; it is made by " + std::string(n.produced_by);
  throw Error(file, msg);
}

}  // namespace vtla

#pragma once
// Composition: a resolved variant config turned into plugin objects — encoders -> fusion ->
// action head -> end-effector — plus the inspection `vtla inspect` prints. The Policy (act, loss,
// save/load) is built on top of this.
//
// Keys read (docs/configs.md, "Composition keys"): name, description, scale, runtime{device, dtype,
// threads, seed}, policy{encoders[], fusion, action_head, end_effector}. Unknown keys are errors.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vtla/core/config.hpp"
#include "vtla/core/build_options.hpp"
#include "vtla/export.hpp"

namespace vtla {

class PluginRegistry;
class Encoder;
class Fusion;
class ActionHead;
class EndEffector;

struct VTLA_API RuntimeOptions {
  std::string device = "cpu";
  std::string dtype = "float32";
  int threads = 1;  // LibTorch intra-op threads (and OpenBLAS threads, so they don't oversubscribe)
  uint64_t seed = 0;
};

struct VTLA_API ComposeOptions {
  bool meta = false;         // build every parameter on the `meta` device: count without allocating
  bool random_init = true;   // fresh weights (otherwise the blocks' `init:` sources are loaded)
};

// Weight sources owned by the composer, not by plugins: `init:` (scratch | pretrained-siglip |
// pretrained-clip | tac-vit | sa-vit | a safetensors path) and `weight_map:` (a YAML rule file)
// on any block, nested ones included. compose() strips them before the plugins' schema checks;
// InitSource records where each one sits so the Policy can load it.
struct VTLA_API InitSource {
  std::string block;      // "policy.encoders.2" (the top-level block)
  std::string prefix;     // state-dict prefix inside that block: "" or "encoders.1." (nested)
  ConfigNode init;        // the `init:` value (with its file:line)
  ConfigNode weight_map;  // null when absent
};

// One composed module, as inspection shows it.
struct VTLA_API ModuleInfo {
  std::string name;     // config path, e.g. "policy.encoders.0" or "policy.end_effector"
  std::string kind;     // encoder | fusion | action_head | end_effector
  std::string type;     // dotted plugin type
  std::string version;  // plugin type version
  std::string library;  // path of the plugin library
  int64_t params = 0;
  int64_t trainable = 0;
  std::string summary;  // one line from the object
};

class VTLA_API Composition {
 public:
  static Composition compose(const ConfigNode& config, PluginRegistry& registry, const ComposeOptions& options = {});

  const std::string& name() const { return name_; }
  const std::string& scale() const { return scale_; }
  const RuntimeOptions& runtime() const { return runtime_; }
  const std::vector<std::shared_ptr<Encoder>>& encoders() const { return encoders_; }
  const std::shared_ptr<Fusion>& fusion() const { return fusion_; }
  const std::shared_ptr<ActionHead>& action_head() const { return action_head_; }
  const std::shared_ptr<EndEffector>& end_effector() const { return end_effector_; }
  const std::vector<ModuleInfo>& modules() const { return modules_; }
  const std::vector<InitSource>& init_sources() const { return init_sources_; }
  const ConfigNode& checked_config() const { return checked_; }  // presets expanded, defaults filled
  int64_t total_params() const;
  int64_t trainable_params() const;

 private:
  std::string name_, scale_;
  RuntimeOptions runtime_;
  std::vector<std::shared_ptr<Encoder>> encoders_;
  std::shared_ptr<Fusion> fusion_;
  std::shared_ptr<ActionHead> action_head_;
  std::shared_ptr<EndEffector> end_effector_;
  std::vector<ModuleInfo> modules_;
  std::vector<InitSource> init_sources_;
  ConfigNode checked_;
};

// Presets: a top-level `presets:` map of named blocks (scale files define them); any map under
// `policy`, `train` or `pretrain` with `preset: <name>` is the named block deep-merged under its own keys
// (presets may use presets). Returns the config without `presets`. Unknown names are Errors at the key's
// file:line listing the known ones.
VTLA_API ConfigNode expand_presets(const ConfigNode& config);


// Checks the top-level keys and the runtime block of a resolved config (defaults filled).
VTLA_API ConfigNode check_composition_config(const ConfigNode& config, const PluginRegistry& registry);
VTLA_API RuntimeOptions runtime_options(const ConfigNode& config);
// set_threads(options.threads) (vtla/policy/threading.hpp): LibTorch intra-op and OpenBLAS threads.
VTLA_API void apply_runtime(const RuntimeOptions& options);
VTLA_API BuildOptions build_options(const RuntimeOptions& runtime, const ComposeOptions& options);

// Human-readable tree and the JSON form {"total_params","trainable_params","modules":[...]}.
VTLA_API std::string format_inspection(const Composition& composition);
VTLA_API std::string inspection_json(const Composition& composition);

}  // namespace vtla

#pragma once
// Encoder: observation -> one group of tokens (vision ViT, tactile SA-ViT, text, state, ResNet ...).
#include <string>
#include <vector>

#include "vtla/core/export.hpp"
#include "vtla/core/module.hpp"
#include "vtla/core/types.hpp"

namespace vtla {

class VTLA_CORE_API Encoder : public Module {
 public:
  static constexpr const char* kKind = "encoder";
  using Module::Module;
  ~Encoder() override;

  // Observation keys this encoder reads ("images/base", "tactile/gripper", "prompt", "state").
  virtual std::vector<std::string> input_keys() const = 0;
  virtual int64_t output_width() const = 0;
  // The form in which this encoder reads tactile key `key` (one of its input_keys()): the rendered
  // tactile image (the default) or the raw taxel forces. Composite encoders answer for their children.
  virtual TactileForm tactile_form(const std::string& key) const;
  virtual Tokens encode(const Observation& obs) = 0;
  // Loads weights already renamed into this module's names (see WeightMap); the default is
  // load_state_dict. Encoders whose foreign layouts need reshaping (fused qkv ...) override it.
  virtual LoadReport load_weights(const TensorMap& tensors, bool strict = true);
};

}  // namespace vtla

#pragma once
// Fusion: all token groups -> a Context for the action head (prefix KV cache, or pooled vector).
#include <vector>

#include "vtla/core/export.hpp"
#include "vtla/core/module.hpp"
#include "vtla/core/types.hpp"

namespace vtla {

class VTLA_CORE_API Fusion : public Module {
 public:
  static constexpr const char* kKind = "fusion";
  using Module::Module;
  ~Fusion() override;

  virtual int64_t width() const = 0;
  virtual Context fuse(const std::vector<Tokens>& groups) = 0;
};

}  // namespace vtla

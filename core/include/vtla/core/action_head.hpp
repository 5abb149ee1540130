#pragma once
// ActionHead: Context -> training loss, or a sampled chunk of normalised actions [B,H,A].
#include "vtla/core/export.hpp"
#include "vtla/core/module.hpp"
#include "vtla/core/types.hpp"

namespace vtla {

class VTLA_CORE_API ActionHead : public Module {
 public:
  static constexpr const char* kKind = "action_head";
  using Module::Module;
  ~ActionHead() override;

  virtual int64_t horizon() const = 0;
  virtual int64_t action_dim() const = 0;
  // `state` is the normalised proprioception [B,S] (heads with a state token use it; may be undefined).
  virtual torch::Tensor loss(const Context& ctx, const torch::Tensor& state, const torch::Tensor& actions,
                             torch::Generator& rng) = 0;
  virtual torch::Tensor sample(const Context& ctx, const torch::Tensor& state, torch::Generator& rng,
                               int steps) = 0;
};

}  // namespace vtla

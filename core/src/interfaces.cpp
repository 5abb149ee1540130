// Out-of-line virtual destructors: the vtables and typeinfo of the four interfaces live here, once,
// in libvtla_core, so dynamic_cast and exceptions work across plugin libraries.
#include "vtla/core/action_head.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/plugin.hpp"

namespace vtla {

Encoder::~Encoder() = default;
Fusion::~Fusion() = default;
ActionHead::~ActionHead() = default;
EndEffector::~EndEffector() = default;
PluginHost::~PluginHost() = default;

LoadReport Encoder::load_weights(const TensorMap& tensors, bool strict) { return load_state_dict(tensors, strict); }

}  // namespace vtla

#pragma once
// Writing a plugin (see docs/plugins.md):
//
//   class MyEncoder : public vtla::Encoder {
//    public:
//     explicit MyEncoder(const vtla::PluginArgs& args);
//     ...
//   };
//   static constexpr VtlaParamSpec kParams[] = { vtla::Param("width", "int").def("64").min(1) };
//   static const VtlaFactory kFactories[] = {
//     vtla::make_factory<vtla::Encoder, MyEncoder>("encoder.mine", "1.0.0", "what it computes", kParams),
//   };
//   VTLA_DEFINE_PLUGIN("mine", kFactories)
//
// The factory's create never lets an exception out: it turns it into the error buffer, and the
// host rethrows it as vtla::Error naming the plugin type and library.
#include <cstring>
#include <exception>
#include <memory>
#include <string>

#include "vtla/core/config.hpp"
#include "vtla/core/export.hpp"
#include "vtla/core/build_options.hpp"
#include "vtla/core/param_schema.hpp"
#include "vtla/core/plugin_abi.h"
#include "vtla/core/version.hpp"

namespace vtla {

class Encoder;
class Fusion;
class ActionHead;
class EndEffector;

// Lets a plugin create nested plugin objects (e.g. encoder.dual's two children) through the host.
class VTLA_CORE_API PluginHost {
 public:
  virtual ~PluginHost();
  virtual std::shared_ptr<Encoder> create_encoder(const ConfigNode& block, const BuildOptions& build) = 0;
  virtual std::shared_ptr<Fusion> create_fusion(const ConfigNode& block, const BuildOptions& build) = 0;
  virtual std::shared_ptr<ActionHead> create_action_head(const ConfigNode& block, const BuildOptions& build) = 0;
  virtual std::shared_ptr<EndEffector> create_end_effector(const ConfigNode& block, const BuildOptions& build) = 0;
};

// What a plugin constructor receives: its checked config block (defaults filled), how to allocate,
// and the host for nested objects.
struct VTLA_CORE_API PluginArgs {
  const ConfigNode& config;
  BuildOptions build;
  PluginHost* host = nullptr;
  std::string type;  // the dotted type being created
};

namespace detail {
VTLA_CORE_API void write_error(VtlaErrorBuf* err, const char* message) noexcept;
VTLA_CORE_API const PluginArgs& unwrap(const VtlaCreateArgs* args) noexcept;

template <class Interface, class Impl>
void* create_object(const VtlaCreateArgs* args, VtlaErrorBuf* err) {
  try {
    Interface* object = new Impl(unwrap(args));
    return static_cast<void*>(object);
  } catch (const std::exception& e) {
    write_error(err, e.what());
  } catch (...) {
    write_error(err, "unknown exception");
  }
  return nullptr;
}

template <class Interface>
void destroy_object(void* object) {
  delete static_cast<Interface*>(object);
}
}  // namespace detail

template <class Interface, class Impl, size_t N>
VtlaFactory make_factory(const char* type, const char* version, const char* doc, const VtlaParamSpec (&params)[N]) {
  return VtlaFactory{sizeof(VtlaFactory), Interface::kKind, type, version, doc, params, static_cast<uint32_t>(N),
                     &detail::create_object<Interface, Impl>, &detail::destroy_object<Interface>};
}

}  // namespace vtla

// The library's one exported entry. `factories` is a static array of VtlaFactory.
#define VTLA_DEFINE_PLUGIN(library_name, factories)                                                  \
  VTLA_PLUGIN_EXPORT const VtlaPluginDescriptor* vtla_plugin_init(uint32_t host_abi_version) noexcept { \
    (void)host_abi_version;                                                                           \
    static const VtlaPluginDescriptor descriptor = {                                                  \
        sizeof(VtlaPluginDescriptor), VTLA_PLUGIN_ABI_VERSION, VTLA_PLUGIN_API_VERSION,              \
        VTLA_SDK_VERSION,             VTLA_TORCH_VERSION,      VTLA_CXX11_ABI,                       \
        library_name,                 factories,               static_cast<uint32_t>(sizeof(factories) / sizeof(factories[0]))}; \
    return &descriptor;                                                                               \
  }

#pragma once
// The probe encoder plugin of tests/unit/policy (`encoder.test_tactile_probe`, built into
// <build>/lib/vtla/test_plugins): what the probe named `probe` last received, read through the
// plugin library's exported hook. Tests that use it scan VTLA_BINARY_DIR "/lib/vtla/test_plugins".
#include <dlfcn.h>

#include <string>

#include <gtest/gtest.h>
#include <torch/types.h>

#include "vtla/core/registry.hpp"

namespace vtla::test {

inline std::string probe_plugin_dir() { return std::string(VTLA_BINARY_DIR) + "/lib/vtla/test_plugins"; }

// Undefined (and a test failure) when the probe never ran.
inline torch::Tensor probe_seen(const PluginRegistry& registry, const std::string& probe) {
  const std::string lib = registry.find("encoder", "encoder.test_tactile_probe").library_path;
  void* h = dlopen(lib.c_str(), RTLD_NOW | RTLD_NOLOAD);  // already loaded by the registry
  if (!h) {
    ADD_FAILURE() << "probe library not loaded: " << lib;
    return {};
  }
  using SeenFn = const void* (*)(const char*);
  auto fn = reinterpret_cast<SeenFn>(dlsym(h, "vtla_test_probe_seen"));
  const void* t = fn ? fn(probe.c_str()) : nullptr;
  if (!t) {
    ADD_FAILURE() << "probe '" << probe << "' saw nothing";
    return {};
  }
  return *static_cast<const torch::Tensor*>(t);
}

}  // namespace vtla::test

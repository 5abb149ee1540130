#pragma once
// The registry of the build tree's plugins (VTLA_PLUGIN_DIR), scanned once per test process. No
// LibTorch here: simulator and task tests include it without paying for torch headers.
#include "vtla/core/registry.hpp"

namespace vtla::test {

inline PluginRegistry& registry() {
  static PluginRegistry* reg = [] {
    auto* r = new PluginRegistry();
    r->scan_directory(VTLA_PLUGIN_DIR);
    return r;
  }();
  return *reg;
}

}  // namespace vtla::test

#pragma once
// The two arm end-effector plugins, loaded once per test process (shared by the effector tests).
#include <string>

#include "vtla/core/registry.hpp"

inline vtla::PluginRegistry& effector_registry() {
  static vtla::PluginRegistry* reg = [] {
    auto* r = new vtla::PluginRegistry();
    r->load_library(std::string(VTLA_PLUGIN_DIR) + "/libvtla_parallel_gripper.so");
    r->load_library(std::string(VTLA_PLUGIN_DIR) + "/libvtla_dexterous_hand.so");
    return r;
  }();
  return *reg;
}

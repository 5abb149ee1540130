// Fuzz target: a config with `base:` chains, loaded as `vtla config resolve` and the policy builder
// load it. The input is up to three files separated by "\n--8<--\n": cfg/child.yaml (loaded),
// cfg/base.yaml and cfg/scales/tiny.yaml, which the child may name in `base:` (a list, nested
// chains, cycles). Then: presets are expanded, the resolved tree must print (to_yaml) and read back
// to an equal tree, and every block typed end_effector.parallel_gripper is checked against that
// plugin's declared parameters (the schema the plugin loader checks).
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_support.hpp"
#include "plugins/effectors/common/arm_effector.hpp"  // VTLA_ARM_EFFECTOR_PARAMS: the effectors' schema
#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/param_schema.hpp"
#include "vtla/policy/composition.hpp"

namespace {

// end_effector.parallel_gripper's parameters (plugins/effectors/parallel_gripper/parallel_gripper.cpp).
constexpr VtlaParamSpec kGripperParams[] = {
    VTLA_ARM_EFFECTOR_PARAMS("robots/ur5_gripper.urdf", "tcp"),
    vtla::Param("finger_joints", "string_list").def("[left_finger_joint, right_finger_joint]"),
};
const vtla::ParamSchema kGripper{"end_effector.parallel_gripper", kGripperParams, std::size(kGripperParams)};

void check_effector_blocks(const vtla::ConfigNode& node, int depth) {
  if (depth > 64) return;  // the parser's own depth limit is what is under test, not this walk
  if (node.is_map()) {
    const vtla::ConfigNode* type = node.find("type");
    if (type && type->is_scalar() && type->as_string() == kGripper.type) vtla::check_params(node, kGripper);
    for (const auto& [key, value] : node.items()) check_effector_blocks(value, depth + 1);
  } else if (node.is_sequence()) {
    for (const auto& e : node.elements()) check_effector_blocks(e, depth + 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const kNames[] = {"cfg/child.yaml", "cfg/base.yaml", "cfg/scales/tiny.yaml"};
  const auto parts = vtla::fuzz::split_files(data, size, std::size(kNames));
  std::filesystem::remove_all(vtla::fuzz::scratch_dir() / "cfg");
  std::string child;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string path = vtla::fuzz::write_scratch(kNames[i], parts[i]);
    if (i == 0) child = path;
  }
  for (const char* scale : {"", "tiny"}) {
    try {
      const vtla::ConfigNode resolved = vtla::load_config(child, {}, scale);
      const std::string printed = vtla::to_yaml(resolved);
      if (vtla::parse_yaml(printed, "<printed>") != resolved)
        throw std::logic_error("to_yaml does not read back to the same tree:\n" + printed);
      const vtla::ConfigNode expanded = vtla::expand_presets(resolved);
      check_effector_blocks(expanded, 0);
    } catch (const vtla::Error&) {
      // A refusal with a message is the expected answer to a hostile file.
    }
  }
  return 0;
}

#pragma once
// Where relative paths in configs (robots/ur5_gripper.urdf, scales/tiny.yaml, ...) are looked up
// when they are not next to the file that names them: each entry of $VTLA_CONFIG_PATH
// (':'-separated), then <prefix>/share/vtla/configs beside libvtla_core, then the configured install
// prefix's share/vtla/configs, then the source tree's configs/ (for uninstalled builds).
#include <string>
#include <vector>

#include "vtla/core/export.hpp"

namespace vtla {

VTLA_CORE_API std::vector<std::string> default_config_dirs();

// Splits a ':'-separated search path ($VTLA_CONFIG_PATH, $VTLA_PLUGIN_PATH), dropping empty entries.
VTLA_CORE_API std::vector<std::string> split_search_path(const std::string& list);

}  // namespace vtla

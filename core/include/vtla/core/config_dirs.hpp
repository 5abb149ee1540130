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

}  // namespace vtla

#pragma once
// Small in-memory layouts for the tactile tests.
#include <string>

#include "vtla/core/config.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile::test {

inline TactileLayout layout_from_yaml(const std::string& yaml, const std::string& name = "test.yaml") {
  return TactileLayout::from_config(parse_yaml(yaml, name));
}

// One 2 x 2 pad with the default (Paxini) sensor.
inline TactileLayout one_pad_2x2() {
  return layout_from_yaml("name: one\npads:\n  - {name: p, grid: [2, 2], pitch_mm: 3, at: [0, 0]}\n");
}

}  // namespace vtla::tactile::test

// Fuzz target: a force CSV (`pad,taxel,fx,fy,fz`) as read_forces_csv reads it against a shipped
// layout, then the encoder's tactile image from the frame it gives (`vtla tactile image`). The
// file is read against the gripper's layout (2 pads) and, when that refuses it, the hand's (11 pads).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using vtla::tactile::TactileLayout;
  static const TactileLayout gripper = TactileLayout::load(vtla::fuzz::source_file("configs/sensors/paxini_gripper.yaml"));
  static const TactileLayout hand = TactileLayout::load(vtla::fuzz::source_file("configs/sensors/paxini_hand.yaml"));
  const std::string path =
      vtla::fuzz::write_scratch("forces.csv", std::string_view(reinterpret_cast<const char*>(data), size));
  for (const TactileLayout* layout : {&gripper, &hand}) {
    try {
      const vtla::tactile::TactileFrame frame = vtla::tactile::read_forces_csv(path, *layout);
      if (frame.pads.size() != layout->pads.size()) throw std::logic_error("frame has the wrong number of pads");
      for (size_t p = 0; p < layout->pads.size(); ++p)
        if (frame.pads[p].size() != static_cast<size_t>(layout->pads[p].taxels()))
          throw std::logic_error("pad '" + layout->pads[p].name + "' has the wrong number of taxels");
      const vtla::tactile::Image image =
          vtla::tactile::tactile_image(*layout, frame, vtla::tactile::default_options(*layout));
      if (image.width != layout->size || image.height != layout->size)
        throw std::logic_error("tactile image has the wrong size");
      break;
    } catch (const vtla::Error&) {
      // A refusal with a message is the expected answer to a hostile file.
    }
  }
  return 0;
}

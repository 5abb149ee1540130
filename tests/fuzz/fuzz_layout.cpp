// Fuzz target: a tactile layout file (configs/sensors/*.yaml) as TactileLayout::load reads it
// (`base:` chains included; the shipped layouts sit beside it as bases to name), then what every consumer of a layout does first: a zero frame, the
// normalisation ranges in both modes and the stitched canvas.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace {

// scratch/sensors/ holds copies of the shipped layouts (configs/sensors/*.yaml).
void copy_shipped_layouts() {
  namespace fs = std::filesystem;
  const fs::path dir = vtla::fuzz::scratch_dir() / "sensors";
  fs::create_directories(dir);
  for (const auto& e : fs::directory_iterator(vtla::fuzz::source_file("configs/sensors")))
    if (e.path().extension() == ".yaml") fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool copied = (copy_shipped_layouts(), true);
  (void)copied;
  const std::string path =
      vtla::fuzz::write_scratch("sensors/layout.yaml", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const vtla::tactile::TactileLayout layout = vtla::tactile::TactileLayout::load(path);
    const vtla::tactile::TactileFrame zero = layout.zero_frame();
    for (auto mode : {vtla::tactile::NormMode::Fixed, vtla::tactile::NormMode::PerFrame}) {
      (void)vtla::tactile::channel_ranges(layout, zero, mode);
      const vtla::tactile::Image canvas = vtla::tactile::stitch(layout, zero, mode);
      if (canvas.width != layout.canvas_cols || canvas.height != layout.canvas_rows || canvas.channels != 3 ||
          canvas.data.size() != static_cast<size_t>(canvas.width) * canvas.height * 3)
        throw std::logic_error("the stitched canvas does not have the layout's canvas size");
    }
    (void)vtla::tactile::default_options(layout);
  } catch (const vtla::Error&) {
    // A refusal with a message is the expected answer to a hostile file.
  }
  return 0;
}

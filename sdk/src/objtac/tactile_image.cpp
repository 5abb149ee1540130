// objtac_tactile_image: an ObjTac sample's forces through its sensor's layout (the touched pad alone,
// or the whole layout with the other pads at zero) into the tactile pipeline's image.
#include "vtla/core/error.hpp"
#include "vtla/objtac/sensors.hpp"

namespace vtla {

tactile::Image objtac_tactile_image(const std::string& sensor, const float* forces, int64_t n_taxels, int size,
                                    const ObjTacImageOptions& options) {
  const ObjTacSensorLayout& L = objtac_sensor_layout(sensor);
  const std::string where = "ObjTac tactile image (sensor " + L.sensor.name + ", " + L.sensor.layout + " pad " + L.sensor.pad + ")";
  if (size < 1 || size > 8192) throw Error(where, "size must be 1..8192, got " + std::to_string(size));
  if (n_taxels != L.taxels())
    throw Error(where, "forces have " + std::to_string(n_taxels) + " taxels, the pad has " + std::to_string(L.taxels()));
  std::vector<tactile::Force3> pad(static_cast<size_t>(n_taxels));
  for (size_t t = 0; t < pad.size(); ++t) pad[t] = {forces[3 * t], forces[3 * t + 1], forces[3 * t + 2]};
  const bool whole = options.canvas == ObjTacCanvas::Layout;
  const tactile::TactileLayout& layout = whole ? L.layout : L.pad_layout;
  tactile::TactileFrame frame;
  if (whole) {
    frame = layout.zero_frame();
    frame.pads[static_cast<size_t>(L.pad)] = std::move(pad);
  } else {
    frame.pads.push_back(std::move(pad));
  }
  tactile::ImageOptions io = tactile::default_options(layout);
  if (!options.layout_image_settings) io.mode = options.mode, io.interpolation = options.interpolation;
  io.size = size;
  try {
    return tactile::tactile_image(layout, frame, io);
  } catch (const Error& e) {
    throw e.with_context(where);  // a NaN or Inf force, named by pad and taxel
  }
}

tactile::Image objtac_tactile_image(const ObjTacSample& sample, int size, const ObjTacImageOptions& options) {
  const std::string& sensor = sample.sensor.empty() ? objtac_primary_sensor() : sample.sensor;
  const FloatArray& f = sample.forces;
  if (f.shape.size() != 2 || f.shape[1] != 3 || static_cast<int64_t>(f.data.size()) != f.numel())
    throw Error("ObjTac sample (object " + std::to_string(sample.object) + ", trial " + std::to_string(sample.trial) +
                    ", frame " + std::to_string(sample.frame) + ")",
                "forces must be [n_taxels, 3], got " + shape_string(f.shape));
  try {
    return objtac_tactile_image(sensor, f.data.data(), f.shape[0], size, options);
  } catch (const Error& e) {
    throw e.with_context("ObjTac sample (object " + std::to_string(sample.object) + ", trial " +
                         std::to_string(sample.trial) + ", frame " + std::to_string(sample.frame) + ")");
  }
}

}  // namespace vtla

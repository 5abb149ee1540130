// A layout's pads bound to a scene: forces per pad in layout order, then the sensor model.
#include "sim/scene_impl.hpp"
#include "vtla/core/error.hpp"

namespace vtla::sim {

TactileRig::TactileRig(const Scene& scene, const tactile::TactileLayout& layout, double sigma_in_pitch,
                       PressureModel model) {
  const mjModel* m = scene.model();
  for (const auto& p : layout.pads) {
    TaxelGrid grid = TaxelGrid::from_pad(p, sigma_in_pitch, model);
    // URDF pad links become bodies; hand-written scenes may name the pad geom instead.
    if (mj_name2id(m, mjOBJ_BODY, p.name.c_str()) >= 0) {
      pads_.push_back(TaxelPad::on_body(scene, p.name, grid));
    } else if (mj_name2id(m, mjOBJ_GEOM, p.name.c_str()) >= 0) {
      pads_.push_back(TaxelPad::on_geom(scene, p.name, grid));
    } else {
      throw Error(scene.source(), "layout '" + layout.name + "' pad '" + p.name + "' is neither a body nor a geom of the scene");
    }
  }
}

tactile::TactileFrame TactileRig::forces(const Scene& scene) const {
  tactile::TactileFrame frame;
  for (const auto& p : pads_) frame.pads.push_back(p.forces(scene));
  return frame;
}

tactile::TactileFrame TactileRig::measure(const Scene& scene, tactile::SensorModel& sensor) const {
  return sensor.measure(forces(scene));
}

}  // namespace vtla::sim

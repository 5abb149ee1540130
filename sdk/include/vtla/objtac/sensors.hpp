#pragma once
// ObjTac sensors (docs/data.md, "Sensors"): which tactile sensor touched a trial, the layout and pad
// its forces are read through, and the one function that renders a sample's tactile image. A trial
// records its sensor in trial_<K>/sensor.yaml; a trial without one is the primary sensor,
// paxini_gripper (all data written before sensors were recorded). Cross-sensor objectives (the same
// object felt by two sensors) need every object touched by each sensor: require_objtac_sensors.
//
//   const ObjTacDataset data("out/objtac2");
//   require_objtac_sensors(data, {"paxini_gripper", "paxini_hand"});
//   for (const ObjTacSample& s : data.samples({0, 0}))
//     tactile::Image img = objtac_tactile_image(s, 224);   // S x S x 3 (Fx, Fy, Fz), either sensor
//
// Plain C++ (no OpenCV or LibTorch in the header).
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla {

// A sensor ObjTac knows: its name is the layout file's stem under configs/sensors/, and a trial's
// forces [N, n_taxels, 3] are the taxels of that layout's pad `pad` (one fingertip pad).
struct VTLA_API ObjTacSensor {
  std::string name;    // "paxini_gripper"
  std::string layout;  // "paxini_gripper.yaml" (under configs/sensors/)
  std::string pad;     // "left_pad"
};
// The known sensors, primary first:
//   paxini_gripper  paxini_gripper.yaml  left_pad       9 x 6 taxels (54), 3.3 mm pitch
//   paxini_hand     paxini_hand.yaml     index_tip_pad  7 x 5 taxels (35), 3.3 mm pitch
VTLA_API const std::vector<ObjTacSensor>& objtac_sensors();
// The sensor called `name`; an Error at `where` listing the known names when there is none.
VTLA_API const ObjTacSensor& objtac_sensor(const std::string& name, const std::string& where = "ObjTac sensor");
// "paxini_gripper, paxini_hand": for messages and --help.
VTLA_API std::string objtac_sensor_names();

// What renders a sensor's forces: its layout file (found in the config directories, as
// synth::find_config does: $VTLA_CONFIG_PATH, the installed share/vtla/configs, the source tree),
// the whole layout, and a layout of the touched pad alone (its grid at [0, 0], the same sensor and
// image settings).
struct VTLA_API ObjTacSensorLayout {
  ObjTacSensor sensor;
  std::string path;                  // .../configs/sensors/paxini_hand.yaml
  tactile::TactileLayout layout;     // every pad of the robot's layout
  int pad = -1;                      // index of sensor.pad in layout.pads
  tactile::TactileLayout pad_layout; // the touched pad alone: canvas = its rows x cols
  int taxels() const { return layout.pads[static_cast<size_t>(pad)].taxels(); }
};
// Loaded once per sensor and kept (thread-safe). Errors: unknown sensor, layout file not found,
// layout without the pad.
VTLA_API const ObjTacSensorLayout& objtac_sensor_layout(const std::string& sensor);

// How objtac_tactile_image lays the pad's taxels out before the resize:
//   Pad (default): the touched pad's grid alone fills the image (9 x 6 or 7 x 5 taxels -> S x S),
//     so both sensors' images show the contact at the same scale and place;
//   Layout: the sensor's whole layout canvas with the pad at its place and every other pad at zero
//     force (what that robot's policy input looks like: the gripper's 9 x 12 canvas, the hand's
//     37 x 24, where one fingertip is a small patch).
enum class ObjTacCanvas { Pad, Layout };
struct VTLA_API ObjTacImageOptions {
  ObjTacCanvas canvas = ObjTacCanvas::Pad;
  bool layout_image_settings = true;  // normalisation and interpolation from the layout's `image:`
  tactile::NormMode mode = tactile::NormMode::Fixed;     // used when layout_image_settings is false
  tactile::Interp interpolation = tactile::Interp::Area;
};
// A sample's tactile image, size x size x 3 (Fx, Fy, Fz; docs/tactile.md): its forces (already the
// sensor's quantised readings, so no sensor model is applied again) through the layout of
// sample.sensor. Error when the forces are not [taxels of the sensor's pad, 3].
VTLA_API tactile::Image objtac_tactile_image(const ObjTacSample& sample, int size, const ObjTacImageOptions& options = {});
// The same for one row of a tactile stream (`stream.forces.row(i)`: n_taxels x 3 floats), for
// readers that skip the video.
VTLA_API tactile::Image objtac_tactile_image(const std::string& sensor, const float* forces, int64_t n_taxels, int size,
                                             const ObjTacImageOptions& options = {});

// Checks that every object of `data` has trials touched by each of `sensors` (what cross-sensor
// matching needs: positives are the same object felt by another sensor). Throws one Error naming
// the folder (or the first object lacking it) and the sensor, e.g. "<root>: has no trials touched
// by 'paxini_hand' (sensors present: paxini_gripper); generate it with `vtla datagen objtac
// --sensors paxini_gripper,paxini_hand`". Unknown names in `sensors` are an Error too.
VTLA_API void require_objtac_sensors(const ObjTacDataset& data, const std::vector<std::string>& sensors);

}  // namespace vtla

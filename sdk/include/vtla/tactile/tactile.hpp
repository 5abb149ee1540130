#pragma once
// The tactile pipeline (docs/tactile.md): a pad/sensor model (taxel grid, 3-axis force per taxel,
// Paxini-style quantisation, optional noise) and the paper's tactile image: per-channel max-min
// normalisation of (Fx, Fy, Fz) to uint8, reshape to each pad's taxel grid, stitching of several
// pads by a layout (configs/sensors/*.yaml), then a resize to the encoder's input size.
//
//   TactileLayout layout = TactileLayout::load("configs/sensors/paxini_gripper.yaml");
//   SensorModel sensor(layout.sensor);
//   TactileFrame frame = read_forces_csv("press.csv", layout);   // or forces from the simulator
//   frame = sensor.measure(frame);                                 // quantise (+ noise)
//   Image img = tactile_image(layout, frame, {NormMode::Fixed, 224});
//
// The header is plain C++ (no OpenCV, no LibTorch): images are width/height/channels plus bytes.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla {

class ConfigNode;

namespace tactile {

// One taxel's force in newtons, in the pad frame: x, y tangential (shear), z along the outward
// normal (positive = pressing into the pad).
struct VTLA_API Force3 {
  double fx = 0.0;
  double fy = 0.0;
  double fz = 0.0;
};

// One taxel's reading in sensor units (0.1 N for Paxini): what the wire format carries.
struct VTLA_API RawTaxel {
  int32_t fx = 0;
  int32_t fy = 0;
  int32_t fz = 0;
};

// The sensor's range and resolution, shared by every pad of a layout. The defaults are the Paxini
// wire format: Fx, Fy int8 and Fz uint8 in 0.1 N units, i.e. Fx, Fy in [-12.8, 12.7] N and Fz in
// [0, 25.5] N. Every range bound must be a whole number of units.
struct VTLA_API SensorSpec {
  std::string model = "paxini";
  double resolution = 0.1;  // newtons per unit
  double fx_min = -12.8, fx_max = 12.7;
  double fy_min = -12.8, fy_max = 12.7;
  double fz_min = 0.0, fz_max = 25.5;
  double noise_std = 0.0;  // newtons; Gaussian, added to each axis before quantisation

  double min(int axis) const;  // axis 0 = x, 1 = y, 2 = z
  double max(int axis) const;
  // Throws Error (with `where` as context) for a non-positive resolution, an empty range, bounds
  // that are not whole units, or a negative noise.
  void validate(const std::string& where = "sensor") const;
};

// Quantises one force component: units = round(newtons / resolution), ties away from zero (a
// relative tolerance of 1e-9 unit makes decimal ties such as 0.05 N or 0.15 N round as written,
// despite binary floating point), then saturates to the axis' range. NaN or Inf is an Error.
VTLA_API int32_t quantise(const SensorSpec& spec, int axis, double newtons);

// A frame's forces: one vector per pad, in the layout's pad order; each pad's taxels row-major
// (taxel t sits at row t / cols, column t % cols of the pad's grid).
struct VTLA_API TactileFrame {
  std::vector<std::vector<Force3>> pads;
};

// The sensor model: noise (seeded, reproducible: mt19937_64 with a Box-Muller transform, so the
// stream does not depend on the standard library), then quantisation with saturation.
class VTLA_API SensorModel {
 public:
  explicit SensorModel(SensorSpec spec = {}, uint64_t seed = 0);
  const SensorSpec& spec() const noexcept { return spec_; }

  RawTaxel quantise(const Force3& f) const;      // no noise
  Force3 dequantise(const RawTaxel& r) const;    // units * resolution
  // Noise + quantisation of one taxel, as raw units (advances the noise stream).
  RawTaxel read(const Force3& f);
  // Noise + quantisation + dequantisation of every taxel: the forces the real sensor would report.
  TactileFrame measure(const TactileFrame& forces);

 private:
  double gaussian();
  SensorSpec spec_;
  std::mt19937_64 rng_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

// One pad of a layout: its taxel grid and where it sits in the stitched canvas.
struct VTLA_API PadGeometry {
  std::string name;    // the pad link's name in the robot URDF ("left_pad", "index_tip_pad")
  int rows = 0;        // taxel grid
  int cols = 0;
  double pitch_mm = 0; // taxel spacing (documentation and the simulator's taxel positions)
  int row0 = 0;        // top-left taxel's position in the stitched canvas, in taxels
  int col0 = 0;
  // Thickness of the pad's compliant skin in the simulator's pressure model (docs/sim.md,
  // "Taxel pressure"): a taxel is pressed where the touching surface comes within this distance of
  // the pad's face. 0.5 mm unless the layout's pad sets `layer_mm`.
  double layer_mm = 0.5;
  int taxels() const noexcept { return rows * cols; }
};

// How normalisation ranges are chosen (docs/tactile.md explains why Fixed is the default).
enum class NormMode {
  Fixed,     // each channel's range is the sensor's range: the same mapping for every frame
  PerFrame,  // each channel's range is that frame's min and max over all taxels of all pads
};
VTLA_API const char* norm_mode_name(NormMode mode);               // "fixed" | "per_frame"
VTLA_API NormMode parse_norm_mode(const std::string& text);       // Error listing the choices

// The resize to the encoder's input (cv::INTER_AREA or cv::INTER_LINEAR).
enum class Interp { Area, Linear };
VTLA_API const char* interp_name(Interp interp);                 // "area" | "linear"
VTLA_API Interp parse_interp(const std::string& text);

// A sensor layout (configs/sensors/<name>.yaml): the sensor, the pads in stitching order, and the
// canvas they are stitched into. Pads may not overlap; canvas cells no pad covers read as zero force.
struct VTLA_API TactileLayout {
  std::string name;
  std::string source;  // the file it came from
  SensorSpec sensor;
  std::vector<PadGeometry> pads;
  int canvas_rows = 0;  // the bounding box of all pads unless the file sets `canvas`
  int canvas_cols = 0;
  NormMode mode = NormMode::Fixed;     // `image.mode`
  Interp interpolation = Interp::Area; // `image.interpolation`
  int size = 224;                      // `image.size`: the encoder's input, square

  // Loads and checks a layout file; every problem is an Error naming file:line.
  static TactileLayout load(const std::string& path);
  static TactileLayout from_config(const ConfigNode& root);
  int pad_index(const std::string& name) const;  // -1 when absent
  int total_taxels() const;
  TactileFrame zero_frame() const;  // every taxel at zero force
};

// An 8-bit image, row-major, channels interleaved (HWC). Tactile images have 3 channels in the
// order (Fx, Fy, Fz); pictures for people are RGB.
struct VTLA_API Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<uint8_t> data;

  Image() = default;
  Image(int w, int h, int c, uint8_t fill = 0);
  uint8_t at(int row, int col, int ch) const { return data[(static_cast<size_t>(row) * width + col) * channels + ch]; }
  uint8_t& at(int row, int col, int ch) { return data[(static_cast<size_t>(row) * width + col) * channels + ch]; }
};

// A channel's normalisation range: value v maps to round((v - lo) / (hi - lo) * 255), clamped to
// [0, 255]; an empty range (hi == lo, a constant channel in per-frame mode) maps to 0.
struct VTLA_API ChannelRange {
  double lo = 0.0;
  double hi = 0.0;
};
VTLA_API uint8_t normalise_value(double value, const ChannelRange& range);
// The three ranges used for a frame under `mode` (checks the frame's shape and finiteness).
VTLA_API std::vector<ChannelRange> channel_ranges(const TactileLayout& layout, const TactileFrame& frame, NormMode mode);

// Normalises every taxel and places each pad's grid at its canvas offset: a canvas_cols x
// canvas_rows x 3 image. Errors name the pad and taxel (wrong count, NaN, Inf).
VTLA_API Image stitch(const TactileLayout& layout, const TactileFrame& frame, NormMode mode);
// cv::resize to width x height with the given interpolation (exactly what OpenCV computes).
VTLA_API Image resize(const Image& image, int width, int height, Interp interp);

struct VTLA_API ImageOptions {
  NormMode mode = NormMode::Fixed;
  int size = 224;
  Interp interpolation = Interp::Area;
};
// stitch() then resize() to size x size: the encoder's tactile input.
VTLA_API Image tactile_image(const TactileLayout& layout, const TactileFrame& frame, const ImageOptions& options);
VTLA_API ImageOptions default_options(const TactileLayout& layout);  // the layout's `image:` settings

// Pictures for people. `Colormap`: Fz through cv::COLORMAP_VIRIDIS (pressure; dark = no load).
// `Rgb`: the encoder's input itself shown as R = Fx, G = Fy, B = Fz (what Paxini's visualisers do).
enum class View { Colormap, Rgb };
VTLA_API const char* view_name(View view);
VTLA_API View parse_view(const std::string& text);
VTLA_API Image visualise(const Image& tactile, View view);  // RGB, same size
// Writes an RGB (or 1-channel) image as PNG, atomically (temp file + rename). Error on failure.
VTLA_API void write_png(const std::string& path, const Image& rgb);

// Reads per-taxel forces: a CSV with the header `pad,taxel,fx,fy,fz` and one row per taxel in
// newtons. Every pad and taxel of the layout must appear exactly once; a missing pad or taxel, a
// duplicate, an unknown pad, a taxel out of range, a non-numeric field or a NaN/Inf force is an
// Error naming the file, line, pad and taxel.
VTLA_API TactileFrame read_forces_csv(const std::string& path, const TactileLayout& layout);
VTLA_API TactileFrame parse_forces_csv(const std::string& text, const std::string& name, const TactileLayout& layout);

}  // namespace tactile
}  // namespace vtla

// Sensor layouts (configs/sensors/*.yaml): the sensor spec, the pads in stitching order with their
// taxel grids, and where each sits in the stitched canvas. Every error names file:line.
#include <algorithm>
#include <set>

#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile {

namespace {

// Bounds on what a layout may claim, checked before anything of that size is allocated: the
// shipped hand has 824 taxels on a 37 x 24 canvas. Each pad's grid and offset have their own
// bounds below; together they could still ask for billions of canvas cells or taxels.
constexpr size_t kMaxPads = 256;                       // names are checked pairwise for duplicates
constexpr int64_t kMaxTaxels = int64_t{1} << 16;       // all pads together
constexpr int64_t kMaxCanvasCells = int64_t{1} << 20;  // rows x cols of the stitched canvas

// Unknown keys are errors: a misspelt `pich_mm` must not silently fall back to a default.
void check_keys(const ConfigNode& node, const std::set<std::string>& allowed, const std::string& what) {
  if (!node.is_map()) throw Error(node.loc().str(), what + " must be a map");
  for (const auto& key : node.keys()) {
    if (allowed.count(key)) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw Error(node.key_loc(key).str(), "unknown key '" + key + "' in " + what + " (allowed: " + list + ")");
  }
}

// A [a, b] pair of ints or floats.
std::vector<int64_t> int_pair(const ConfigNode& node, const std::string& what) {
  std::vector<int64_t> v = node.as_int_list();
  if (v.size() != 2) throw Error(node.loc().str(), what + " must be a list of two integers");
  return v;
}

void read_range(const ConfigNode& sensor, const std::string& key, double& lo, double& hi) {
  const ConfigNode* n = sensor.find(key);
  if (!n) return;
  std::vector<double> v = n->as_float_list();
  if (v.size() != 2) throw Error(n->loc().str(), key + " must be [min, max] in newtons");
  lo = v[0];
  hi = v[1];
}

SensorSpec read_sensor(const ConfigNode& node) {
  check_keys(node, {"model", "resolution", "fx_range", "fy_range", "fz_range", "noise_std"}, "sensor");
  SensorSpec s;
  s.model = node.get_string("model", s.model);
  s.resolution = node.get_float("resolution", s.resolution);
  read_range(node, "fx_range", s.fx_min, s.fx_max);
  read_range(node, "fy_range", s.fy_min, s.fy_max);
  read_range(node, "fz_range", s.fz_min, s.fz_max);
  s.noise_std = node.get_float("noise_std", s.noise_std);
  s.validate(node.loc().str());
  return s;
}

PadGeometry read_pad(const ConfigNode& node, size_t index) {
  const std::string what = "pads[" + std::to_string(index) + "]";
  check_keys(node, {"name", "grid", "pitch_mm", "at", "layer_mm"}, what);
  PadGeometry p;
  p.name = node.at("name").as_string();
  if (p.name.empty() || p.name.find_first_of(", \t\"") != std::string::npos)
    throw Error(node.at("name").loc().str(), what + ": pad name '" + p.name + "' must be non-empty without commas, spaces or quotes");
  std::vector<int64_t> grid = int_pair(node.at("grid"), what + ".grid");
  if (grid[0] < 1 || grid[1] < 1 || grid[0] > 4096 || grid[1] > 4096)
    throw Error(node.at("grid").loc().str(), "pad '" + p.name + "': grid [rows, cols] must be 1..4096 each");
  p.rows = static_cast<int>(grid[0]);
  p.cols = static_cast<int>(grid[1]);
  p.pitch_mm = node.at("pitch_mm").as_float();
  if (!(p.pitch_mm > 0) || p.pitch_mm > 1000)
    throw Error(node.at("pitch_mm").loc().str(), "pad '" + p.name + "': pitch_mm must be in (0, 1000]");
  std::vector<int64_t> at = int_pair(node.at("at"), what + ".at");
  if (at[0] < 0 || at[1] < 0 || at[0] > 65536 || at[1] > 65536)
    throw Error(node.at("at").loc().str(), "pad '" + p.name + "': at [row, col] must be >= 0");
  p.row0 = static_cast<int>(at[0]);
  p.col0 = static_cast<int>(at[1]);
  p.layer_mm = node.get_float("layer_mm", p.layer_mm);
  if (!(p.layer_mm > 0) || p.layer_mm > 100)
    throw Error(node.at("layer_mm").loc().str(), "pad '" + p.name + "': layer_mm must be in (0, 100]");
  return p;
}

}  // namespace

TactileLayout TactileLayout::load(const std::string& path) {
  TactileLayout layout = from_config(load_config(path));
  layout.source = path;
  return layout;
}

TactileLayout TactileLayout::from_config(const ConfigNode& root) {
  check_keys(root, {"name", "description", "sensor", "image", "canvas", "pads"}, "sensor layout");
  TactileLayout L;
  L.source = root.loc().file;
  L.name = root.at("name").as_string();
  if (const ConfigNode* s = root.find("sensor")) L.sensor = read_sensor(*s);
  if (const ConfigNode* img = root.find("image")) {
    check_keys(*img, {"mode", "interpolation", "size"}, "image");
    if (const ConfigNode* m = img->find("mode")) {
      try {
        L.mode = parse_norm_mode(m->as_string());
      } catch (const Error& e) {
        throw Error(m->loc().str(), e.message());
      }
    }
    if (const ConfigNode* i = img->find("interpolation")) {
      try {
        L.interpolation = parse_interp(i->as_string());
      } catch (const Error& e) {
        throw Error(i->loc().str(), e.message());
      }
    }
    if (const ConfigNode* sz = img->find("size")) {
      int64_t size = sz->as_int();
      if (size < 1 || size > 8192) throw Error(sz->loc().str(), "image.size must be 1..8192");
      L.size = static_cast<int>(size);
    }
  }

  const ConfigNode& pads = root.at("pads");
  if (!pads.is_sequence() || pads.size() == 0) throw Error(pads.loc().str(), "pads must be a non-empty list");
  if (pads.size() > kMaxPads)
    throw Error(pads.loc().str(), std::to_string(pads.size()) + " pads, above the limit of " + std::to_string(kMaxPads));
  int rows = 0, cols = 0;
  int64_t taxels = 0;
  for (size_t i = 0; i < pads.size(); ++i) {
    PadGeometry p = read_pad(pads[i], i);
    if (L.pad_index(p.name) >= 0) throw Error(pads[i].at("name").loc().str(), "duplicate pad '" + p.name + "'");
    taxels += p.taxels();
    if (taxels > kMaxTaxels)
      throw Error(pads[i].at("grid").loc().str(), "pad '" + p.name + "' brings the layout to " + std::to_string(taxels) +
                                                      " taxels, above the limit of " + std::to_string(kMaxTaxels));
    rows = std::max(rows, p.row0 + p.rows);
    cols = std::max(cols, p.col0 + p.cols);
    L.pads.push_back(p);
  }
  const ConfigNode* canvas = root.find("canvas");
  if (canvas) {
    std::vector<int64_t> rc = int_pair(*canvas, "canvas");
    if (rc[0] < rows || rc[1] < cols)
      throw Error(canvas->loc().str(), "canvas [" + std::to_string(rc[0]) + ", " + std::to_string(rc[1]) +
                                           "] does not hold every pad (needs at least [" + std::to_string(rows) + ", " +
                                           std::to_string(cols) + "])");
    if (rc[0] > kMaxCanvasCells || rc[1] > kMaxCanvasCells || rc[0] * rc[1] > kMaxCanvasCells)
      throw Error(canvas->loc().str(), "canvas [" + std::to_string(rc[0]) + ", " + std::to_string(rc[1]) +
                                           "] is above the limit of " + std::to_string(kMaxCanvasCells) + " cells");
    rows = static_cast<int>(rc[0]);
    cols = static_cast<int>(rc[1]);
  } else if (static_cast<int64_t>(rows) * cols > kMaxCanvasCells) {
    throw Error(pads.loc().str(), "the pads span a canvas of [" + std::to_string(rows) + ", " + std::to_string(cols) +
                                      "], above the limit of " + std::to_string(kMaxCanvasCells) + " cells");
  }
  L.canvas_rows = rows;
  L.canvas_cols = cols;

  // Pads may not overlap: each canvas cell shows at most one taxel.
  std::vector<int> owner(static_cast<size_t>(rows) * cols, -1);
  for (size_t i = 0; i < L.pads.size(); ++i) {
    const PadGeometry& p = L.pads[i];
    for (int r = 0; r < p.rows; ++r)
      for (int c = 0; c < p.cols; ++c) {
        int& o = owner[static_cast<size_t>(p.row0 + r) * cols + p.col0 + c];
        if (o >= 0)
          throw Error(pads[i].at("at").loc().str(), "pad '" + p.name + "' overlaps pad '" + L.pads[o].name +
                                                        "' at canvas cell [" + std::to_string(p.row0 + r) + ", " +
                                                        std::to_string(p.col0 + c) + "]");
        o = static_cast<int>(i);
      }
  }
  return L;
}

int TactileLayout::pad_index(const std::string& pad) const {
  for (size_t i = 0; i < pads.size(); ++i)
    if (pads[i].name == pad) return static_cast<int>(i);
  return -1;
}

int TactileLayout::total_taxels() const {
  int n = 0;
  for (const auto& p : pads) n += p.taxels();
  return n;
}

TactileFrame TactileLayout::zero_frame() const {
  TactileFrame f;
  for (const auto& p : pads) f.pads.emplace_back(static_cast<size_t>(p.taxels()));
  return f;
}

}  // namespace vtla::tactile

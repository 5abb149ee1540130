// ObjTac sensors: the known sensors, the trial record (trial_<K>/sensor.yaml), the layout each
// sensor's forces are read through, and the check that a folder has every sensor a cross-sensor
// objective needs.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>

#include "objtac/sensor_record.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/sensors.hpp"

namespace vtla {

namespace fs = std::filesystem;

const std::vector<ObjTacSensor>& objtac_sensors() {
  // One fingertip pad per sensor. The hand's index fingertip is the first tip of its layout's
  // stitching order; every tip of paxini_hand.yaml has the same 7 x 5 grid.
  static const std::vector<ObjTacSensor> kSensors = {
      {"paxini_gripper", "paxini_gripper.yaml", "left_pad"},
      {"paxini_hand", "paxini_hand.yaml", "index_tip_pad"},
  };
  return kSensors;
}

const std::string& objtac_primary_sensor() { return objtac_sensors().front().name; }

std::string objtac_sensor_names() {
  std::string out;
  for (const ObjTacSensor& s : objtac_sensors()) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

const ObjTacSensor& objtac_sensor(const std::string& name, const std::string& where) {
  for (const ObjTacSensor& s : objtac_sensors())
    if (s.name == name) return s;
  throw Error(where, "sensor '" + name + "' is not one of " + objtac_sensor_names());
}

namespace {

const std::vector<std::string> kRecordKeys = {"name", "layout", "pad"};

}  // namespace

std::string read_objtac_trial_sensor(const std::string& trial_dir) {
  const fs::path path = fs::path(trial_dir) / "sensor.yaml";
  std::error_code ec;
  if (!fs::exists(path, ec)) return objtac_primary_sensor();
  const ConfigNode root = parse_yaml_file(path.string());
  if (!root.is_map())
    throw Error(root.loc().str().empty() ? path.string() : root.loc().str(), "sensor.yaml must be a map of name, layout, pad");
  for (const std::string& k : root.keys())
    if (std::find(kRecordKeys.begin(), kRecordKeys.end(), k) == kRecordKeys.end())
      throw Error(root.key_loc(k).str(), "unknown key '" + k + "' (expected name, layout, pad)");
  auto get = [&](const std::string& key) -> const ConfigNode& {
    const ConfigNode& n = root.at(key);  // "file:line: missing key" when absent
    if (!n.is_scalar() || n.as_string().empty()) throw Error(n.loc().str(), key + " must be a non-empty string");
    return n;
  };
  const ConfigNode& name = get("name");
  const ObjTacSensor& s = objtac_sensor(name.as_string(), name.loc().str());
  const ConfigNode& layout = get("layout");
  if (layout.as_string() != s.layout)
    throw Error(layout.loc().str(), "layout '" + layout.as_string() + "' is not sensor " + s.name + "'s (" + s.layout + ")");
  const ConfigNode& pad = get("pad");
  if (pad.as_string() != s.pad)
    throw Error(pad.loc().str(), "pad '" + pad.as_string() + "' is not sensor " + s.name + "'s (" + s.pad + ")");
  return s.name;
}

namespace objtac {

void check_trial_sensor(const std::string& sensor, int64_t n_taxels, const std::string& where) {
  const ObjTacSensorLayout& L = objtac_sensor_layout(objtac_sensor(sensor, where).name);
  if (n_taxels != L.taxels())
    throw Error(where, "tactile forces have " + std::to_string(n_taxels) + " taxels, sensor " + sensor + "'s pad " +
                           L.sensor.pad + " has " + std::to_string(L.taxels()));
}

void write_sensor_record(const std::string& dir, const std::string& sensor) {
  const ObjTacSensor& s = objtac_sensor(sensor, dir);
  ConfigNode root = ConfigNode::map();
  root.set("name", ConfigNode::scalar(s.name));
  root.set("layout", ConfigNode::scalar(s.layout));
  root.set("pad", ConfigNode::scalar(s.pad));
  const std::string path = (fs::path(dir) / "sensor.yaml").string();
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os << to_yaml(root);
  os.flush();
  if (!os) throw Error(path, "cannot write");
}

}  // namespace objtac

const ObjTacSensorLayout& objtac_sensor_layout(const std::string& sensor) {
  static std::mutex mu;
  static std::map<std::string, std::unique_ptr<ObjTacSensorLayout>> cache;
  const ObjTacSensor& s = objtac_sensor(sensor);
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache.find(s.name);
  if (it != cache.end()) return *it->second;
  auto L = std::make_unique<ObjTacSensorLayout>();
  L->sensor = s;
  const std::string relative = "sensors/" + s.layout;
  for (const std::string& dir : default_config_dirs()) {
    const fs::path p = fs::path(dir) / relative;
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) {
      L->path = p.string();
      break;
    }
  }
  if (L->path.empty()) {
    std::string dirs;
    for (const std::string& dir : default_config_dirs()) dirs += (dirs.empty() ? "" : ", ") + dir;
    throw Error(relative, "layout of ObjTac sensor " + s.name + " not found in the config directories (" + dirs +
                              "; set $VTLA_CONFIG_PATH)");
  }
  L->layout = tactile::TactileLayout::load(L->path);
  L->pad = L->layout.pad_index(s.pad);
  if (L->pad < 0) throw Error(L->path, "layout has no pad '" + s.pad + "' (ObjTac sensor " + s.name + ")");
  L->pad_layout = L->layout;
  tactile::PadGeometry g = L->layout.pads[static_cast<size_t>(L->pad)];
  g.row0 = g.col0 = 0;
  L->pad_layout.pads = {g};
  L->pad_layout.canvas_rows = g.rows;
  L->pad_layout.canvas_cols = g.cols;
  return *cache.emplace(s.name, std::move(L)).first->second;
}

void require_objtac_sensors(const ObjTacDataset& data, const std::vector<std::string>& sensors) {
  if (sensors.empty()) return;
  std::string all;
  for (const std::string& s : sensors) all += (all.empty() ? "" : ",") + objtac_sensor(s, data.root()).name;
  const std::string hint = "generate it with `vtla datagen objtac --sensors " + all + "`";
  if (data.objects().empty()) throw Error(data.root(), "has no ObjTac objects (folders with a meta.yaml); " + hint);
  std::string present;
  for (const std::string& s : data.sensors()) present += (present.empty() ? "" : ", ") + s;
  for (const std::string& s : sensors) {
    if (data.trials_of(s).empty())
      throw Error(data.root(), "has no trials touched by '" + s + "' (sensors present: " + present + "); " + hint);
    // Every object needs it: a cross-sensor positive is the same object felt by another sensor.
    size_t lacking = 0;
    const ObjTacObject* first = nullptr;
    for (const ObjTacObject& o : data.objects())
      if (std::find(o.trial_sensors.begin(), o.trial_sensors.end(), s) == o.trial_sensors.end()) {
        if (!first) first = &o;
        ++lacking;
      }
    if (first)
      throw Error(first->dir, "has no trials touched by '" + s + "' (" + std::to_string(lacking) + " of " +
                                  std::to_string(data.objects().size()) + " objects of " + data.root() +
                                  " lack it; cross-sensor matching needs every object touched by each sensor); " + hint);
  }
}

}  // namespace vtla

// vtla tactile stability: how steady each pad's pressure picture is while it is pressed, over the
// demos of an episode file (the normal-force centroid, its moves between steps, the pressed area).
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/tactile/contact_stats.hpp"

namespace vtla::cli {

namespace {

struct StabilityArgs {
  std::string file, layout, group, demo, csv;
  double min_force = 1.0;
};

void stability(const StabilityArgs& a) {
  const tactile::TactileLayout layout = tactile::TactileLayout::load(a.layout);
  EpisodeReader::verify_in_child(a.file);  // a file that crashes libhdf5 is refused, not fatal
  EpisodeReader reader(a.file);
  std::vector<std::string> demos = reader.demos();
  if (!a.demo.empty()) {
    if (std::find(demos.begin(), demos.end(), a.demo) == demos.end()) throw Error(a.file, "has no demo '" + a.demo + "'");
    demos = {a.demo};
  }
  if (demos.empty()) throw Error(a.file, "has no demos");
  const double threshold = layout.sensor.resolution;  // one sensor unit counts as pressed
  std::ostringstream csv;
  csv << "demo,step,pad,fz_total,row,col,active,axis_deg,major,minor\n";
  csv << std::setprecision(6);
  for (const std::string& demo : demos) {
    const Episode ep = reader.read(demo, false);
    std::string group = a.group;
    if (group.empty()) {
      if (ep.tactile.size() != 1) {
        std::string names;
        for (const auto& [k, v] : ep.tactile) names += (names.empty() ? "" : ", ") + k;
        throw Error(a.file, demo + " has " + std::to_string(ep.tactile.size()) + " tactile groups (" +
                                (names.empty() ? "none" : names) + "): name one with --group");
      }
      group = ep.tactile.begin()->first;
    }
    const auto it = ep.tactile.find(group);
    if (it == ep.tactile.end()) throw Error(a.file, demo + " has no tactile group '" + group + "'");
    const FloatArray& f = it->second;
    const int64_t taxels = f.shape.size() == 3 ? f.shape[1] : -1;
    if (taxels != layout.total_taxels())
      throw Error(a.file, demo + "/obs/tactile/" + group + " has " + std::to_string(taxels) + " taxels per step; layout '" +
                              layout.name + "' (" + a.layout + ") has " + std::to_string(layout.total_taxels()));
    const int64_t T = f.shape[0];
    std::cout << demo << " (" << ep.attrs.object << ", " << T << " steps):\n";
    int64_t offset = 0;
    for (const tactile::PadGeometry& pad : layout.pads) {
      std::vector<tactile::PadPressure> steps;
      for (int64_t t = 0; t < T; ++t) {
        std::vector<tactile::Force3> map(static_cast<size_t>(pad.taxels()));
        for (int k = 0; k < pad.taxels(); ++k) {
          const float* v = f.data.data() + (t * taxels + offset + k) * 3;
          map[static_cast<size_t>(k)] = {v[0], v[1], v[2]};
        }
        steps.push_back(tactile::pad_pressure(map, pad.rows, pad.cols, threshold));
        const tactile::PadPressure& p = steps.back();
        csv << demo << ',' << t << ',' << pad.name << ',' << p.fz_total << ',' << p.row << ',' << p.col << ',' << p.active
            << ',' << p.axis_deg << ',' << p.major << ',' << p.minor << '\n';
      }
      offset += pad.taxels();
      std::cout << "  " << pad.name << ": " << tactile::hold_stability(steps, a.min_force).summary() << "\n";
    }
  }
  if (!a.csv.empty()) {
    eval::write_text_atomic(a.csv, csv.str());
    std::cout << "per-step rows -> " << a.csv << "\n";
  }
}

}  // namespace

void add_tactile_stability(CLI::App& tactile) {
  auto args = std::make_shared<StabilityArgs>();
  auto* s = tactile.add_subcommand("stability",
                                   "Steadiness of each pad's pressure centroid and pressed area over recorded episodes");
  s->add_option("file", args->file, "Episode HDF5 (vtla datagen demos)")->required();
  s->add_option("--layout", args->layout, "Sensor layout of the tactile group (configs/sensors/<name>.yaml)")->required();
  s->add_option("--group", args->group, "Tactile group (default: the only one)");
  s->add_option("--demo", args->demo, "One demo (default: all)");
  s->add_option("--min-force", args->min_force, "A pad counts as pressed from this total normal force [N] (default 1)")
      ->check(CLI::PositiveNumber);
  s->add_option("--csv", args->csv, "Write per-step rows (demo, step, pad, fz_total, row, col, active, axis_deg, major, minor)");
  s->callback([args] { stability(*args); });
}

}  // namespace vtla::cli

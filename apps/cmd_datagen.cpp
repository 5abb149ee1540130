// vtla datagen <dataset>: synthetic datasets from the simulator. Each dataset is one verb added by
// its own function (objtac below; the benchmark's demos in cmd_datagen_demos.cpp).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac/sensors.hpp"
#include "vtla/synth/objtac.hpp"

namespace vtla::cli {

namespace {

struct ObjTacArgs {
  std::string out, objects, layout;
  std::vector<std::string> sensors;  // empty = the primary sensor alone
  double scale = 1.0;
  uint64_t seed = 0;
  int width = 0, height = 0;
  size_t limit = 0;
  bool quiet = false;
};

void objtac(const ObjTacArgs& a) {
  const std::string table = a.objects.empty() ? synth::find_config("datasets/objtac_objects.yaml") : a.objects;
  std::vector<synth::ObjectSpec> objects = synth::load_object_table(table);
  if (a.limit > 0 && a.limit < objects.size()) objects.resize(a.limit);
  synth::TouchOptions opt;
  opt.scale = a.scale;
  opt.seed = a.seed;
  opt.width = a.width;
  opt.height = a.height;
  opt.layout = a.layout;
  // --layout is the custom single fingertip (no sensor record); otherwise every trial records its
  // sensor, by default the primary one alone.
  if (a.layout.empty()) opt.sensors = a.sensors.empty() ? std::vector<std::string>{objtac_primary_sensor()} : a.sensors;
  ProgressBar bar("trials");
  const auto t0 = std::chrono::steady_clock::now();
  synth::GenerateReport rep;
  try {
    rep = synth::generate_objtac(a.out, objects, opt, [&](const synth::GenerateProgress& p) {
      if (!a.quiet) bar.update(p.trials_done, p.trials_total, p.current);
    });
  } catch (const sim::EglError& e) {
    // Video is part of the ObjTac format, so there is no video-less fallback.
    throw Error("vtla datagen objtac", std::string("needs headless EGL rendering for the trials' video (") + e.what() +
                                           "); install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri)");
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "objtac: " << rep.objects << " objects, " << rep.trials << " trials, " << rep.tactile_samples
            << " tactile samples (60 Hz), " << rep.frames << " video frames (30 FPS), " << rep.sim_seconds
            << " s simulated in " << rep.steps << " steps, " << s << " s wall -> " << a.out << "\n";
  for (const synth::GenerateSensorReport& r : rep.sensors)
    if (!r.sensor.empty())
      std::cout << "  sensor " << r.sensor << ": " << r.trials << " trials, " << r.tactile_samples << " tactile samples, "
                << r.frames << " video frames\n";
}

void add_objtac(CLI::App& datagen) {
  auto a = std::make_shared<ObjTacArgs>();
  auto* c = datagen.add_subcommand("objtac", "Synthetic ObjTac: fingertip pads press and slide on the paper's 56 objects");
  c->add_option("--out", a->out, "Output folder (must not exist or be empty)")->required();
  c->add_option("--scale", a->scale, "Duration scale: 1 = paper scale (10-60 s trials); 0.02 for tests")->check(CLI::Range(0.001, 10.0));
  c->add_option("--seed", a->seed, "Seed: the same seed gives the same dataset");
  c->add_option("--objects", a->objects, "Object table (default: configs/datasets/objtac_objects.yaml)");
  auto* sensors = c->add_option("--sensors", a->sensors,
                                "Sensors touching every object, each with its own trials: " + objtac_sensor_names() +
                                    " (comma-separated; default: paxini_gripper)")
                      ->delimiter(',');
  auto* layout = c->add_option("--layout", a->layout,
                               "A custom layout whose left_pad the fingertip carries, trials without a sensor record "
                               "(instead of --sensors)");
  layout->excludes(sensors);
  c->add_option("--width", a->width, "Video width (default 224, or 64 below scale 0.25)")->check(CLI::Range(2, 4096));
  c->add_option("--height", a->height, "Video height")->check(CLI::Range(2, 4096));
  c->add_option("--limit", a->limit, "Only the first N objects of the table");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] {
    if ((a->width > 0) != (a->height > 0)) throw Error("vtla datagen objtac", "give both --width and --height, or neither");
    for (const std::string& name : a->sensors) objtac_sensor(name, "--sensors");
    objtac(*a);
  });
}

}  // namespace

void add_datagen_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("datagen", "Synthetic datasets from the MuJoCo simulator");
  cmd->require_subcommand(1);
  add_objtac(*cmd);
  add_datagen_demos(*cmd);
  add_datagen_vl_corpus(*cmd);
}

}  // namespace vtla::cli

// vtla datagen <dataset>: synthetic datasets from the simulator. Each dataset is one verb added by
// its own function below (objtac now; the manipulation benchmark's demos beside it later).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/objtac_synth.hpp"

namespace vtla::cli {

namespace {

// A one-line progress bar on stderr: redrawn in place on a terminal, one line per tenth otherwise.
class ProgressBar {
 public:
  explicit ProgressBar(std::string unit) : unit_(std::move(unit)), tty_(isatty(STDERR_FILENO) != 0), t0_(clock::now()) {}
  void update(size_t done, size_t total, const std::string& what) {
    const double s = std::chrono::duration<double>(clock::now() - t0_).count();
    const bool last = done >= total;
    if (!tty_ && !last && done * 10 / std::max<size_t>(total, 1) == shown_) return;
    shown_ = done * 10 / std::max<size_t>(total, 1);
    const double rate = s > 0 ? static_cast<double>(done) / s : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
    const int width = 30, fill = total ? static_cast<int>(width * done / total) : width;
    std::string bar(static_cast<size_t>(fill), '=');
    bar.resize(width, ' ');
    char line[256];
    std::snprintf(line, sizeof line, "[%s] %zu/%zu %s  %.2f %s/s  ETA %d:%02d  %s", bar.c_str(), done, total, unit_.c_str(),
                  rate, unit_.c_str(), static_cast<int>(eta) / 60, static_cast<int>(eta) % 60, what.c_str());
    std::cerr << (tty_ ? "\r\033[K" : "") << line << (tty_ && !last ? "" : "\n") << std::flush;
  }

 private:
  using clock = std::chrono::steady_clock;
  std::string unit_;
  bool tty_;
  clock::time_point t0_;
  size_t shown_ = 0;
};

struct ObjTacArgs {
  std::string out, objects, layout;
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
}

void add_objtac(CLI::App& datagen) {
  auto a = std::make_shared<ObjTacArgs>();
  auto* c = datagen.add_subcommand("objtac", "Synthetic ObjTac: a fingertip pad presses and slides on the paper's 56 objects");
  c->add_option("--out", a->out, "Output folder (must not exist or be empty)")->required();
  c->add_option("--scale", a->scale, "Duration scale: 1 = paper scale (10-60 s trials); 0.02 for tests")->check(CLI::Range(0.001, 10.0));
  c->add_option("--seed", a->seed, "Seed: the same seed gives the same dataset");
  c->add_option("--objects", a->objects, "Object table (default: configs/datasets/objtac_objects.yaml)");
  c->add_option("--layout", a->layout, "Sensor layout whose left_pad the fingertip carries (default: paxini_gripper)");
  c->add_option("--width", a->width, "Video width (default 224, or 64 below scale 0.25)")->check(CLI::Range(2, 4096));
  c->add_option("--height", a->height, "Video height")->check(CLI::Range(2, 4096));
  c->add_option("--limit", a->limit, "Only the first N objects of the table");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] {
    if ((a->width > 0) != (a->height > 0)) throw Error("vtla datagen objtac", "give both --width and --height, or neither");
    objtac(*a);
  });
}

}  // namespace

void add_datagen_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("datagen", "Synthetic datasets from the MuJoCo simulator");
  cmd->require_subcommand(1);
  add_objtac(*cmd);
}

}  // namespace vtla::cli

#pragma once
// Synthetic ObjTac (docs/data.md, "Synthetic ObjTac"): a MuJoCo touch process over the paper's 56
// objects. Each object is a static MuJoCo body whose contact parameters follow its labels —
// friction from the material, contact stiffness (solref/solimp) from the hardness, a field of
// small surface bumps from the roughness — and whose colour/texture follows the material with
// jitter. A fingertip carrying one Paxini-style taxel pad (the gripper's, or the hand's fingertip pad
// for a second sensor touching the same objects), driven by three slide joints under an
// impedance/force controller, presses, holds and slides on the object's top in cycles; the pad's
// forces (through the sensor model: 0.1 N quantisation) are sampled at 60 Hz and a camera renders
// 30 FPS. Built with VTLA_WITH_SIM (MuJoCo, EGL).
//
//   auto objects = synth::load_object_table("configs/datasets/objtac_objects.yaml");
//   synth::TouchOptions opt;  opt.scale = 0.02;  opt.seed = 7;
//   opt.sensors = {"paxini_gripper", "paxini_hand"};               // two sensors touch each object
//   synth::generate_objtac("out/objtac", objects, opt);           // the ObjTac folder format
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vtla/export.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/sim/sim.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::synth {

// One row of the object table (configs/datasets/objtac_objects.yaml).
struct VTLA_API ObjectSpec {
  std::string name, material, roughness, hardness;  // labels as in meta.yaml
  std::string shape;                                // box | cylinder | hcylinder | sphere | ellipsoid
  sim::Vec3 size{0.05, 0.05, 0.05};                 // full extents in metres (x, y, z)
};
// Loads and checks the table: every problem is an Error naming file:line (unknown key, bad label,
// bad shape, non-positive size, duplicate name).
VTLA_API std::vector<ObjectSpec> load_object_table(const std::string& path);

// What the labels (and a per-object seed, for jitter) make of an object in the simulator.
struct VTLA_API ObjectPhysics {
  double friction = 0.5;                  // sliding friction coefficient
  std::array<double, 2> solref{0.004, 1.0};
  std::array<double, 5> solimp{0.95, 0.99, 0.001, 0.5, 2.0};
  double bump_height = 0.0;               // m; 0 = smooth (no bumps)
  double bump_spacing = 0.0;              // m between bump centres
};
VTLA_API ObjectPhysics object_physics(const ObjectSpec& spec, uint64_t seed);
VTLA_API sim::MaterialSpec object_appearance(const ObjectSpec& spec, uint64_t seed);
// meta.yaml for the object, with a description drawn from templates (material, roughness and
// hardness words) by `seed`.
VTLA_API ObjectMeta object_meta(const ObjectSpec& spec, uint64_t seed);

struct VTLA_API TouchOptions {
  double scale = 1.0;        // durations (and, below 0.25, the default video size) shrink with it
  uint64_t seed = 0;
  int width = 0, height = 0; // video size; 0 = 224 x 224 at scale >= 0.25, else 64 x 64
  bool video = true;         // false: no renderer (benchmarks only; the format needs video)
  std::string layout;        // sensor layout; "" = configs/sensors/paxini_gripper.yaml of the source tree
  std::string pad = "left_pad";  // which pad of the layout the fingertip carries
  int min_trials = 2, max_trials = 5;
  // generate_objtac only: the ObjTac sensors (vtla/objtac/sensors.hpp) that touch every object, each
  // with its own 2-5 trials (own plans and seeds) recording the sensor in sensor.yaml; the fingertip
  // carries the sensor's pad (layout and pad above are then not used). Empty: one fingertip with
  // layout/pad above and no sensor record (read as paxini_gripper), the format before sensors.
  std::vector<std::string> sensors;
};

// One press-hold-slide-lift cycle: where the fingertip lands (x0, y0 on the object's top, m), how
// hard it presses (N) and how fast (m/s), how long it holds (s), and which way (rad), how fast and
// how long it slides. Drawn from the trial seed.
struct VTLA_API TouchCycle {
  double x0 = 0, y0 = 0;
  double press_force = 3.0, press_speed = 0.005, hold_s = 0.5;
  double slide_dir = 0.0, slide_speed = 0.01, slide_s = 1.0;
};
struct VTLA_API TrialPlan {
  double duration = 20.0;  // s, nominal (the cycles are drawn to fill it)
  std::vector<TouchCycle> cycles;
};

struct VTLA_API TrialStats {
  int64_t steps = 0, tactile_samples = 0, frames = 0, cycles = 0;
  double sim_seconds = 0.0, max_fz = 0.0;
};

// One object's scene (floor, lights, camera "front", the object, the fingertip) and its touch
// controller. Trials reset the scene and run their plan.
class VTLA_API TouchProcess {
 public:
  // `renderer`, when given (and options.video), is attached to this object's scene and used instead
  // of a renderer of its own (generate_objtac passes one through all objects: a new EGL renderer
  // costs ~0.3 s on llvmpipe). It must outlive the process, and its size wins over options'.
  TouchProcess(const ObjectSpec& spec, const TouchOptions& options, uint64_t object_seed, sim::Renderer* renderer = nullptr);
  TouchProcess(TouchProcess&&) noexcept;
  ~TouchProcess();

  const ObjectSpec& spec() const noexcept;
  const ObjectPhysics& physics() const noexcept;
  sim::Scene& scene();
  std::string mjcf() const;  // the scene's MJCF text
  TrialPlan plan(uint64_t trial_seed) const;
  // Runs the plan; tactile at 60 Hz (and video at 30 FPS unless options.video is false) into
  // `trial`. Error when the simulation diverges.
  TrialStats run(const TrialPlan& plan, ObjTacTrial& trial);
  double surface_height(double x, double y) const;
  // Hands the renderer this process made over to the caller (who keeps it alive while this process
  // runs and may pass it to the next object's TouchProcess). Null when it had none of its own.
  std::unique_ptr<sim::Renderer> release_renderer();  // the object's top (without bumps), world z

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

struct VTLA_API GenerateProgress {
  size_t objects_done = 0, objects_total = 0;
  size_t trials_done = 0, trials_total = 0;
  std::string current;  // the object being touched
};
struct VTLA_API GenerateSensorReport {
  std::string sensor;  // "" when options.sensors is empty (no record)
  size_t trials = 0;
  int64_t tactile_samples = 0, frames = 0;
};
struct VTLA_API GenerateReport {
  size_t objects = 0, trials = 0;
  int64_t tactile_samples = 0, frames = 0, steps = 0;
  double sim_seconds = 0.0;
  std::vector<GenerateSensorReport> sensors;  // one per sensor, in objtac_sensors() order
};
// Writes every object (meta.yaml) and its 2-5 trials per sensor under `out` through the ObjTac
// writers: trial_0.. for the first sensor of objtac_sensors() order, the next sensor's after them.
// The primary sensor's trials use the seeds of a single-sensor run, so adding a sensor leaves them
// byte for byte as they were. Deterministic for a given options.seed. `progress` is called after
// each trial.
VTLA_API GenerateReport generate_objtac(const std::string& out, const std::vector<ObjectSpec>& objects,
                                        const TouchOptions& options,
                                        const std::function<void(const GenerateProgress&)>& progress = {});

// A file under the config directories (vtla/core/config_dirs.hpp: $VTLA_CONFIG_PATH, the installed
// share/vtla/configs, the source tree's configs/), e.g. "datasets/objtac_objects.yaml".
VTLA_API std::string find_config(const std::string& relative);

// Seeds derived from one seed (splitmix64): the same (seed, a, b) always gives the same stream.
VTLA_API uint64_t derive_seed(uint64_t seed, uint64_t a, uint64_t b = 0);

}  // namespace vtla::synth

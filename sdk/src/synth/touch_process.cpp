// The touch process: one object's scene (SceneBuilder) and a fingertip controller that presses,
// holds, slides and lifts in cycles while the pad's taxel forces are sampled at 60 Hz and a camera
// renders at 30 FPS. The time step is 1/600 s, so samples fall on whole steps (every 10th and 20th)
// and tactile and video timestamps share one clock exactly.
//
// The fingertip is a body on three slide joints (x, y, z) with motors. Each step the controller sets
// motor forces: a spring toward the commanded position (joint damping does the damping, integrated
// implicitly by MuJoCo) plus gravity compensation. Pressing moves the z command down at the press
// speed until the pad's normal force reaches the target; holding and sliding then adjust the z
// command by an integral force loop, like a hand keeping a steady press. Stiff objects reach the
// target after a short travel, soft ones after a long one; bumps under a sliding pad move across
// the taxels; friction sets the shear.
#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>

#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/synth/objtac.hpp"

namespace vtla::synth {

namespace {

constexpr double kDt = 1.0 / 600.0;
constexpr int kTactileEvery = 10;  // 60 Hz
constexpr int kVideoEvery = 20;    // 30 FPS
constexpr double kTipMass = 0.2;   // kg, the pad geom; the visual finger adds 1 g
constexpr double kKpXY = 3000.0, kKpZ = 3000.0;  // N/m
constexpr double kDamping = 45.0;  // N s/m, about 0.9 critical for 0.2 kg at 3000 N/m
constexpr double kForceGain = 0.01;  // m/(N s), the integral force loop
constexpr double kContactForce = 0.03;  // N: the pad touches

double uniform(std::mt19937_64& r, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(r() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

std::string find_config(const std::string& relative) {
  for (const std::string& dir : default_config_dirs()) {
    const std::filesystem::path p = std::filesystem::path(dir) / relative;
    if (std::filesystem::is_regular_file(p)) return p.string();
  }
  std::string dirs;
  for (const std::string& dir : default_config_dirs()) dirs += (dirs.empty() ? "" : ", ") + dir;
  throw Error(relative, "not found in the config directories (" + dirs + "; set $VTLA_CONFIG_PATH)");
}

namespace {

}  // namespace

struct TouchProcess::Impl {
  ObjectSpec spec;
  TouchOptions opt;
  ObjectPhysics phys;
  std::string xml;
  std::unique_ptr<sim::Scene> scene;
  std::unique_ptr<sim::TaxelPad> pad;
  std::unique_ptr<sim::Renderer> renderer;  // owned, or
  sim::Renderer* cam = nullptr;               // the one in use (owned or shared)
  tactile::SensorSpec sensor;
  uint64_t seed = 0;
  double f = 1.0;          // phase-duration factor: clamp(scale, 0.1, 1)
  double lim_x = 0, lim_y = 0;  // how far from the top's centre the pad may go
  int jx = 0, jy = 0, jz = 0, camera = -1;

  double top(double x, double y) const {
    const sim::Vec3& s = spec.size;
    const double ninf = -std::numeric_limits<double>::infinity();
    if (spec.shape == "box") return (std::abs(x) <= s[0] / 2 && std::abs(y) <= s[1] / 2) ? s[2] : ninf;
    if (spec.shape == "cylinder") return (x * x + y * y <= s[0] * s[0] / 4) ? s[2] : ninf;
    if (spec.shape == "hcylinder") {
      const double R = s[1] / 2;
      return (std::abs(x) <= s[0] / 2 && std::abs(y) <= R) ? R + std::sqrt(R * R - y * y) : ninf;
    }
    if (spec.shape == "sphere") {
      const double R = s[0] / 2, q = R * R - x * x - y * y;
      return q >= 0 ? R + std::sqrt(q) : ninf;
    }
    const double a = s[0] / 2, b = s[1] / 2, c = s[2] / 2, q = 1 - (x / a) * (x / a) - (y / b) * (y / b);
    return q >= 0 ? c + c * std::sqrt(q) : ninf;  // ellipsoid
  }
};

TouchProcess::TouchProcess(const ObjectSpec& spec, const TouchOptions& options, uint64_t object_seed, sim::Renderer* shared)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.spec = spec;
  I.opt = options;
  I.seed = object_seed;
  if (!(options.scale > 0.0) || options.scale > 10.0) throw Error("touch process", "scale must be in (0, 10]");
  I.f = std::min(1.0, std::max(0.1, options.scale));
  if (I.opt.width <= 0 || I.opt.height <= 0) I.opt.width = I.opt.height = options.scale >= 0.25 ? 224 : 64;
  if (shared && options.video) I.opt.width = shared->width(), I.opt.height = shared->height();
  I.phys = object_physics(spec, object_seed);
  const std::string layout_path = options.layout.empty() ? find_config("sensors/paxini_gripper.yaml") : options.layout;
  const tactile::TactileLayout layout = tactile::TactileLayout::load(layout_path);
  const int pi = layout.pad_index(options.pad);
  if (pi < 0) throw Error(layout_path, "layout has no pad '" + options.pad + "' for the fingertip");
  const tactile::PadGeometry& pg = layout.pads[static_cast<size_t>(pi)];
  I.sensor = layout.sensor;

  // Reach on the top: a box keeps the pad (about 20 x 30 mm) over its face; round tops keep it
  // near the crown.
  const sim::Vec3& s = spec.size;
  if (spec.shape == "box") I.lim_x = s[0] / 2 - 0.011, I.lim_y = s[1] / 2 - 0.016;
  else if (spec.shape == "hcylinder") I.lim_x = s[0] / 2 - 0.016, I.lim_y = 0.2 * s[1] / 2;
  else if (spec.shape == "cylinder") I.lim_x = I.lim_y = 0.5 * s[0] / 2 - 0.005;
  else I.lim_x = 0.25 * s[0] / 2, I.lim_y = 0.25 * s[1] / 2;
  I.lim_x = std::min(0.03, std::max(0.001, I.lim_x));
  I.lim_y = std::min(0.03, std::max(0.001, I.lim_y));

  sim::SceneBuilder b("touch_" + objtac_slug(spec.name));
  sim::ContactSpec table;
  table.solref = {0.004, 1.0};
  table.friction = {0.5, 0.005, 0.0001};
  const double z_top = I.top(0, 0);
  const double extent = std::max({s[0], s[1], s[2], 0.06});
  b.timestep(kDt).floor(0.6, table).offscreen(I.opt.width, I.opt.height);
  b.light("key", {0.3, -0.4, 1.0}, {-0.3, 0.4, -1.0}, 0.6).light("fill", {-0.5, 0.2, 0.8}, {0.5, -0.2, -0.8}, 0.3);
  const double D = 0.12 + 1.1 * extent;
  b.camera("front", {0.0, -D * 0.8, z_top + D * 0.6}, {0.0, 0.0, z_top * 0.7}, 45.0);
  b.material(object_appearance(spec, object_seed));

  sim::ContactSpec oc;
  oc.friction = {I.phys.friction, 0.005, 0.0001};
  oc.solref = I.phys.solref;
  oc.solimp = I.phys.solimp;
  sim::BodySpec obj;
  obj.name = "object";
  sim::GeomSpec base;
  base.name = "object_base";
  base.material = "object_mat";
  base.contact = oc;
  if (spec.shape == "box") base.type = "box", base.size = {s[0] / 2, s[1] / 2, s[2] / 2}, base.pos = {0, 0, s[2] / 2};
  else if (spec.shape == "cylinder") base.type = "cylinder", base.size = {s[0] / 2, s[2] / 2, 0}, base.pos = {0, 0, s[2] / 2};
  else if (spec.shape == "hcylinder")
    base.type = "cylinder", base.size = {s[1] / 2, s[0] / 2, 0}, base.pos = {0, 0, s[1] / 2},
    base.quat = sim::axis_angle({0, 1, 0}, M_PI / 2);
  else if (spec.shape == "sphere") base.type = "sphere", base.size = {s[0] / 2, 0, 0}, base.pos = {0, 0, s[0] / 2};
  else base.type = "ellipsoid", base.size = {s[0] / 2, s[1] / 2, s[2] / 2}, base.pos = {0, 0, s[2] / 2};
  obj.geoms.push_back(base);
  // Roughness: a jittered grid of small spherical caps protruding bump_height above the top, over
  // the area the pad can reach. Group 3 keeps them out of the picture (MuJoCo draws groups 0-2):
  // the material's speckle is the visual cue, the bumps are felt.
  if (I.phys.bump_height > 0.0) {
    std::mt19937_64 r(derive_seed(object_seed, 4));
    const double h = I.phys.bump_height, sp = I.phys.bump_spacing, rb = std::max(h, 0.3 * sp);
    const double ex = std::min(I.lim_x + 0.022, 0.05), ey = std::min(I.lim_y + 0.022, 0.05);
    for (double y = -ey; y <= ey + 1e-12; y += sp)
      for (double x = -ex; x <= ex + 1e-12; x += sp) {
        const double bx = x + uniform(r, -0.25, 0.25) * sp, by = y + uniform(r, -0.25, 0.25) * sp;
        const double zt = I.top(bx, by);
        if (!std::isfinite(zt)) continue;
        sim::GeomSpec g;
        g.type = "sphere";
        g.size = {rb, 0, 0};
        g.pos = {bx, by, zt + h * uniform(r, 0.7, 1.0) - rb};
        g.material = "object_mat";
        g.contact = oc;
        g.group = 3;
        obj.geoms.push_back(g);
      }
  }
  b.body(obj);

  // The fingertip: its body origin is the centre of the pad's sensing face (pointing down).
  sim::BodySpec tip;
  tip.name = "fingertip";
  const double px = pg.cols * pg.pitch_mm * 1e-3 / 2 + 0.0001, py = pg.rows * pg.pitch_mm * 1e-3 / 2 + 0.0001;
  sim::GeomSpec pad;
  pad.name = pg.name;
  pad.type = "box";
  pad.size = {px, py, 0.002};
  pad.pos = {0, 0, 0.002};
  pad.quat = sim::axis_angle({1, 0, 0}, M_PI);  // the box's +z face (the sensing face) looks down
  pad.mass = kTipMass;
  pad.rgba = {0.15, 0.15, 0.18, 1};
  pad.contact.friction = {0.01, 0.005, 0.0001};  // MuJoCo takes the larger: the object's decides
  pad.contact.solmix = 1e-3;                      // and the object's stiffness dominates the mix
  sim::GeomSpec finger;
  finger.type = "box";
  finger.size = {px + 0.001, py + 0.001, 0.012};
  finger.pos = {0, 0, 0.004 + 0.012};
  finger.mass = 0.001;
  finger.rgba = {0.85, 0.72, 0.6, 1};
  finger.contype = finger.conaffinity = 0;
  tip.geoms = {pad, finger};
  const std::string damp = std::to_string(kDamping);
  tip.children = "<joint name=\"tip_x\" type=\"slide\" axis=\"1 0 0\" damping=\"" + damp + "\"/>"
                 "<joint name=\"tip_y\" type=\"slide\" axis=\"0 1 0\" damping=\"" + damp + "\"/>"
                 "<joint name=\"tip_z\" type=\"slide\" axis=\"0 0 1\" damping=\"" + damp + "\"/>";
  b.body(tip);
  b.raw("actuator", "<motor name=\"tip_x\" joint=\"tip_x\" ctrlrange=\"-300 300\"/>"
                    "<motor name=\"tip_y\" joint=\"tip_y\" ctrlrange=\"-300 300\"/>"
                    "<motor name=\"tip_z\" joint=\"tip_z\" ctrlrange=\"-300 300\"/>");
  I.xml = b.xml();
  I.scene = std::make_unique<sim::Scene>(b.build());
  sim::Scene& sc = *I.scene;
  I.jx = sc.model()->jnt_qposadr[sc.joint("tip_x")];
  I.jy = sc.model()->jnt_qposadr[sc.joint("tip_y")];
  I.jz = sc.model()->jnt_qposadr[sc.joint("tip_z")];
  I.pad = std::make_unique<sim::TaxelPad>(sim::TaxelPad::on_geom(sc, pg.name, sim::TaxelGrid::from_pad(pg)));
  I.camera = sc.camera("front");
  if (I.opt.video && shared) {
    shared->attach(sc);
    I.cam = shared;
  } else if (I.opt.video) {
    I.renderer = std::make_unique<sim::Renderer>(sc, I.opt.width, I.opt.height);
    I.cam = I.renderer.get();
  }
}

TouchProcess::TouchProcess(TouchProcess&&) noexcept = default;
TouchProcess::~TouchProcess() = default;

const ObjectSpec& TouchProcess::spec() const noexcept { return impl_->spec; }
const ObjectPhysics& TouchProcess::physics() const noexcept { return impl_->phys; }
sim::Scene& TouchProcess::scene() { return *impl_->scene; }
std::string TouchProcess::mjcf() const { return impl_->xml; }
double TouchProcess::surface_height(double x, double y) const { return impl_->top(x, y); }

std::unique_ptr<sim::Renderer> TouchProcess::release_renderer() { return std::move(impl_->renderer); }

TrialPlan TouchProcess::plan(uint64_t trial_seed) const {
  const Impl& I = *impl_;
  std::mt19937_64 r(trial_seed);
  TrialPlan p;
  p.duration = uniform(r, 10.0, 60.0) * I.opt.scale;
  double t = 0.0;
  do {
    TouchCycle c;
    c.x0 = uniform(r, -0.5, 0.5) * I.lim_x;
    c.y0 = uniform(r, -0.5, 0.5) * I.lim_y;
    c.press_force = uniform(r, 1.5, 6.0);
    c.press_speed = uniform(r, 0.004, 0.012);
    c.hold_s = uniform(r, 0.4, 1.0) * I.f;
    c.slide_dir = uniform(r, -M_PI, M_PI);
    c.slide_speed = uniform(r, 0.008, 0.03);
    c.slide_s = uniform(r, 1.0, 2.5) * I.f;
    // Keep the slide's end on the reachable top.
    const double cx = std::cos(c.slide_dir), cy = std::sin(c.slide_dir);
    double dmax = 1.0;
    if (std::abs(cx) > 1e-9) dmax = std::min(dmax, ((cx > 0 ? I.lim_x : -I.lim_x) - c.x0) / cx);
    if (std::abs(cy) > 1e-9) dmax = std::min(dmax, ((cy > 0 ? I.lim_y : -I.lim_y) - c.y0) / cy);
    c.slide_s = std::min(c.slide_s, std::max(0.0, dmax) / c.slide_speed);
    // Nominal cycle length: approach, press, hold, slide, settle, lift and rest.
    t += 0.3 + c.press_force / (1500.0 * c.press_speed) + c.hold_s + c.slide_s + 0.45 * I.f + 0.2;
    p.cycles.push_back(c);
  } while (t < p.duration && p.cycles.size() < 10000);
  return p;
}

TrialStats TouchProcess::run(const TrialPlan& plan, ObjTacTrial& trial) {
  Impl& I = *impl_;
  if (plan.cycles.empty()) throw Error("touch process", "trial plan has no cycles");
  sim::Scene& sc = *I.scene;
  mjData* d = sc.data();
  sc.reset();
  tactile::SensorModel sensor(I.sensor, derive_seed(I.seed, 5));
  const int taxels = I.pad->grid().taxels();
  const double gap = 0.001 + 0.003 * I.f, bump = I.phys.bump_height;
  const double weight = (kTipMass + 0.001) * 9.81;

  std::vector<double> tac_ts, vid_ts;
  std::vector<float> forces;
  std::vector<uint8_t> video;
  TrialStats st;
  int64_t n = 0;
  double xc = plan.cycles[0].x0, yc = plan.cycles[0].y0;
  double zc = I.top(xc, yc) + bump + gap;
  d->qpos[I.jx] = xc;
  d->qpos[I.jy] = yc;
  d->qpos[I.jz] = zc;
  sc.forward();
  double fz = 0.0;

  // One control step: record on schedule, set motor forces, step.
  auto step = [&]() {
    if (n % kTactileEvery == 0) {
      tactile::TactileFrame fr;
      fr.pads.push_back(I.pad->forces(sc));
      fr = sensor.measure(fr);
      for (const auto& t : fr.pads[0]) {
        forces.push_back(static_cast<float>(t.fx));
        forces.push_back(static_cast<float>(t.fy));
        forces.push_back(static_cast<float>(t.fz));
        st.max_fz = std::max(st.max_fz, t.fz);
      }
      tac_ts.push_back(static_cast<double>(n) * kDt);
    }
    if (I.cam && n % kVideoEvery == 0) {
      sim::CameraImage img = I.cam->render(sc, I.camera);
      video.insert(video.end(), img.rgb.begin(), img.rgb.end());
      vid_ts.push_back(static_cast<double>(n) * kDt);
    }
    d->ctrl[0] = kKpXY * (xc - d->qpos[I.jx]);
    d->ctrl[1] = kKpXY * (yc - d->qpos[I.jy]);
    d->ctrl[2] = kKpZ * (zc - d->qpos[I.jz]) + weight;
    sc.step();
    ++n;
    fz = I.pad->total(sc).fz;
    if (n % 600 == 0) sc.check_stable();
  };
  auto run_for = [&](double seconds, const std::function<void()>& each) {
    const int64_t k = static_cast<int64_t>(std::llround(seconds / kDt));
    for (int64_t i = 0; i < k; ++i) {
      if (each) each();
      step();
    }
  };
  auto force_loop = [&](double target) { zc -= kForceGain * (target - fz) * kDt; };

  for (const TouchCycle& c : plan.cycles) {
    // Move over the landing point in the air.
    const double zs = I.top(c.x0, c.y0) + bump + gap;
    const double dist = std::hypot(c.x0 - xc, c.y0 - yc) + std::abs(zs - zc);
    const double x1 = xc, y1 = yc, z1 = zc, tm = std::max(0.05, dist / 0.05);
    int64_t k = 0, kn = static_cast<int64_t>(std::llround(tm / kDt));
    run_for(tm, [&] {
      const double a = static_cast<double>(++k) / static_cast<double>(kn);
      xc = x1 + a * (c.x0 - x1), yc = y1 + a * (c.y0 - y1), zc = z1 + a * (zs - z1);
    });
    // Approach until contact, then press until the target force (each with a time limit).
    for (int64_t i = 0; fz < kContactForce && i < 3000; ++i) {
      zc -= 0.015 * kDt;
      step();
    }
    for (int64_t i = 0; fz < c.press_force && i < 3000; ++i) {
      zc -= c.press_speed * kDt;
      step();
    }
    run_for(c.hold_s, [&] { force_loop(c.press_force); });
    const double vx = c.slide_speed * std::cos(c.slide_dir), vy = c.slide_speed * std::sin(c.slide_dir);
    run_for(c.slide_s, [&] {
      xc += vx * kDt, yc += vy * kDt;
      force_loop(c.press_force);
    });
    run_for(0.25 * I.f, [&] { force_loop(c.press_force); });
    // Lift clear and rest.
    const double zl = I.top(xc, yc) + bump + gap;
    for (int64_t i = 0; zc < zl && i < 6000; ++i) {
      zc += 0.03 * kDt;
      step();
    }
    run_for(0.2 * I.f, {});
    ++st.cycles;
  }
  sc.check_stable();

  trial.tactile.timestamps = std::move(tac_ts);
  trial.tactile.forces = FloatArray({static_cast<int64_t>(trial.tactile.timestamps.size()), taxels, 3}, std::move(forces));
  if (I.cam) {
    trial.video_timestamps = std::move(vid_ts);
    trial.video = ByteArray({static_cast<int64_t>(trial.video_timestamps.size()), I.opt.height, I.opt.width, 3}, std::move(video));
  } else {
    trial.video_timestamps.clear();
    trial.video = ByteArray();
  }
  trial.video_fps = 30.0;
  st.steps = n;
  st.tactile_samples = static_cast<int64_t>(trial.tactile.timestamps.size());
  st.frames = static_cast<int64_t>(trial.video_timestamps.size());
  st.sim_seconds = static_cast<double>(n) * kDt;
  return st;
}

}  // namespace vtla::synth

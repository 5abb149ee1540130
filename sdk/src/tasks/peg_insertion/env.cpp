// peg_insertion's environment: the scene (table, the hole block's wall boxes fitted to the
// episode's peg, the peg standing at a seeded yaw with seeded mass and friction, the UR5 + gripper
// with a wrist camera), stiff peg/wall contacts, the wrist-camera occlusion rule and success
// (the peg inserted to the configured depth).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tasks/common/arm_rig.hpp"
#include "tasks/common/geometry.hpp"
#include "tasks/peg_insertion/geometry.hpp"
#include "vtla/tasks/peg_insertion.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks {

namespace {

using detail::tool_down;
using detail::uniform;

// The task file's peg_insertion keys, checked once.
struct PegTaskKeys {
  std::array<double, 2> hole_xy{0.45, 0.15};
  double hole_yaw = 0.0, hole_height = 0.04, wall = 0.012;
  int segments = 32;
  double depth = 0.02;
  double occlusion_height = 0.10, occlusion_radius = 0.08;
  std::array<double, 2> solref{0.004, 1.0};
  std::array<double, 3> solimp{0.95, 0.99, 0.0005};
  double margin = 0.0, torsional = 0.02;
};

template <size_t N>
std::array<double, N> numbers(const ConfigNode& n, const std::string& what) {
  const std::vector<double> v = n.as_float_list();
  if (v.size() != N) throw Error(n.loc().str(), what + " needs " + std::to_string(N) + " numbers, got " + std::to_string(v.size()));
  std::array<double, N> a{};
  std::copy(v.begin(), v.end(), a.begin());
  return a;
}

// A positive number under `key` of `node` (or the fallback); Error naming file:line and key.
double positive(const ConfigNode& node, const std::string& key, double fallback, const std::string& path) {
  const ConfigNode* v = node.find(key);
  if (!v) return fallback;
  const double x = v->as_float();
  if (!(x > 0) || !std::isfinite(x)) throw Error(v->loc().str(), path + "." + key + " must be a positive number, got " + v->as_string());
  return x;
}

PegTaskKeys parse_keys(const TaskConfig& task) {
  PegTaskKeys k;
  const ConfigNode& r = task.root;
  if (const ConfigNode* h = r.find("hole")) {
    if (const ConfigNode* xy = h->find("xy")) k.hole_xy = numbers<2>(*xy, "hole.xy");
    k.hole_yaw = h->get_float("yaw", k.hole_yaw);
    k.hole_height = positive(*h, "height", k.hole_height, "hole");
    k.wall = positive(*h, "wall", k.wall, "hole");
    k.segments = static_cast<int>(h->get_int("segments", k.segments));
    if (k.segments < 24)
      throw Error(h->at("segments").loc().str(), "hole.segments must be >= 24 (the round hole's wall boxes), got " + std::to_string(k.segments));
  }
  if (const ConfigNode* i = r.find("insertion")) k.depth = positive(*i, "depth", k.depth, "insertion");
  if (k.depth >= k.hole_height) throw Error(task.source, "insertion.depth must be below hole.height");
  if (const ConfigNode* o = r.find("wrist_occlusion")) {
    k.occlusion_height = positive(*o, "height", k.occlusion_height, "wrist_occlusion");
    k.occlusion_radius = positive(*o, "radius", k.occlusion_radius, "wrist_occlusion");
  }
  if (const ConfigNode* c = r.find("peg_contact")) {
    if (const ConfigNode* s = c->find("solref")) k.solref = numbers<2>(*s, "peg_contact.solref");
    if (const ConfigNode* s = c->find("solimp")) k.solimp = numbers<3>(*s, "peg_contact.solimp");
    if (const ConfigNode* m = c->find("margin")) {
      k.margin = m->as_float();
      if (!(k.margin >= 0 && k.margin < 0.01)) throw Error(m->loc().str(), "peg_contact.margin must be in [0, 0.01) m, got " + m->as_string());
    }
    k.torsional = positive(*c, "torsional", k.torsional, "peg_contact");
    // MuJoCo needs a time constant of at least two physics steps to stay stable.
    const double dt = 1.0 / (task.control_hz * task.substeps);
    if (k.solref[0] < 2 * dt)
      throw Error(c->at("solref").loc().str(), "peg_contact.solref time constant " + std::to_string(k.solref[0]) +
                                                   " s is below two physics steps (" + std::to_string(2 * dt) + " s)");
  }
  return k;
}

}  // namespace

// ---- PegSpec --------------------------------------------------------------------------------

double PegSpec::apothem() const {
  if (shape == "triangle") return side / (2.0 * std::sqrt(3.0));
  return side / 2;
}

int PegSpec::hole_sides(int segments) const { return shape == "square" ? 4 : shape == "triangle" ? 3 : segments; }

double PegSpec::grasp_width() const { return shape == "triangle" ? 3 * apothem() - kSlab / 2 : side; }

double PegSpec::grasp_offset() const { return shape == "triangle" ? apothem() / 2 - kSlab / 4 : 0.0; }

double PegSpec::symmetry() const { return shape == "square" ? M_PI / 2 : shape == "triangle" ? 2 * M_PI / 3 : 0.0; }

PegSpec PegSpec::from(const ObjectSpec& o) {
  PegSpec p;
  const std::string where = o.node.loc().str();
  p.shape = o.shape;
  if (p.shape != "square" && p.shape != "triangle" && p.shape != "round") {
    const ConfigNode* s = o.node.find("shape");
    throw Error(s ? s->loc().str() : where,
                "peg '" + o.name + "': shape must be square, triangle or round, got '" + o.shape + "'");
  }
  if (o.size[0] != o.size[1])
    throw Error(o.node.at("size").loc().str(), "peg '" + o.name + "': size needs equal first two numbers (side or diameter), got " +
                                                   std::to_string(o.size[0]) + " and " + std::to_string(o.size[1]));
  p.side = o.size[0];
  p.length = o.size[2];
  const ConfigNode* c = o.node.find("clearance_mm");
  if (!c) throw Error(where, "peg '" + o.name + "': missing key 'clearance_mm'");
  const double mm = c->as_float();
  if (!(mm > 0.0 && mm <= 5.0))
    throw Error(c->loc().str(), "peg '" + o.name + "': clearance_mm must be in (0, 5], got " + c->as_string());
  p.clearance = mm * 1e-3;
  return p;
}

// ---- the environment ------------------------------------------------------------------------

struct PegInsertionEnv::Impl {
  detail::ArmRig& arm;
  PegTaskKeys keys;
  std::vector<PegSpec> pegs;  // parallel to task.objects
  // The episode's peg and its draws (from ArmTaskEnv::begin_episode).
  const ObjectSpec* object = nullptr;
  const PegSpec* peg = nullptr;
  double mass = 0, friction = 0;
  Eigen::VectorXd home_q;

  explicit Impl(detail::ArmRig& rig) : arm(rig) {}
  const TaskConfig& task() const { return arm.task(); }

  // The walls' contacts: stiff, and with a large solmix so that they, not the peg, set the
  // stiffness of peg-wall contacts (MuJoCo mixes solref/solimp by solmix weight). The peg keeps
  // MuJoCo's default softness against the pads and the table, so a pinch does not chatter.
  sim::ContactSpec wall_contact() const {
    sim::ContactSpec c;
    c.friction = {0.3, keys.torsional, 0.0001};
    c.solref = keys.solref;
    c.solimp = {keys.solimp[0], keys.solimp[1], keys.solimp[2], 0.5, 2.0};
    c.solmix = 1e4;
    c.condim = 4;
    return c;
  }
  sim::ContactSpec peg_contact() const {
    sim::ContactSpec c;
    c.friction = {friction, keys.torsional, 0.0001};
    c.condim = 4;  // torsional friction: a pinched peg does not swing about the grip axis
    return c;
  }

  std::string build_xml(const Eigen::Vector3d& pos, double yaw) const {
    const TaskConfig& task = this->task();
    sim::SceneBuilder b(task.name);
    arm.add_tabletop(b, /*table_box=*/false);
    sim::BodySpec table;
    table.name = "table";
    table.pos = {0.35, 0.0, -0.375};
    // The table collides as a plane at its top (MuJoCo's plane-mesh and plane-cylinder
    // colliders give several contacts; the general convex one, for a box this large against a
    // small mesh, gives one imprecise contact and lets a lying prism sink); the box is drawn.
    sim::GeomSpec top;
    top.name = "table_top";
    top.type = "plane";
    top.size = {0.6, 0.6, 0.05};
    top.pos = {0, 0, 0.375};
    top.rgba = {0.55, 0.42, 0.3, 1.0};
    top.contact.friction = {0.6, 0.005, 0.0001};
    top.contype = top.conaffinity = 3;
    table.geoms.push_back(top);
    sim::GeomSpec box;
    box.name = "table_body";
    box.size = {0.6, 0.6, 0.375};
    box.rgba = top.rgba;
    box.contype = box.conaffinity = 0;
    table.geoms.push_back(box);
    b.body(table);
    // The hole block: wall boxes around the hole fitted to this episode's peg.
    sim::BodySpec block;
    block.name = "hole_block";
    block.pos = {keys.hole_xy[0], keys.hole_xy[1], 0.0};
    const int sides = peg->hole_sides(keys.segments);
    const auto walls = detail::hole_walls(sides, peg->apothem() + peg->clearance, keys.hole_yaw, keys.wall, keys.hole_height);
    for (size_t i = 0; i < walls.size(); ++i) {
      sim::GeomSpec g;
      g.name = "hole_wall_" + std::to_string(i);
      g.size = walls[i].half;
      g.pos = {walls[i].x, walls[i].y, keys.hole_height / 2};
      g.quat = sim::axis_angle({0, 0, 1}, walls[i].yaw);
      g.rgba = {0.25, 0.35, 0.6, 1.0};
      g.contact = wall_contact();
      g.contype = g.conaffinity = 3;  // the robot (1) and a round peg's cylinder (2)
      block.geoms.push_back(g);
    }
    b.body(block);
    sim::BodySpec body;
    body.name = "peg";
    body.motion = sim::BodyMotion::Free;
    body.pos = {pos.x(), pos.y(), pos.z()};
    body.quat = sim::axis_angle({0, 0, 1}, yaw);
    sim::GeomSpec g;
    g.name = "peg_geom";
    g.rgba = object->rgba;
    g.contact = peg_contact();
    if (peg->shape == "square") {
      g.type = "box";
      g.size = {peg->side / 2, peg->side / 2, peg->length / 2};
      g.mass = mass;
    } else if (peg->shape == "round") {
      g.type = "cylinder";
      g.size = {peg->side / 2, peg->length / 2, 0};
      g.mass = mass;
      // The fingers grip an inscribed capsule of the same radius instead of the cylinder (its
      // ends 1 mm inside the cylinder's faces): MuJoCo 2.2's cylinder-box contact is the general
      // convex one (a single point whose normal wanders, so a pinched cylinder slides), its
      // capsule-box contact is exact. The cylinder itself (collision bits 2) meets the table and
      // the walls (bits 3), not the robot (bits 1); the capsule is massless.
      g.contype = g.conaffinity = 2;
      sim::GeomSpec grip = g;
      grip.name = "peg_grip";
      grip.type = "capsule";
      grip.size = {peg->side / 2, peg->length / 2 - peg->side / 2 - 0.001, 0};
      grip.mass = 0;
      grip.density = 0;
      grip.contype = grip.conaffinity = 1;
      grip.group = 3;  // not drawn
      body.geoms.push_back(grip);
    } else {
      for (const detail::WallBox& w : detail::triangle_slabs(peg->side, peg->length, PegSpec::kSlab)) {
        sim::GeomSpec slab = g;
        slab.name = "peg_slab_" + std::to_string(body.geoms.size());
        slab.size = w.half;
        slab.pos = {w.x, w.y, 0};
        slab.quat = sim::axis_angle({0, 0, 1}, w.yaw);
        slab.mass = mass / 3;
        body.geoms.push_back(slab);
      }
      b.body(body);
      return finish(b);
    }
    body.geoms.push_back(g);
    b.body(body);
    return finish(b);
  }

  // The robot, its actuators and the wrist camera.
  std::string finish(sim::SceneBuilder& b) const {
    const TaskConfig& task = this->task();
    return arm.finish_scene(b, detail::kBaseShoulderExclude, detail::kGripperWristBody, detail::kGripperWristCamera);
  }

  // Contact margin and gap on the walls (MuJoCo takes the larger of two geoms' values, so this
  // reaches peg-wall contacts only): with margin = gap a contact is found `margin` early but pushes
  // only on actual penetration. The task's default is 0 (docs/tasks.md: the general-convex
  // collider, inflating shapes by the margin, blocked a round peg with room to spare).
  void set_margins() {
    mjModel* m = arm.scene().model();
    const int block = arm.scene().body("hole_block");
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_bodyid[g] == block) {
        m->geom_margin[g] = keys.margin;
        m->geom_gap[g] = keys.margin;
      }
  }
};

PegInsertionEnv::PegInsertionEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : ArmTaskEnv(task, std::move(effector), render), impl_(std::make_unique<Impl>(arm())) {
  Impl& I = *impl_;
  if (this->effector().action_space().dim != 10)
    throw Error(task.source, task.name + " needs a 10-D parallel-gripper action space; the effector has " +
                                 std::to_string(this->effector().action_space().dim));
  I.keys = parse_keys(task);
  for (const ObjectSpec& o : task.objects) I.pegs.push_back(PegSpec::from(o));
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = tool_down(0.0);
  home.translation() = Eigen::Vector3d(0.40, 0.0, 0.30);
  I.home_q = arm().solve_home(home);
}

PegInsertionEnv::~PegInsertionEnv() = default;

void PegInsertionEnv::reset(const std::string& name, uint64_t seed, int cell) {
  Impl& I = *impl_;
  const EpisodeStart s = begin_episode(name, seed, cell);
  I.object = &object();
  I.peg = &I.pegs[static_cast<size_t>(I.object - task().objects.data())];
  I.mass = object_mass();
  I.friction = object_friction();
  arm().load(I.build_xml(Eigen::Vector3d(s.xy[0], s.xy[1], I.peg->length / 2 + 1e-4), s.yaw));
  find_object_body("peg");
  I.set_margins();
  arm().home(I.home_q, arm().open_effector_q(I.home_q), 2 * task().substeps);
}

std::string PegInsertionEnv::prompt() const { return "insert the " + object().label + " into the hole"; }

bool PegInsertionEnv::camera_blanked(const std::string& camera) const { return camera == "wrist" && wrist_occluded(); }

bool PegInsertionEnv::wrist_occluded() const {
  const Impl& I = *impl_;
  const Eigen::Vector3d t = tcp_pose().translation();
  const double above = t.z() - hole_top();
  const double r = std::hypot(t.x() - I.keys.hole_xy[0], t.y() - I.keys.hole_xy[1]);
  return above < I.keys.occlusion_height && r < I.keys.occlusion_radius;
}

bool PegInsertionEnv::succeeded() const { return inserted_depth() >= impl_->keys.depth; }

double PegInsertionEnv::inserted_depth() const {
  const Impl& I = *impl_;
  const Eigen::Isometry3d T = object_pose();
  const Eigen::Vector3d axis = T.linear().col(2);
  // The bottom's centre (the peg may be upside down: take the lower end).
  const Eigen::Vector3d a = T.translation() - axis * (I.peg->length / 2), b = T.translation() + axis * (I.peg->length / 2);
  const Eigen::Vector3d bottom = a.z() < b.z() ? a : b;
  const double r = std::hypot(bottom.x() - I.keys.hole_xy[0], bottom.y() - I.keys.hole_xy[1]);
  if (r > I.peg->apothem() + I.peg->clearance || std::abs(axis.z()) < 0.95) return -1.0;
  return hole_top() - bottom.z();
}

const PegSpec& PegInsertionEnv::peg() const { return *impl_->peg; }
std::array<double, 2> PegInsertionEnv::hole_xy() const { return impl_->keys.hole_xy; }
double PegInsertionEnv::hole_yaw() const { return impl_->keys.hole_yaw; }
double PegInsertionEnv::hole_top() const { return impl_->keys.hole_height; }
double PegInsertionEnv::insertion_depth() const { return impl_->keys.depth; }

std::array<tactile::Force3, 2> PegInsertionEnv::pad_totals() const {
  std::array<tactile::Force3, 2> f{};
  const auto& pads = arm().rig().pads();
  for (size_t i = 0; i < pads.size() && i < 2; ++i) f[i] = pads[i].total(arm().scene());
  return f;
}

sim::Scene& PegInsertionEnv::scene() { return arm().scene(); }
const sim::Scene& PegInsertionEnv::scene() const { return arm().scene(); }

std::array<double, 2> PegInsertionEnv::pad_contact_centroid_x() const {
  std::array<double, 2> out{std::nan(""), std::nan("")};
  const auto& pads = arm().rig().pads();
  for (size_t i = 0; i < pads.size() && i < 2; ++i) {
    double s = 0, sx = 0;
    for (const sim::PadContact& c : pads[i].contacts(arm().scene())) {
      const double fz = std::max(0.0, c.force.fz);
      s += fz;
      sx += fz * c.x;
    }
    if (s > 0) out[i] = sx / s;
  }
  return out;
}

}  // namespace vtla::tasks

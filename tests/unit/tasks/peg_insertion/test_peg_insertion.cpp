// peg_insertion: clearances measured on the compiled MuJoCo model (not the config numbers), the
// walls holding a pushed peg, task-file errors naming file and key, a seeded expert episode that
// succeeds, and the wrist-camera occlusion rule (docs/tasks.md, "peg_insertion").
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/peg_insertion.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks {
namespace {

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/peg_insertion.yaml";

using test::registry;

// The horizontal distance from the hole's axis to each wall's inner face, from the compiled
// wall boxes: centre, orientation (box x = outward normal) and half thickness.
std::vector<double> wall_distances(const sim::Scene& s, Eigen::Vector2d* axis) {
  const mjModel* m = s.model();
  const sim::Vec3 c = s.body_pos(s.body("hole_block"));
  *axis = Eigen::Vector2d(c[0], c[1]);
  std::vector<double> d;
  for (int g = 0; g < m->ngeom; ++g) {
    if (s.geom_name(g).rfind("hole_wall_", 0) != 0) continue;
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    const sim::Vec3 p = s.geom_pos(g);
    const sim::Mat3 R = s.geom_xmat(g);
    const Eigen::Vector2d n(R[0], R[3]);  // the box's x axis (first column)
    EXPECT_NEAR(R[6], 0.0, 1e-9);         // horizontal normal
    d.push_back((Eigen::Vector2d(p[0], p[1]) - *axis).dot(n) - m->geom_size[3 * g]);
  }
  return d;
}

// The compiled peg's distance from its axis to its sides: the box's half side, the cylinder's
// (and its grip capsule's) radius, or (triangle) each slab's outer face from the peg's axis.
std::vector<double> peg_apothems(const sim::Scene& s) {
  const mjModel* m = s.model();
  const int peg = s.body("peg");
  const sim::Vec3 c = s.body_pos(peg);
  std::vector<double> out;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != peg) continue;
    if (m->geom_type[g] == mjGEOM_CYLINDER || m->geom_type[g] == mjGEOM_CAPSULE) {  // round: the cylinder and its grip capsule
      out.push_back(m->geom_size[3 * g]);
    } else if (s.geom_name(g) == "peg_geom") {
      EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
      EXPECT_NEAR(m->geom_size[3 * g], m->geom_size[3 * g + 1], 1e-12);
      out.push_back(m->geom_size[3 * g]);
    } else {
      EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
      const sim::Vec3 p = s.geom_pos(g);
      const sim::Mat3 R = s.geom_xmat(g);
      out.push_back((p[0] - c[0]) * R[0] + (p[1] - c[1]) * R[3] + m->geom_size[3 * g]);
    }
  }
  return out;
}

TEST(PegInsertionTask, TaskFile) {
  const TaskConfig t = TaskConfig::load(kTask);
  EXPECT_EQ(t.kind, "peg_insertion");
  EXPECT_EQ(t.demos_per_object, 54);
  EXPECT_EQ(t.max_steps, 1500);
  EXPECT_EQ(t.object_names(false), (std::vector<std::string>{"square_peg", "triangle_peg"}));
  EXPECT_EQ(t.object_names(true), (std::vector<std::string>{"round_peg"}));
  EXPECT_NEAR(PegSpec::from(t.object("square_peg")).clearance, 0.0009, 1e-12);
  EXPECT_EQ(PegSpec::from(t.object("round_peg")).hole_sides(32), 32);
}

TEST(PegInsertionTask, ClearancesFromTheGeneratedGeometry) {
  const TaskConfig t = TaskConfig::load(kTask);
  PegInsertionEnv env(t, make_effector(t, registry()), false);
  const std::vector<std::pair<std::string, double>> expected = {{"square_peg", 0.9}, {"triangle_peg", 1.8}, {"round_peg", 1.2}};
  const std::map<std::string, size_t> walls = {{"square_peg", 4}, {"triangle_peg", 3}, {"round_peg", 32}};
  for (const auto& [peg, mm] : expected) {
    env.reset(peg, 1, 0);
    Eigen::Vector2d axis;
    const std::vector<double> d = wall_distances(env.scene(), &axis);
    ASSERT_EQ(d.size(), walls.at(peg)) << peg;
    const std::vector<double> r = peg_apothems(env.scene());
    ASSERT_EQ(r.size(), peg == "triangle_peg" ? 3u : peg == "round_peg" ? 2u : 1u);
    for (double ri : r) EXPECT_NEAR(ri, r[0], 1e-9) << peg;  // a regular peg
    for (double di : d) EXPECT_NEAR((di - r[0]) * 1e3, mm, 0.05) << peg;
    // The walls close the hole: neighbouring inner faces meet (their boxes reach the corners).
    const mjModel* m = env.scene().model();
    const int w0 = env.scene().geom("hole_wall_0");
    const double half_len = m->geom_size[3 * w0 + 1];
    EXPECT_GE(half_len, d[0] * std::tan(M_PI / static_cast<double>(d.size()))) << peg;
  }
}

// A peg standing in the square hole, pushed sideways with 30 N (more than the expert's insertion
// load), stays within the clearance: the stiff contacts do not let it sink ~1 mm into the wall.
TEST(PegInsertionTask, WallsHoldAPushedPeg) {
  const TaskConfig t = TaskConfig::load(kTask);
  PegInsertionEnv env(t, make_effector(t, registry()), false);
  env.reset("square_peg", 2, 0);
  sim::Scene& s = env.scene();
  const int peg = s.body("peg");
  const mjModel* m = s.model();
  const int jnt = m->body_jntadr[peg];
  std::vector<double> q = s.qpos();
  const size_t a = static_cast<size_t>(m->jnt_qposadr[jnt]);
  q[a] = env.hole_xy()[0];
  q[a + 1] = env.hole_xy()[1];
  q[a + 2] = 0.035 + 1e-4;  // standing on the table inside the hole
  q[a + 3] = 1, q[a + 4] = q[a + 5] = q[a + 6] = 0;
  s.set_qpos(q);
  s.set_qvel(std::vector<double>(s.qvel().size(), 0.0));
  s.forward();
  s.set_applied_force(peg, {30.0, 0.0, 0.0});
  s.step(600);
  const double x = s.body_pos(peg)[0] - env.hole_xy()[0];
  EXPECT_GT(x, 0.0008);  // it moved over to the wall ...
  EXPECT_LT(x, 0.0009 + 0.0002) << "penetration " << (x - 0.0009) * 1e3 << " mm";  // ... and not into it
  EXPECT_FALSE(s.diverged());
}

// Writes the task file with one line replaced (`from` -> `to`) beside the original.
std::string variant(const std::string& from, const std::string& to) {
  std::ifstream in(kTask);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  // In a temp directory, with the robot and sensor paths made absolute.
  const std::string configs = std::string(VTLA_SOURCE_DIR) + "/configs/";
  for (size_t p = text.find("../"); p != std::string::npos; p = text.find("../", p)) text.replace(p, 3, configs);
  const std::string path = (std::filesystem::temp_directory_path() / ("peg_variant_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

TEST(PegInsertionTask, TaskFileErrorsNameFileAndKey) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"shape: triangle", "shape: hexagon", "shape must be square, triangle or round"},
      {"clearance_mm: 1.2", "clearance_mm: -1.2", "clearance_mm must be in (0, 5]"},
      {"clearance_mm: 0.9, ", "", "missing key 'clearance_mm'"},
      {"segments: 32", "segments: 8", "hole.segments must be >= 24"},
      {"solref: [0.004, 1.0]", "solref: [0.001, 1.0]", "peg_contact.solref"},
  };
  for (const Case& c : cases) {
    const std::string path = variant(c.from, c.to);
    const std::string e = test::error_of([&] {
      const TaskConfig t = TaskConfig::load(path);
      make_env(t, make_effector(t, registry()), false);
    });
    std::filesystem::remove(path);
    EXPECT_NE(e.find(c.expect), std::string::npos) << e;
    EXPECT_NE(e.find(std::filesystem::path(path).filename().string()), std::string::npos) << e;  // the file
    EXPECT_TRUE(std::regex_search(e, std::regex("\\.yaml:[0-9]+"))) << e;                      // and its line
  }
}

TEST(PegInsertionTask, ExpertInsertsForAFixedSeed) {
  const TaskConfig t = TaskConfig::load(kTask);
  PegInsertionEnv env(t, make_effector(t, registry()), false);
  for (const std::string peg : {"square_peg", "round_peg"}) {
    const eval::EpisodeMetrics m = run_expert_episode(env, peg, 21, 3, {true, 21, 3});
    EXPECT_TRUE(m.success) << peg << ": " << m.failure;
    EXPECT_GT(m.completion_steps, 100);
    EXPECT_GE(env.inserted_depth(), env.insertion_depth() - 1e-9);
  }
}

// The hole block moved 1.2 mm from where the expert believes it (more than the square's 0.9 mm
// clearance): with touch the blocked insertion is felt and the spiral search finds the hole; without
// touch the expert pushes once at its planned pose and stays blocked.
TEST(PegInsertionTask, SearchFindsADisplacedHole) {
  const TaskConfig t = TaskConfig::load(kTask);
  PegInsertionEnv env(t, make_effector(t, registry()), false);
  for (const bool touch : {true, false}) {
    env.reset("square_peg", 8, 4);
    mjModel* m = env.scene().model();
    m->body_pos[3 * env.scene().body("hole_block")] += 0.0012;
    env.scene().forward();
    PegExpert expert(env, {touch, 8, 3});
    while (!env.done() && env.steps() < 700) env.step(expert.act(env));
    EXPECT_EQ(env.success(), touch) << "touch " << touch << ", phase " << expert.phase() << ", " << env.failure();
    if (touch) EXPECT_GE(expert.insert_retries(), 1);
    else EXPECT_EQ(expert.insert_retries(), 0);
  }
}

// The wrist image is blank exactly while the TCP is within wrist_occlusion.height above the hole's
// top and wrist_occlusion.radius of its axis; the base camera is never blanked.
TEST(PegInsertionTask, WristOcclusionRule) {
  const TaskConfig t = TaskConfig::load(kTask);
  std::unique_ptr<PegInsertionEnv> env;
  try {
    env = std::make_unique<PegInsertionEnv>(t, make_effector(t, registry()), true);
    env->reset("square_peg", 5, 1);
  } catch (const sim::EglError& e) {
    if (e.unavailable()) GTEST_SKIP() << "no EGL: " << e.what();
    throw;
  }
  auto blank = [](const std::vector<uint8_t>& rgb) {
    return std::all_of(rgb.begin(), rgb.end(), [](uint8_t v) { return v == 0; });
  };
  auto rule = [&] {
    const Eigen::Vector3d p = env->tcp_pose().translation();
    return p.z() - env->hole_top() < 0.10 && std::hypot(p.x() - env->hole_xy()[0], p.y() - env->hole_xy()[1]) < 0.08;
  };
  PegExpert expert(*env, {true, 5, 3});
  int occluded = 0, clear = 0;
  while (!env->done()) {
    const Eigen::VectorXd a = expert.act(*env);
    env->step(a);
    if (env->steps() % 10 != 0) continue;
    const TaskObservation o = env->observe();
    ASSERT_EQ(env->wrist_occluded(), rule());
    EXPECT_EQ(blank(o.wrist_rgb), env->wrist_occluded()) << "step " << env->steps();
    EXPECT_EQ(blank(env->render("wrist")), env->wrist_occluded());
    EXPECT_FALSE(blank(o.base_rgb));
    (env->wrist_occluded() ? occluded : clear) += 1;
  }
  EXPECT_GT(occluded, 0);  // the expert's insertion happens under occlusion
  EXPECT_GT(clear, 0);
}

}  // namespace
}  // namespace vtla::tasks

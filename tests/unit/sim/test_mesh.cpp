// Mesh import through assimp and mass properties by the divergence theorem: a box written as OBJ
// in the test gives the analytic volume, centre of mass and inertia; bad files give clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "error_of.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::sim {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  fs::path d = fs::path(VTLA_BINARY_DIR) / "sim_mesh_test";
  fs::create_directories(d);
  return d;
}

// An axis-aligned box [x0, x0+a] x [y0, y0+b] x [z0, z0+c] as an OBJ with quad faces (assimp
// triangulates them), outward counter-clockwise winding.
std::string box_obj(double x0, double y0, double z0, double a, double b, double c) {
  std::string s = "# box\n";
  for (int i = 0; i < 8; ++i) {
    const double x = x0 + ((i & 1) ? a : 0), y = y0 + ((i & 2) ? b : 0), z = z0 + ((i & 4) ? c : 0);
    s += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
  }
  // Vertex i (1-based i+1) has bits x=1, y=2, z=4.
  s += "f 1 3 4 2\n"   // z = z0, normal -z
       "f 5 6 8 7\n"   // z = z0 + c, +z
       "f 1 2 6 5\n"   // y = y0, -y
       "f 3 7 8 4\n"   // y = y0 + b, +y
       "f 1 5 7 3\n"   // x = x0, -x
       "f 2 4 8 6\n";  // x = x0 + a, +x
  return s;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = (temp_dir() / name).string();
  std::ofstream(p) << text;
  return p;
}

TEST(SimMesh, BoxGivesAnalyticMassProperties) {
  // Values exactly representable in the OBJ's decimal text (std::to_string keeps 6 decimals).
  const double x0 = 0.25, y0 = -0.5, z0 = 1.0, a = 0.5, b = 0.25, c = 0.125;
  const MeshData mesh = import_mesh(write("box.obj", box_obj(x0, y0, z0, a, b, c)));
  EXPECT_EQ(mesh.vertices.size(), 8u);
  EXPECT_EQ(mesh.faces.size(), 12u);
  EXPECT_NEAR(mesh.aabb_min[0], x0, 1e-12);
  EXPECT_NEAR(mesh.aabb_max[2], z0 + c, 1e-12);
  const double rho = 800.0;
  const MassProperties mp = mass_properties(mesh, rho);
  const double V = a * b * c, m = rho * V;
  EXPECT_FALSE(mp.inverted);
  EXPECT_NEAR(mp.volume, V, 1e-9);
  EXPECT_NEAR(mp.mass, m, 1e-9);
  EXPECT_NEAR(mp.com[0], x0 + a / 2, 1e-9);
  EXPECT_NEAR(mp.com[1], y0 + b / 2, 1e-9);
  EXPECT_NEAR(mp.com[2], z0 + c / 2, 1e-9);
  EXPECT_NEAR(mp.inertia[0], m * (b * b + c * c) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia[4], m * (a * a + c * c) / 12, 1e-9);
  EXPECT_NEAR(mp.inertia[8], m * (a * a + b * b) / 12, 1e-9);
  for (int off : {1, 2, 3, 5, 6, 7}) EXPECT_NEAR(mp.inertia[off], 0.0, 1e-9);
}

TEST(SimMesh, UnitCubeAndScale) {
  const MeshData cube = import_mesh(write("cube.obj", box_obj(0, 0, 0, 1, 1, 1)));
  const MassProperties mp = mass_properties(cube, 1.0);
  EXPECT_NEAR(mp.volume, 1.0, 1e-9);
  EXPECT_NEAR(mp.inertia[0], 1.0 / 6.0, 1e-9);
  // Millimetre files: scale 1e-3 gives metres.
  const MeshData mm = import_mesh(write("cube_mm.obj", box_obj(0, 0, 0, 10, 10, 10)), 1e-3);
  EXPECT_NEAR(mass_properties(mm, 1000.0).mass, 1e-3, 1e-12);
}

TEST(SimMesh, InsideOutMeshIsFlipped) {
  MeshData cube = import_mesh(write("cube2.obj", box_obj(0, 0, 0, 1, 2, 3)));
  for (auto& f : cube.faces) std::swap(f[1], f[2]);
  const MassProperties mp = mass_properties(cube, 1.0);
  EXPECT_TRUE(mp.inverted);
  EXPECT_NEAR(mp.volume, 6.0, 1e-9);
  EXPECT_NEAR(mp.inertia[0], 6.0 * (4.0 + 9.0) / 12, 1e-9);
}

TEST(SimMesh, TetrahedronMatchesClosedForm) {
  // Unit right tetrahedron: V = 1/6, COM = 1/4 each, I_xx = m/10 * 2 * ... (closed form below).
  MeshData t;
  t.source = "tetra";
  t.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  t.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  update_aabb(t);
  const MassProperties mp = mass_properties(t, 6.0);  // mass 1
  EXPECT_NEAR(mp.mass, 1.0, 1e-12);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(mp.com[k], 0.25, 1e-12);
  // About the origin: int x^2 dm = m/10, int xy dm = m/20; shifted to the COM.
  const double Ixx = 2 * (0.1 - 0.0625), Ixy = -(0.05 - 0.0625);
  EXPECT_NEAR(mp.inertia[0], Ixx, 1e-12);
  EXPECT_NEAR(mp.inertia[1], Ixy, 1e-12);
}

TEST(SimMesh, ErrorsNameTheFile) {
  const std::string missing = (temp_dir() / "nope.obj").string();
  std::string e = test::error_of([&] { import_mesh(missing); });
  EXPECT_NE(e.find(missing), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;

  const std::string garbage = write("garbage.stl", "this is not a mesh at all \x01\x02\x03");
  e = test::error_of([&] { import_mesh(garbage); });
  EXPECT_NE(e.find(garbage), std::string::npos) << e;

  const std::string lines = write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  e = test::error_of([&] { import_mesh(lines); });
  EXPECT_NE(e.find(lines), std::string::npos) << e;

  // One open square: a surface without volume.
  const std::string flat = write("flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  const MeshData sq = import_mesh(flat);
  e = test::error_of([&] { mass_properties(sq, 1000.0); });
  EXPECT_NE(e.find(flat), std::string::npos) << e;
  EXPECT_NE(e.find("no volume"), std::string::npos) << e;
  e = test::error_of([&] { mass_properties(sq, -1.0); });
  EXPECT_NE(e.find("density"), std::string::npos) << e;
}

TEST(SimMesh, StlRoundTripAndMjcfAsset) {
  const MeshData box = import_mesh(write("box3.obj", box_obj(0, 0, 0, 0.5, 0.25, 0.125)));
  const std::string stl = (temp_dir() / "box3.stl").string();
  write_binary_stl(box, stl);
  EXPECT_EQ(fs::file_size(stl), 84u + 50u * 12u);
  const MeshData back = import_mesh(stl);
  EXPECT_NEAR(mass_properties(back, 1.0).volume, 0.5 * 0.25 * 0.125, 1e-9);
  const std::string asset = mjcf_mesh_asset(box, "box3");
  EXPECT_EQ(asset.rfind("<mesh name=\"box3\" vertex=\"", 0), 0u) << asset;
  EXPECT_NE(asset.find("face=\""), std::string::npos);
}

}  // namespace
}  // namespace vtla::sim

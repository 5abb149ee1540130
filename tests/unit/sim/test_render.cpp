// Headless rendering through EGL: a grey floor 1 m below a downward camera and a flat red tile.
// Checks the picture is not constant, the tile appears where the pinhole projection puts it
// (within 2 px), and the depth at the image centre is the floor's distance.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "vtla/sim/sim.hpp"

namespace vtla::sim {
namespace {

// Camera at z = 1 looking down -z (MuJoCo cameras look along their -z), image up = world +y.
// The tile's top face is at z = 0.2, i.e. 0.8 m from the camera, centred at (0.1, 0.05).
const char* kScene = R"(<mujoco model="render">
  <visual><headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6" specular="0 0 0"/></visual>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.5 0.5 0.5 1"/>
    <geom name="tile" type="box" size="0.04 0.04 0.001" pos="0.1 0.05 0.199" rgba="1 0 0 1"/>
    <camera name="top" pos="0 0 1" fovy="45"/>
  </worldbody>
</mujoco>)";

std::unique_ptr<Renderer> make_renderer(Scene& s, int w, int h) {
  return std::make_unique<Renderer>(s, w, h);
}

TEST(SimRender, RgbAndDepthOfAKnownScene) {
  Scene s = Scene::from_xml(kScene, "render.xml");
  std::unique_ptr<Renderer> r;
  try {
    r = make_renderer(s, 64, 48);
  } catch (const EglError& e) {
    if (e.unavailable()) GTEST_SKIP() << "EGL unavailable on this machine: " << e.what();
    throw;
  }
  std::printf("GL renderer: %s\n", r->gl_renderer().c_str());
  CameraImage img = r->render(s, "top");
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  ASSERT_EQ(img.rgb.size(), 64u * 48 * 3);
  ASSERT_EQ(img.depth.size(), 64u * 48);

  // Not constant.
  uint8_t lo = 255, hi = 0;
  for (uint8_t v : img.rgb) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GT(hi - lo, 50);

  // The floor at the image centre is 1 m away (the centre pixel straddles the axis: up to half a
  // pixel off-axis, which changes the distance along the axis by nothing for a plane).
  const float centre = img.depth_at(24, 32);
  std::printf("depth at centre: %.5f m (expected 1.0)\n", centre);
  EXPECT_NEAR(centre, 1.0, 0.01);

  // The tile: pixel centroid of red pixels vs the projection of its centre. Pixel (row, col) has
  // its centre at (col + 0.5, row + 0.5); f = (h / 2) / tan(fovy / 2).
  double sr = 0, sc = 0;
  int n = 0;
  for (int row = 0; row < 48; ++row)
    for (int col = 0; col < 64; ++col) {
      const uint8_t* p = &img.rgb[(static_cast<size_t>(row) * 64 + col) * 3];
      if (p[0] > 120 && p[1] < 60 && p[2] < 60) {
        sr += row + 0.5;
        sc += col + 0.5;
        ++n;
      }
    }
  ASSERT_GT(n, 4) << "red tile not visible";
  const double f = 24.0 / std::tan(22.5 * M_PI / 180.0);
  const double exp_col = 32.0 + f * 0.1 / 0.8, exp_row = 24.0 - f * 0.05 / 0.8;
  std::printf("tile centroid (row %.2f, col %.2f), projection (row %.2f, col %.2f), %d px\n", sr / n, sc / n, exp_row,
              exp_col, n);
  EXPECT_NEAR(sc / n, exp_col, 2.0);
  EXPECT_NEAR(sr / n, exp_row, 2.0);
  // The tile's depth is 0.8 m.
  EXPECT_NEAR(img.depth_at(static_cast<int>(exp_row), static_cast<int>(exp_col)), 0.8, 0.01);

  // Rendering again gives the same picture; an unknown camera is an Error naming the cameras.
  CameraImage again = r->render(s, "top");
  EXPECT_EQ(again.rgb, img.rgb);
  EXPECT_THROW(r->render(s, "side"), Error);
}

TEST(SimRender, RendererIsBoundToItsScene) {
  Scene a = Scene::from_xml(kScene, "a.xml"), b = Scene::from_xml(kScene, "b.xml");
  std::unique_ptr<Renderer> r;
  try {
    r = make_renderer(a, 32, 24);
  } catch (const EglError& e) {
    if (e.unavailable()) GTEST_SKIP() << "EGL unavailable on this machine: " << e.what();
    throw;
  }
  EXPECT_THROW(r->render(b, "top"), Error);
  EXPECT_THROW(Renderer(a, 0, 10), Error);
  // attach() moves the renderer (and its EGL context) to another scene: the same picture there,
  // and the first scene is refused from then on.
  const CameraImage pa = r->render(a, "top");
  r->attach(b);
  const CameraImage pb = r->render(b, "top");
  EXPECT_EQ(pa.rgb, pb.rgb);
  EXPECT_THROW(r->render(a, "top"), Error);
}

}  // namespace
}  // namespace vtla::sim

#pragma once
// The hole of peg_insertion as wall boxes around a regular polygon, and the triangle peg's prism
// mesh (internal to libvtla; docs/tasks.md, "peg_insertion").
#include <cmath>
#include <vector>

#include "vtla/sim/sim.hpp"

namespace vtla::tasks::detail {

// One wall box of a hole: its centre (hole frame, xy), its yaw (the box's x axis is the wall's
// outward normal) and half sizes (thickness, length, height).
struct WallBox {
  double x = 0, y = 0, yaw = 0;
  sim::Vec3 half{0, 0, 0};
};

// The walls of a regular `sides`-gon hole whose inner faces lie at `apothem` from the axis, the
// first face's outward normal at `yaw`. Each wall is `thickness` thick and `height` tall; it runs
// past the polygon's corners far enough to close them (it stays outside its own face line, so it
// never reaches into the hole).
inline std::vector<WallBox> hole_walls(int sides, double apothem, double yaw, double thickness, double height) {
  std::vector<WallBox> walls;
  const double t = std::tan(M_PI / sides);
  for (int k = 0; k < sides; ++k) {
    const double a = yaw + 2.0 * M_PI * k / sides;
    WallBox w;
    w.x = (apothem + thickness / 2) * std::cos(a);
    w.y = (apothem + thickness / 2) * std::sin(a);
    w.yaw = a;
    w.half = {thickness / 2, (apothem + thickness) * t + 0.2 * thickness, height / 2};
    walls.push_back(w);
  }
  return walls;
}

// The triangle peg as three welded slabs (MuJoCo's box colliders give several contacts with
// exact normals, where a mesh prism gets one general-convex contact that misjudges an edge on a
// pad): slab k's outer face is side k of the equilateral triangle of `side` (outward normal at
// 2 pi k / 3, the first along +x), `thickness` thick inward, `length` tall, shortened at both ends
// so it stays inside the triangle (the corners lose thickness / sqrt 3 along each side).
inline std::vector<WallBox> triangle_slabs(double side, double length, double thickness) {
  const double r = side / (2.0 * std::sqrt(3.0));  // inradius
  std::vector<WallBox> slabs;
  for (int k = 0; k < 3; ++k) {
    const double a = 2.0 * M_PI * k / 3;
    WallBox w;
    w.x = (r - thickness / 2) * std::cos(a);
    w.y = (r - thickness / 2) * std::sin(a);
    w.yaw = a;
    w.half = {thickness / 2, side / 2 - thickness / std::sqrt(3.0), length / 2};
    slabs.push_back(w);
  }
  return slabs;
}

}  // namespace vtla::tasks::detail

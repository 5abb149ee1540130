#pragma once
// The vision-language corpus' vocabulary with what the renderer and the captions need of each
// entry: palette colours (RGB, the second colour of their patterns), shape names (synonyms,
// plurals, mesh or primitive), surfaces (the colour they clash with), and the procedural meshes.
// Internal header (vl_vocab.cpp holds the tables, vl_meshes.cpp the meshes).
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vtla/sim/sim.hpp"

namespace vtla::synth::vl {

struct Colour {
  std::string name;
  std::array<double, 3> rgb;
  int partner;  // the pattern's second colour: white, or black on light colours
};
struct Shape {
  std::vector<std::string> names;    // first = the canonical name (vl_shapes())
  std::vector<std::string> plurals;  // parallel to names
  bool mesh;                         // a procedural mesh (vl_meshes.cpp) rather than a MuJoCo primitive
};
struct Surface {
  std::string name;
  int clash;  // a colour (index) objects on it may not have (too little contrast), -1 none
};

enum ShapeId { kBox, kSphere, kCylinder, kCapsule, kEllipsoid, kCone, kPyramid, kHexPrism, kTriPrism, kTorus, kShapeCount };
constexpr int kFirstMesh = kCone;
constexpr int kMeshShapes = kShapeCount - kFirstMesh;
enum MaterialId { kMatte, kShiny, kMetal, kStriped, kCheckered, kDotted, kMaterialCount };
constexpr int kWhite = 10, kBlack = 9;
constexpr int kSlots = 4;

const std::vector<Colour>& colours();
const std::vector<Shape>& shapes();
const std::vector<Surface>& surfaces();

// Raw mt19937_64 draws (not the standard distributions, whose results differ between standard
// libraries), as the rest of synth/.
inline double uniform(std::mt19937_64& r, double lo = 0.0, double hi = 1.0) {
  return lo + (hi - lo) * static_cast<double>(r() >> 11) * (1.0 / 9007199254740992.0);
}
inline int below(std::mt19937_64& r, int n) { return static_cast<int>(r() % static_cast<uint64_t>(n)); }

// The unit mesh of a mesh shape (vl_meshes.cpp): its largest extent is 1, it stands on z = 0 and is
// centred in x-y; faces wound counter-clockwise seen from outside (flat faces keep their own
// vertices, so MuJoCo's per-vertex normals shade them flat).
sim::MeshData unit_mesh(int shape);
// Its full extents (x, y, z).
sim::Vec3 unit_extent(int shape);

}  // namespace vtla::synth::vl

// The vision-language corpus' vocabulary: 12 palette colours, 10 shapes, 6 materials, 6 surfaces,
// 3 size classes. Captions name exactly these words, so a zero-shot prompt can be built from them.
#include "synth/vl_tables.hpp"
#include "vtla/synth/vl_corpus.hpp"

namespace vtla::synth {

namespace vl {

const std::vector<Colour>& colours() {
  // Saturated, well separated hues (and three neutrals) so that a 64 px picture shows which is which
  // under tinted light; the partner is the second colour of striped/checkered/dotted patterns.
  static const std::vector<Colour> k = {
      {"red", {0.80, 0.08, 0.08}, kWhite},    {"orange", {0.95, 0.47, 0.05}, kWhite}, {"yellow", {0.95, 0.85, 0.10}, kBlack},
      {"green", {0.12, 0.56, 0.16}, kWhite},  {"cyan", {0.10, 0.75, 0.85}, kBlack},   {"blue", {0.10, 0.22, 0.80}, kWhite},
      {"purple", {0.47, 0.17, 0.68}, kWhite}, {"pink", {0.96, 0.52, 0.72}, kBlack},   {"brown", {0.45, 0.27, 0.10}, kWhite},
      {"black", {0.06, 0.06, 0.06}, kWhite},  {"white", {0.93, 0.93, 0.93}, kBlack},  {"grey", {0.52, 0.52, 0.53}, kWhite},
  };
  return k;
}

const std::vector<Shape>& shapes() {
  static const std::vector<Shape> k = {
      {{"box", "block"}, {"boxes", "blocks"}, false},
      {{"sphere", "ball"}, {"spheres", "balls"}, false},
      {{"cylinder"}, {"cylinders"}, false},
      {{"capsule", "pill"}, {"capsules", "pills"}, false},
      {{"ellipsoid"}, {"ellipsoids"}, false},
      {{"cone"}, {"cones"}, true},
      {{"pyramid"}, {"pyramids"}, true},
      {{"hexagonal prism", "hexagonal block"}, {"hexagonal prisms", "hexagonal blocks"}, true},
      {{"triangular prism", "wedge"}, {"triangular prisms", "wedges"}, true},
      {{"torus", "ring", "donut"}, {"tori", "rings", "donuts"}, true},
  };
  return k;
}

const std::vector<Surface>& surfaces() {
  static const std::vector<Surface> k = {
      {"grey checkered floor", 11}, {"wooden table", 8}, {"white table", kWhite},
      {"dark floor", kBlack},       {"blue tiled floor", 5}, {"beige carpet", -1},
  };
  return k;
}

}  // namespace vl

namespace {
template <typename T, typename F>
std::vector<std::string> names_of(const std::vector<T>& v, F f) {
  std::vector<std::string> out;
  for (const T& x : v) out.push_back(f(x));
  return out;
}
}  // namespace

const std::vector<std::string>& vl_colours() {
  static const std::vector<std::string> k = names_of(vl::colours(), [](const vl::Colour& c) { return c.name; });
  return k;
}
const std::vector<std::string>& vl_shapes() {
  static const std::vector<std::string> k = names_of(vl::shapes(), [](const vl::Shape& s) { return s.names[0]; });
  return k;
}
const std::vector<std::string>& vl_materials() {
  static const std::vector<std::string> k = {"matte", "shiny", "metal", "striped", "checkered", "dotted"};
  return k;
}
const std::vector<std::string>& vl_surfaces() {
  static const std::vector<std::string> k = names_of(vl::surfaces(), [](const vl::Surface& s) { return s.name; });
  return k;
}
const std::vector<std::string>& vl_sizes() {
  static const std::vector<std::string> k = {"small", "medium", "large"};
  return k;
}

}  // namespace vtla::synth

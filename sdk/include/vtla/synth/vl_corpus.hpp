#pragma once
// The vision-language corpus generator (docs/data.md, "Vision-language corpus"): MuJoCo scenes of
// 1-4 objects on a surface — ten shapes (primitives and procedural meshes), a named palette of 12
// colours, six materials (matte, shiny, metal, striped, checkered, dotted), three size classes —
// under varied lights and camera poses, rendered offscreen (EGL), each image with 3-5 captions
// from templates that name only what is visible: shapes, colours, materials, sizes, the surface,
// and relations (left of / right of / in front of / behind) that hold in the picture. It stands in
// for the web-scale image-text pretraining of the vision towers, so it is deliberately broader than
// the benchmark's scenes. Built with VTLA_WITH_SIM; the reader is vtla/data/vl_corpus.hpp.
//
//   synth::VlCorpusOptions opt;  opt.n = 20000;  opt.sizes = {64};
//   synth::generate_vl_corpus("out/vl_corpus", opt);              // meta.yaml, images_64.safetensors, captions.tsv
//
// Determinism: image i depends only on (seed, i): its scene is drawn from vl_image_seed(seed, i),
// so image i is the same whatever n, the worker count or the other sizes are.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vtla/export.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::synth {

// ---- What captions can name (the indices below point into these lists) ------------------------
VTLA_API const std::vector<std::string>& vl_colours();    // red, orange, ..., grey (12)
VTLA_API const std::vector<std::string>& vl_shapes();     // box, sphere, ..., torus (10)
VTLA_API const std::vector<std::string>& vl_materials();  // matte, shiny, metal, striped, checkered, dotted
VTLA_API const std::vector<std::string>& vl_surfaces();   // "grey checkered floor", "wooden table", ...
VTLA_API const std::vector<std::string>& vl_sizes();      // small, medium, large

// One object of a scene. Its centre (the middle of its bounding box) is what captions' relations
// are judged on.
struct VTLA_API VlObject {
  int shape = 0, colour = 0, material = 0, size = 1;  // indices into vl_shapes(), vl_colours(), vl_materials(), vl_sizes()
  bool cube = false;            // a box with equal sides (named "cube")
  bool lying = false;           // a cylinder or capsule on its side
  double x = 0.0, y = 0.0;      // where it rests on the surface (m)
  double yaw = 0.0;             // rad about the vertical
  sim::Vec3 geom_size{0.02, 0.02, 0.02};  // primitives: MuJoCo's size (half-extents, radius, half-length)
  int mesh_scale = -1;          // mesh shapes: which of the scaled meshes (vl_mesh_scales())
  double height = 0.0;          // m, full height as it rests
  double footprint = 0.0;       // m, radius of its extent on the surface (x-y)
  double radius = 0.0;          // m, bounding sphere about its centre
  std::array<double, 3> rgb{0.5, 0.5, 0.5};  // the colour drawn (palette colour with jitter)
  sim::Vec3 centre() const { return {x, y, 0.5 * height}; }
};

// A pinhole camera looking at `target` from `eye` (world z up in the picture); square images.
struct VTLA_API VlCamera {
  sim::Vec3 eye{0.0, -0.6, 0.4};
  sim::Vec3 target{0.0, 0.0, 0.0};
  double fovy_deg = 45.0;
  double elevation_deg = 35.0;  // of the eye above the target, as drawn (caption words use it)
};

struct VTLA_API VlLighting {
  sim::Vec3 key_dir{0.3, 0.3, -1.0};         // directional key light
  std::array<double, 3> key_rgb{0.7, 0.7, 0.7};
  bool key_shadow = false;
  sim::Vec3 fill_dir{-0.3, -0.3, -1.0};
  double fill = 0.2;                          // fill light intensity (neutral)
  double headlight = 0.3, ambient = 0.1;      // MuJoCo's camera headlight
  int tint = 0;                               // 0 neutral, 1 warm, 2 cool (the key light's colour)
  double brightness() const;                  // summed intensities: < 0.8 reads "in dim light", > 1.35 "in bright light"
};

struct VTLA_API VlScene {
  std::vector<VlObject> objects;
  int surface = 0;  // index into vl_surfaces()
  VlCamera camera;
  VlLighting light;
};

// Where an object is in the picture: its centre's image position (u right, v down, both in [0, 1]
// across the image) and depth along the view axis (m), its projected bounding radius (fraction of
// the image width) and the fraction of its silhouette that is visible (in the frame, not hidden
// behind other objects; found by rays through a grid over it, 1 = fully visible).
struct VTLA_API VlView {
  double u = 0.5, v = 0.5, depth = 1.0;
  double radius = 0.0;   // image widths
  double size = 0.0;     // the object's bounding radius in metres (for depth margins)
  double visible = 1.0;
};
// Pinhole projection of world point `p` through `camera` (square image). depth <= 0: behind the eye.
VTLA_API VlView vl_project(const VlCamera& camera, const sim::Vec3& p);

// The spatial relations captions use, judged in the rendered picture: left/right by the centres'
// image u (separated by more than max(0.05, a quarter of the two projected radii) of the width),
// in front of/behind by the centres' depth (separated by more than max(3 cm, half the two
// bounding radii)). "a LeftOf b" reads "a is left of b".
enum class VlRelation { LeftOf, RightOf, InFrontOf, Behind };
VTLA_API const char* vl_relation_words(VlRelation relation);  // "left of", "right of", "in front of", "behind"
VTLA_API bool vl_relation_holds(VlRelation relation, const VlView& a, const VlView& b);

// An object counts as visible (and may be named) when its centre projects inside the image (5 %
// margin), its bounding circle spans at least 8 % of the image width and at least 35 % of its
// silhouette is seen.
VTLA_API bool vl_visible(const VlView& view);

// ---- Drawing -----------------------------------------------------------------------------------
// Per-image seeds, and the held-out rule: image i is held out when a uniform draw from
// derive_seed(seed, i, 2) is below `fraction` (so the split of image i, like the image, does not
// depend on n).
VTLA_API uint64_t vl_image_seed(uint64_t seed, int64_t index);
VTLA_API bool vl_held_out(uint64_t seed, int64_t index, double fraction);
// The mesh sizes (largest extent, m) the slot scene carries for every mesh shape: two per size class.
VTLA_API const std::vector<double>& vl_mesh_scales();

// 1-4 objects with shapes, colours, materials, sizes and places (not overlapping), a surface whose
// colour none of them shares, and lights; the camera is drawn separately (it must see them).
VTLA_API VlScene sample_vl_objects(uint64_t image_seed);
// A camera aimed at the objects' middle from a random azimuth, elevation 20-75 deg, fovy 38-55 deg,
// far enough for all of them to fit (`attempt` > 0 draws again).
VTLA_API VlCamera sample_vl_camera(const VlScene& scene, uint64_t image_seed, int attempt);

// 3-5 different captions of a scene whose objects are all visible (`views` parallel to
// scene.objects), from templates: the object phrases ("a small red metal sphere"), counts,
// the surface, relations that vl_relation_holds, left-to-right order, size comparisons, the
// light and the viewpoint. Deterministic in `seed`.
VTLA_API std::vector<std::string> vl_captions(const VlScene& scene, const std::vector<VlView>& views, uint64_t seed);
// The noun phrase of one object without article, most detailed form: "small red metal sphere".
VTLA_API std::string vl_object_phrase(const VlObject& object);

// The slot scene all images are drawn in: four object slots, each holding every shape (the
// primitives resized per image, each mesh shape at every scale of vl_mesh_scales()), materials for
// every colour and finish, six surfaces, a key and a fill light and a camera, compiled once; an
// image is posed by writing MuJoCo's model fields (sizes, groups, materials, poses, lights, camera)
// rather than compiling a scene, and rendered by one sim::Renderer per image size (EGL; EglError
// when there is none).
class VTLA_API VlStudio {
 public:
  explicit VlStudio(const std::vector<int>& sizes);
  VlStudio(VlStudio&&) noexcept;
  ~VlStudio();

  // Makes `scene` (at most 4 objects) the one posed; every field an image may change is written.
  void pose(const VlScene& scene);
  // Per object of the posed scene: projection and visible fraction (rays against the posed geoms).
  std::vector<VlView> views(const VlScene& scene);
  // RGB [size, size, 3], rows top first, of the posed scene. `size` must be one given to the constructor.
  std::vector<uint8_t> render(int size);
  sim::Scene& scene();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// One image's composition: objects from sample_vl_objects, then cameras until one sees every
// object (at most 8 tries; else the first that saw the most, or a view from above when none saw
// any); objects the camera cannot see are dropped, so every object left is visible. `views` gets
// the final objects' views. Leaves the scene posed.
VTLA_API VlScene compose_vl_scene(uint64_t image_seed, VlStudio& studio, std::vector<VlView>& views);

// ---- The corpus ------------------------------------------------------------------------------
struct VTLA_API VlCorpusOptions {
  int64_t n = 0;                 // images
  uint64_t seed = 0;
  std::vector<int> sizes{64};    // image sizes, each rendered directly at that resolution
  double held_out_fraction = 0.1;
  int workers = 0;               // threads (each with its own slot scene and renderers); 0 = one per core, at most 8
  std::string tokenizer_text;    // "" or a file to write: every train caption (once), then ObjTac texts
};
struct VTLA_API VlCorpusReport {
  int64_t images = 0, held_out = 0, captions = 0, objects = 0;
  std::map<std::string, int64_t> shapes, colours, materials;  // objects per name
  int64_t tokenizer_lines = 0;
  double seconds = 0.0;
};
// Writes the corpus folder `out` (meta.yaml, images_<S>.safetensors per size, captions.tsv,
// preview.png and preview.md of the first 16 images) through a temp folder beside it that is
// renamed into place: a killed run leaves no half corpus. `out` must not exist, be empty or hold
// a corpus (which is replaced). `progress(done, total)` is called from the calling thread.
VTLA_API VlCorpusReport generate_vl_corpus(const std::string& out, const VlCorpusOptions& options,
                                           const std::function<void(int64_t, int64_t)>& progress = {});

// ObjTac's text modality for the tokenizer: objtac_text() of every object of `table` (the ObjTac
// object table) with `per_object` descriptions each (object_meta with seeds derive_seed(s, i + 1),
// s = 0 .. per_object - 1, as generate_objtac draws them for seed s).
VTLA_API std::vector<std::string> objtac_texts_for_tokenizer(const std::string& table, int per_object);

}  // namespace vtla::synth

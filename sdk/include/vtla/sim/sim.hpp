#pragma once
// MuJoCo infrastructure (docs/sim.md): scenes loaded from MJCF (or URDF), taxel sensing from
// contacts, and headless offscreen rendering through EGL. Built into libvtla when VTLA_WITH_SIM is
// ON. This header includes neither MuJoCo nor EGL: every class keeps its MuJoCo state behind a
// pointer, and model()/data() hand out MuJoCo's own structs (declared here only by name) to code
// that includes <mujoco/mujoco.h> itself.
//
//   sim::Scene scene = sim::Scene::load("scene.xml");            // vtla::Error naming the file
//   sim::TaxelPad pad = sim::TaxelPad::on_geom(scene, "pad", {9, 6, 0.0033});
//   scene.step(500);
//   std::vector<tactile::Force3> f = pad.forces(scene);          // N per taxel, pad frame
//   sim::Renderer cam(scene, 64, 48);                            // sim::EglError when no EGL
//   sim::CameraImage img = cam.render(scene, "front");           // RGB + depth in metres
//   sim::MeshData mesh = sim::import_mesh("mug.obj", 1e-3);       // assimp; Error naming the file
//   sim::MassProperties mp = sim::mass_properties(mesh, 2300.0);  // volume, COM, inertia
//   sim::SceneBuilder b("task");                                  // MJCF from parts + URDF robots
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vtla/core/error.hpp"
#include "vtla/export.hpp"
#include "vtla/tactile/tactile.hpp"

struct mjModel_;
struct mjData_;

namespace vtla::sim {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major, as MuJoCo's xmat: columns are the frame's axes

// MuJoCo's fatal errors (mju_error) normally print and exit the process. The SDK installs a handler
// the first time a Scene is made (or when this is called): an error becomes a vtla::Error thrown
// from the MuJoCo call, and a warning (mju_warning) is recorded for take_mujoco_warnings().
// After a thrown MuJoCo error the Scene it came from may be inconsistent: discard it.
VTLA_API void install_mujoco_handlers();
// The MuJoCo warnings recorded on this thread since the last call (oldest first, at most 100).
VTLA_API std::vector<std::string> take_mujoco_warnings();

// A compiled MuJoCo model and its simulation state.
class VTLA_API Scene {
 public:
  // Loads an MJCF file, or a URDF (mj_loadXML reads both). Relative asset paths resolve against the
  // file's directory. A parse or compile error is a vtla::Error naming the file with MuJoCo's message.
  static Scene load(const std::string& path);
  // Loads one of the project's URDFs (configs/robots) keeping every link as its own body: MuJoCo
  // fuses fixed-joint links (the tactile pads, tcp) into their parents by default, so unless the
  // file already has a <mujoco> extension element, <mujoco><compiler fusestatic="false"/></mujoco>
  // is inserted after <robot>. The root link is welded to the world. Errors name the file.
  static Scene load_urdf(const std::string& path);
  // Compiles MJCF text; `name` stands for the file in error messages.
  static Scene from_xml(const std::string& xml, const std::string& name = "<string>");

  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  ~Scene();

  const std::string& source() const noexcept;  // the file (or the name given to from_xml)

  void step(int n = 1);  // mj_step n times
  void forward();        // mj_forward: positions, contacts and forces without advancing time
  void reset();          // mj_resetData: the model's initial state; clears the warning record
  double time() const;
  double timestep() const;

  // Ids by name. An unknown name is an Error that lists the names the model has.
  int body(const std::string& name) const;
  int geom(const std::string& name) const;
  int site(const std::string& name) const;
  int camera(const std::string& name) const;
  int joint(const std::string& name) const;
  int actuator(const std::string& name) const;
  std::string body_name(int id) const;
  std::string geom_name(int id) const;  // "" for an unnamed geom
  int geom_body(int geom) const;        // the body a geom belongs to
  int body_count() const;
  int geom_count() const;

  // World poses after the last step/forward.
  Vec3 body_pos(int body) const;
  Mat3 body_xmat(int body) const;
  Vec3 geom_pos(int geom) const;
  Mat3 geom_xmat(int geom) const;
  Vec3 site_pos(int site) const;
  // Linear velocity of a body's frame origin in world coordinates.
  Vec3 body_linear_velocity(int body) const;
  double body_mass(int body) const;
  Vec3 gravity() const;

  // State and inputs (sizes checked: a wrong length is an Error).
  std::vector<double> qpos() const;
  std::vector<double> qvel() const;
  void set_qpos(const std::vector<double>& q);
  void set_qvel(const std::vector<double>& v);
  void set_ctrl(const std::vector<double>& u);
  // A mocap body's pose (quaternion w, x, y, z). Error for a body that is not mocap.
  void set_mocap_pose(int body, const Vec3& pos, const std::array<double, 4>& quat = {1, 0, 0, 0});
  // An external force/torque on a body at its centre of mass, world frame (mjData.xfrc_applied).
  void set_applied_force(int body, const Vec3& force, const Vec3& torque = {0, 0, 0});

  int contact_count() const;

  // MuJoCo's warnings for this scene: mjData.warning counters that fired (e.g. "bad qacc (x3,
  // last at dof 2)") plus the messages the warning handler recorded while this scene stepped.
  // MuJoCo itself resets the state when accelerations blow up, so a run can look fine afterwards;
  // diverged() says whether that happened (or a state component is NaN/Inf) since the last reset.
  std::vector<std::string> warnings() const;
  bool diverged() const;
  // Error listing the warnings when diverged(); a no-op otherwise.
  void check_stable() const;

  // MuJoCo's structs, for code that includes <mujoco/mujoco.h>.
  mjModel_* model() noexcept;
  const mjModel_* model() const noexcept;
  mjData_* data() noexcept;
  const mjData_* data() const noexcept;

  struct Impl;

 private:
  explicit Scene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// A triangle mesh read from a file (mesh_import.cpp): vertices in metres (times the scale given to
// import_mesh), faces as vertex index triples, counter-clockwise seen from outside for a closed mesh.
struct VTLA_API MeshData {
  std::string source;           // the file it came from (error messages)
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> faces;
  Vec3 aabb_min{0, 0, 0};       // axis-aligned bounding box of the vertices
  Vec3 aabb_max{0, 0, 0};
};

// Reads every mesh of a file assimp understands (OBJ, STL, PLY, glTF, ...), triangulated, with node
// transforms applied and identical vertices joined, into one MeshData. Errors name the file: a
// missing or unreadable file, assimp's own parse error, a file without meshes, faces that are not
// triangles after triangulation (points, lines), an index out of range or a non-finite vertex.
VTLA_API MeshData import_mesh(const std::string& path, double scale = 1.0);
// Recomputes aabb_min/aabb_max from the vertices (after editing them).
VTLA_API void update_aabb(MeshData& mesh);

// Mass properties of a closed triangle mesh of uniform density (kg/m^3), by the divergence theorem
// summed over the tetrahedra each face makes with the origin. Inertia is about the centre of mass,
// in the mesh's axes, row-major. A mesh wound inside out (negative signed volume) is reported with
// its faces' orientation flipped (inverted = true). Error naming the mesh's file when the volume is
// zero or not finite (open, flat or degenerate mesh) or density <= 0.
struct VTLA_API MassProperties {
  double volume = 0.0;   // m^3
  double mass = 0.0;     // kg
  Vec3 com{0, 0, 0};     // m
  Mat3 inertia{};        // kg m^2 about com
  bool inverted = false;
};
VTLA_API MassProperties mass_properties(const MeshData& mesh, double density = 1000.0);

// The mesh as a MuJoCo <mesh> asset with inline vertex= and face= attributes (MJCF text, one
// element), so a scene needs no extra file. MuJoCo recentres a mesh on its centre of mass and
// computes its inertia from the triangles itself; collisions use the convex hull.
VTLA_API std::string mjcf_mesh_asset(const MeshData& mesh, const std::string& name);
// Writes the mesh as binary STL (atomically), for tools that want a file.
VTLA_API void write_binary_stl(const MeshData& mesh, const std::string& path);

// ---- Scene assembly (scene_builder.cpp, docs/sim.md "Scene assembly") ----------------------------
// MJCF text composed from parts: options, a floor, lights, named cameras, materials (with MuJoCo's
// procedural textures), mesh assets, bodies made of primitive or mesh geoms with contact
// parameters, the project's URDF robots, and raw MJCF for what has no helper (actuators, sensors,
// equality constraints). Angles are radians throughout (<compiler angle="radian">, as MuJoCo
// writes converted URDFs); orientations are quaternions (w, x, y, z).
using Quat = std::array<double, 4>;

// Contact parameters of a geom (MuJoCo's meaning). When two geoms touch, MuJoCo takes the larger
// friction of the two and mixes solref/solimp by solmix weight: a geom with a tiny solmix (a
// sensing pad) lets the touched object's stiffness decide.
struct VTLA_API ContactSpec {
  Vec3 friction{1.0, 0.005, 0.0001};               // sliding, torsional, rolling
  std::array<double, 2> solref{0.02, 1.0};         // time constant (s), damping ratio
  std::array<double, 5> solimp{0.9, 0.95, 0.001, 0.5, 2.0};
  double solmix = 1.0;
  int condim = 3;
};

struct VTLA_API GeomSpec {
  std::string name;                  // optional
  std::string type = "box";          // box | sphere | capsule | cylinder | ellipsoid | plane | mesh
  Vec3 size{0.01, 0.01, 0.01};       // MuJoCo's sizes (half-extents, radius, half-length)
  Vec3 pos{0, 0, 0};
  Quat quat{1, 0, 0, 0};
  std::string mesh;                  // asset name, type mesh
  std::string material;              // asset name; "" uses rgba
  std::array<double, 4> rgba{0.6, 0.6, 0.6, 1.0};
  double mass = 0.0;                 // > 0: this mass; otherwise from density
  double density = 1000.0;           // kg/m^3
  ContactSpec contact;
  int contype = 1, conaffinity = 1, group = 0;
};

// How a body moves: welded to the world, a free joint (6 DoF), or a mocap body the program moves.
enum class BodyMotion { Fixed, Free, Mocap };

struct VTLA_API BodySpec {
  std::string name;
  Vec3 pos{0, 0, 0};
  Quat quat{1, 0, 0, 0};
  BodyMotion motion = BodyMotion::Fixed;
  std::vector<GeomSpec> geoms;
  // Explicit inertia (mass > 0): MuJoCo then ignores the geoms' masses. Mesh bodies get one from
  // mass_properties, because MuJoCo 2.2.2's own mesh inertia is not exact for every closed mesh.
  double mass = 0.0;
  Vec3 com{0, 0, 0};
  Mat3 inertia{};                    // about com, body axes
  std::string children;              // raw MJCF inside the body: joints, sites, child bodies
};

// A material, optionally with one of MuJoCo's procedural textures.
struct VTLA_API MaterialSpec {
  std::string name;
  std::array<double, 4> rgba{1, 1, 1, 1};
  double specular = 0.5, shininess = 0.5, reflectance = 0.0;
  std::string texture;               // "" (none) | checker | gradient | flat (MuJoCo builtin, 2d)
  Vec3 rgb1{0.8, 0.8, 0.8}, rgb2{0.2, 0.2, 0.2};
  std::string mark;                  // "" | edge | cross | random
  Vec3 markrgb{0, 0, 0};
  double random = 0.0;               // fraction of random mark pixels (mark = random)
  std::array<double, 2> texrepeat{1, 1};
  int texsize = 64;
};

class VTLA_API SceneBuilder {
 public:
  explicit SceneBuilder(std::string model = "scene");
  SceneBuilder& timestep(double seconds);
  SceneBuilder& gravity(const Vec3& g);
  // A plane at z = 0 named "floor", `half_size` metres each way, checkered grey (not reflective:
  // a reflective plane costs a second render pass).
  SceneBuilder& floor(double half_size = 1.0, const ContactSpec& contact = {});
  // A directional light pointing along `dir` from `pos`. Shadows are off unless asked for: on
  // llvmpipe each shadow-casting light renders a 1024^2 shadow map per frame (most of a small frame's cost).
  SceneBuilder& light(const std::string& name, const Vec3& pos, const Vec3& dir, double diffuse = 0.7, bool shadow = false);
  // A fixed camera at `pos` looking at `target` (world z up in the picture), vertical fov in degrees.
  SceneBuilder& camera(const std::string& name, const Vec3& pos, const Vec3& target, double fovy_deg = 45.0);
  SceneBuilder& material(const MaterialSpec& material);
  SceneBuilder& mesh(const std::string& name, const MeshData& mesh);
  SceneBuilder& body(const BodySpec& body);
  // One of the project's URDFs (compiled like Scene::load_urdf, written back as MJCF by MuJoCo's
  // mj_saveLastXML, its bodies and assets merged in) under a mount body `mount` at pos/quat: Fixed
  // welds it there, Mocap makes the mount a mocap body the program moves (set_mocap_pose). Names of
  // the robot's links, joints and geoms are kept as they are. Errors name the URDF file. The load
  // and the save hold the process-wide model-parse lock every Scene load takes, so scenes may be
  // assembled on several threads at once.
  SceneBuilder& robot(const std::string& urdf, const std::string& mount, const Vec3& pos = {0, 0, 0},
                      const Quat& quat = {1, 0, 0, 0}, BodyMotion motion = BodyMotion::Fixed);
  // Raw MJCF appended to a top-level section: asset, worldbody, actuator, sensor, equality,
  // contact, tendon, default. Error for another section name.
  SceneBuilder& raw(const std::string& section, const std::string& xml);
  // MuJoCo's memory: constraint rows, contacts, and the stack in mjtNums. MuJoCo's automatic stack
  // grows with njmax^2 (njmax 2000 makes a 160 MB stack that mj_makeData clears: 0.4 s per scene),
  // so the builder sets it: defaults 600, 200 and 500000 (4 MB), ample for a few bodies in contact.
  SceneBuilder& size(int njmax, int nconmax, int nstack);
  // Offscreen framebuffer size (for renderers larger than MuJoCo's default 640 x 480).
  SceneBuilder& offscreen(int width, int height);

  std::string xml() const;
  // Compiles xml() under "<model>.xml" (errors name it, with MuJoCo's message).
  Scene build() const;

 private:
  std::string model_;
  double timestep_ = 0.002;
  Vec3 gravity_{0, 0, -9.81};
  int offwidth_ = 640, offheight_ = 480;
  int njmax_ = 600, nconmax_ = 200, nstack_ = 500000;
  std::vector<std::pair<std::string, std::string>> sections_;  // (section, xml) in order added
};

// The quaternion (w, x, y, z) turning by `angle` radians about `axis` (need not be unit length).
VTLA_API Quat axis_angle(const Vec3& axis, double angle);

// How a pad turns the contacts MuJoCo reports into per-taxel forces (docs/sim.md, "Taxel pressure").
//   Geometry       (default) each taxel's pressure is proportional to how far the touching body's
//                  surface enters the pad's compliant skin (`layer` thick) over that taxel, found by
//                  rays from behind the taxel's area along the pad normal against that body's geoms
//                  (an elastic foundation); the map is scaled so that the pad's total equals the contact
//                  force mj_contactForce reports, normal and shear alike. A cylinder reads a line,
//                  a face a patch, a sphere a disk, steady while the grasp is.
//   ContactPoints  the earlier model: each reported contact point's force spread by a Gaussian
//                  kernel. Totals are the same; the picture follows the few points MuJoCo reports,
//                  which jump between the ends of a line or face contact from step to step.
// Geometry falls back to ContactPoints for a body whose surface enters no taxel's skin (a contact
// on the pad's rim), so the total is always the reported force.
enum class PressureModel { Geometry, ContactPoints };
VTLA_API const char* pressure_model_name(PressureModel model);  // "geometry" | "contact_points"
VTLA_API PressureModel parse_pressure_model(const std::string& text);  // Error listing the choices

// A rectangular taxel grid in a pad's frame, centred on the frame's origin in the x-y plane.
// Taxel t sits at row r = t / cols, column c = t % cols (row-major, as tactile::TactileFrame), at
//   x = (c - (cols - 1) / 2) * pitch,   y = (r - (rows - 1) / 2) * pitch
// so columns run along pad x and rows along pad y (configs/sensors/paxini_gripper.yaml).
struct VTLA_API TaxelGrid {
  int rows = 0;
  int cols = 0;
  double pitch = 0.0;   // metres between taxel centres
  double sigma = 0.0;   // Gaussian kernel width in metres (ContactPoints and the fallback); 0 = one pitch
  double layer = 5e-4;  // compliant skin thickness in metres (Geometry)
  PressureModel model = PressureModel::Geometry;
  int samples = 3;      // Geometry: rays per taxel side (samples^2 per taxel, averaged over its area)

  // Rows, columns, pitch and skin thickness from the layout's pad.
  static TaxelGrid from_pad(const tactile::PadGeometry& pad, double sigma_in_pitch = 1.0,
                            PressureModel model = PressureModel::Geometry);
  int taxels() const noexcept { return rows * cols; }
  std::array<double, 2> position(int taxel) const;
  void validate(const std::string& where) const;  // Error for an empty grid, non-positive pitch or layer
};

// Adds one point force at (x, y) in the pad frame to `taxels` (size rows*cols), spread by a
// Gaussian kernel exp(-d^2 / (2 sigma^2)) over taxel centres, weights normalised to sum to one,
// so the taxels' total equals `force` exactly, wherever the point lies (a point far outside the
// grid lands on its nearest edge taxels).
VTLA_API void spread_force(const TaxelGrid& grid, double x, double y, const tactile::Force3& force,
                           std::vector<tactile::Force3>& taxels);

// One contact seen by a pad: where, in the pad frame, and the force the other body exerts on the
// pad, in the pad frame, with fz = compression (positive pressing into the pad, i.e. minus the
// force's component along the pad's outward +z).
struct VTLA_API PadContact {
  double x = 0.0, y = 0.0, z = 0.0;
  tactile::Force3 force;
  int other_geom = -1;
};

// A sensing pad: one geom, or every geom of one body, with a taxel grid in the pad's frame.
// Sign convention (docs/sim.md): forces are those the touching object exerts on the pad, in the
// pad frame (x, y tangential, z = outward normal of the sensing face); fx, fy therefore point
// the way the object slides relative to the pad (friction drags the pad along), and fz > 0 is
// compression.
class VTLA_API TaxelPad {
 public:
  // The pad frame is the geom's frame; for a box it is moved to the centre of the box's +z face
  // (the sensing surface), for other shapes it stays at the geom's centre.
  static TaxelPad on_geom(const Scene& scene, const std::string& geom, const TaxelGrid& grid);
  // The pad frame is the body's frame (URDF pad links: the centre of the contact surface, z out).
  static TaxelPad on_body(const Scene& scene, const std::string& body, const TaxelGrid& grid);

  const std::string& name() const noexcept { return name_; }
  const TaxelGrid& grid() const noexcept { return grid_; }

  // The pad frame in world coordinates after the last step/forward.
  Vec3 origin(const Scene& scene) const;
  Mat3 rotation(const Scene& scene) const;
  // Every active contact involving one of the pad's geoms (contacts between two pad geoms are
  // skipped: they are internal).
  std::vector<PadContact> contacts(const Scene& scene) const;
  // Per-taxel forces (N, row-major): the contacts' forces distributed by the grid's pressure model.
  std::vector<tactile::Force3> forces(const Scene& scene) const;
  // Geometry model, per taxel: how far [m] the surface of body `body` enters the compliant skin,
  // averaged over the taxel's area (grid.samples^2 rays on a regular sub-grid; 0 where the surface
  // stays outside). Exposed for tests and tools.
  std::vector<double> skin_penetration(const Scene& scene, int body) const;
  // The sum of the contact forces (equals the sum over forces(), up to rounding).
  tactile::Force3 total(const Scene& scene) const;

 private:
  TaxelPad() = default;
  std::string name_;
  TaxelGrid grid_;
  std::vector<int> geoms_;
  int frame_geom_ = -1;  // frame from this geom (on_geom) ...
  int frame_body_ = -1;  // ... or from this body (on_body)
  double face_offset_ = 0.0;
};

// Every pad of a tactile layout, found in a scene by the pad's name (a body of that name first,
// else a geom), with grids and skin thickness from the layout. forces() gives a frame in the
// layout's pad order; measure() passes it through the sensor model (Paxini-style quantisation,
// noise).
class VTLA_API TactileRig {
 public:
  TactileRig(const Scene& scene, const tactile::TactileLayout& layout, double sigma_in_pitch = 1.0,
             PressureModel model = PressureModel::Geometry);
  const std::vector<TaxelPad>& pads() const noexcept { return pads_; }
  tactile::TactileFrame forces(const Scene& scene) const;
  tactile::TactileFrame measure(const Scene& scene, tactile::SensorModel& sensor) const;

 private:
  std::vector<TaxelPad> pads_;
};

// An EGL (or OpenGL context) failure. `unavailable()` is true when no EGL display or context can
// be had at all on this machine (no driver, no surfaceless platform, no device): the case a test
// may skip. code() is the EGL error code (e.g. 0x3001 EGL_NOT_INITIALIZED), 0 when none applies.
class VTLA_API EglError : public Error {
 public:
  EglError(const std::string& message, int code, bool unavailable);
  ~EglError() override;
  int code() const noexcept { return code_; }
  bool unavailable() const noexcept { return unavailable_; }

 private:
  int code_;
  bool unavailable_;
};

// One camera's picture: RGB rows top first, and per-pixel depth in metres along the camera axis
// (the far clipping distance where nothing was drawn).
struct VTLA_API CameraImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3
  std::vector<float> depth;  // width * height
  float depth_at(int row, int col) const { return depth[static_cast<size_t>(row) * width + col]; }
};

// Headless offscreen rendering: an EGL context on Mesa's surfaceless platform (EGL_PLATFORM is
// set to "surfaceless" unless already set), no window surface, MuJoCo's offscreen framebuffer.
// One renderer serves one scene at one size; it makes its context current on the calling thread
// for each render.
class VTLA_API Renderer {
 public:
  Renderer(Scene& scene, int width, int height);  // EglError on any EGL failure
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // Serves another scene from now on, keeping the EGL context: its meshes and textures are
  // uploaded anew, but the context (and llvmpipe's compiled pipeline variants, most of a new
  // renderer's 0.3 s) is reused. Renders of the previous scene are refused afterwards.
  void attach(Scene& scene);
  int width() const noexcept;
  int height() const noexcept;
  CameraImage render(Scene& scene, const std::string& camera);
  CameraImage render(Scene& scene, int camera);
  std::string gl_renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla::sim

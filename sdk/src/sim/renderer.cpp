// Offscreen rendering of a Scene's cameras: MuJoCo's renderer (mjr_*) on a headless EGL context,
// drawing into MuJoCo's offscreen framebuffer; RGB is flipped to top-row-first and the depth
// buffer is turned into metres with the model's clipping planes.
#include <EGL/egl.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>

#include "sim/egl_context.hpp"
#include "sim/scene_impl.hpp"
#include "vtla/core/error.hpp"

namespace vtla::sim {

struct Renderer::Impl {
  std::unique_ptr<detail::EglContext> egl;
  const mjModel* model = nullptr;
  int width = 0, height = 0;
  mjvScene scn;
  mjvOption opt;
  mjrContext con;
  bool have_scn = false, have_con = false;

  ~Impl() {
    if (!egl) return;
    try {
      egl->make_current();  // mjr_freeContext deletes GL objects of this context
    } catch (...) {
      return;
    }
    if (have_con) mjr_freeContext(&con);
    if (have_scn) mjv_freeScene(&scn);
    egl->release();
  }
};

Renderer::Renderer(Scene& scene, int width, int height) : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    throw Error(scene.source(), "render size " + std::to_string(width) + "x" + std::to_string(height) + " out of range 1..8192");
  install_mujoco_handlers();
  impl_->egl = std::make_unique<detail::EglContext>();  // EglError when EGL cannot be had
  impl_->width = width;
  impl_->height = height;
  attach(scene);
}

void Renderer::attach(Scene& scene) {
  Impl& I = *impl_;
  I.egl->make_current();
  if (I.have_con) mjr_freeContext(&I.con);
  if (I.have_scn) mjv_freeScene(&I.scn);
  I.have_con = I.have_scn = false;
  mjModel* m = scene.model();
  I.model = m;
  // The offscreen framebuffer is sized from the model when the context is made.
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, I.width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, I.height);
  mjv_defaultOption(&I.opt);
  mjv_defaultScene(&I.scn);
  mjr_defaultContext(&I.con);
  try {
    // mjr_makeContext loads OpenGL's function pointers into MuJoCo's process-wide table: renderers
    // made on several threads (worker pools, one context each) take turns here.
    static std::mutex setup;
    std::lock_guard<std::mutex> guard(setup);
    mjv_makeScene(m, &I.scn, 2000);
    I.have_scn = true;
    mjr_makeContext(m, &I.con, mjFONTSCALE_100);
    I.have_con = true;
  } catch (const Error& e) {
    throw EglError("MuJoCo could not set up OpenGL rendering on the EGL context: " + e.message(), eglGetError(), false);
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &I.con);
  if (I.con.currentBuffer != mjFB_OFFSCREEN)
    throw EglError("MuJoCo's offscreen framebuffer is not available on this OpenGL context", 0, false);
  if (I.con.offWidth < I.width || I.con.offHeight < I.height)
    throw EglError("offscreen framebuffer is " + std::to_string(I.con.offWidth) + "x" +
                       std::to_string(I.con.offHeight) + ", smaller than the requested size",
                   0, false);
}

Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

int Renderer::width() const noexcept { return impl_->width; }
int Renderer::height() const noexcept { return impl_->height; }

CameraImage Renderer::render(Scene& scene, const std::string& camera) { return render(scene, scene.camera(camera)); }

CameraImage Renderer::render(Scene& scene, int camera) {
  mjModel* m = scene.model();
  mjData* d = scene.data();
  if (m != impl_->model) throw Error(scene.source(), "renderer was made for another scene (its textures and meshes live in its GL context)");
  if (camera < -1 || camera >= m->ncam)
    throw Error(scene.source(), "camera id " + std::to_string(camera) + " out of range (-1 = free camera, 0.." + std::to_string(m->ncam - 1) + ")");
  impl_->egl->make_current();

  mjvCamera cam;
  mjv_defaultCamera(&cam);
  if (camera >= 0) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = camera;
  } else {
    mjv_defaultFreeCamera(m, &cam);
  }
  const int w = impl_->width, h = impl_->height;
  CameraImage out;
  out.width = w;
  out.height = h;
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  std::vector<float> depth(static_cast<size_t>(w) * h);
  try {
    mjv_updateScene(m, d, &impl_->opt, nullptr, &cam, mjCAT_ALL, &impl_->scn);
    mjrRect viewport = {0, 0, w, h};
    mjr_setBuffer(mjFB_OFFSCREEN, &impl_->con);
    mjr_render(viewport, &impl_->scn, &impl_->con);
    mjr_readPixels(rgb.data(), depth.data(), viewport, &impl_->con);
  } catch (const Error& e) {
    throw Error(scene.source(), "rendering camera " + std::to_string(camera) + " failed: " + e.message());
  }

  // OpenGL's rows run bottom-up. Depth: the buffer holds d in [0, 1] of a standard perspective
  // projection with near n and far f, so the distance along the camera axis is n / (1 - d (1 - n/f)).
  const double extent = m->stat.extent;
  const double znear = m->vis.map.znear * extent, zfar = m->vis.map.zfar * extent;
  out.rgb.resize(rgb.size());
  out.depth.resize(depth.size());
  for (int r = 0; r < h; ++r) {
    const int src = h - 1 - r;
    std::copy_n(rgb.begin() + static_cast<size_t>(src) * w * 3, static_cast<size_t>(w) * 3,
                out.rgb.begin() + static_cast<size_t>(r) * w * 3);
    for (int c = 0; c < w; ++c) {
      double z = depth[static_cast<size_t>(src) * w + c];
      out.depth[static_cast<size_t>(r) * w + c] = static_cast<float>(znear / (1.0 - z * (1.0 - znear / zfar)));
    }
  }
  return out;
}

std::string Renderer::gl_renderer() const {
  // Through EGL's loader, so libvtla does not link libGL for one string.
  using GetString = const unsigned char* (*)(unsigned int);
  auto get = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
  if (!get) return {};
  impl_->egl->make_current();
  const unsigned char* s = get(0x1F01);  // GL_RENDERER
  return s ? reinterpret_cast<const char*>(s) : std::string();
}

}  // namespace vtla::sim

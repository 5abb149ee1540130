// Headless EGL: Mesa's surfaceless platform (no X, no window, no GPU needed: llvmpipe renders on
// the CPU). EGL_PLATFORM=surfaceless is set unless the caller chose a platform; the display comes
// from eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA) when the extension exists, else
// from eglGetDisplay(EGL_DEFAULT_DISPLAY). The context is desktop OpenGL, bound with no surface
// (EGL_KHR_surfaceless_context): MuJoCo draws into its own offscreen framebuffer object.
#include "sim/egl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

#include "vtla/sim/sim.hpp"

namespace vtla::sim {

EglError::EglError(const std::string& message, int code, bool unavailable)
    : Error("EGL", message + (code ? " (EGL error " + [code] {
                                  char b[16];
                                  std::snprintf(b, sizeof b, "0x%04X", code);
                                  return std::string(b);
                                }() + ")"
                                   : std::string())),
      code_(code),
      unavailable_(unavailable) {}
EglError::~EglError() = default;

namespace detail {

namespace {

// One display per process, initialised once: eglInitialize is reference-counted per display and
// tearing it down while another renderer lives would break that renderer.
struct Display {
  EGLDisplay dpy = EGL_NO_DISPLAY;
  std::string error;
  int code = 0;
};

const Display& shared_display() {
  static Display d;
  static std::once_flag once;
  std::call_once(once, [] {
    setenv("EGL_PLATFORM", "surfaceless", /*overwrite=*/0);
    const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);  // NULL without EGL 1.5 client extensions
    EGLDisplay dpy = EGL_NO_DISPLAY;
    if (client_ext && std::strstr(client_ext, "EGL_MESA_platform_surfaceless")) {
      auto get_platform_display =
          reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
      if (get_platform_display) dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    }
    if (dpy == EGL_NO_DISPLAY) dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (dpy == EGL_NO_DISPLAY) {
      d.error = "no EGL display available (surfaceless platform and default display both failed)";
      d.code = eglGetError();
      return;
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(dpy, &major, &minor)) {
      d.error = "eglInitialize failed: no usable EGL driver";
      d.code = eglGetError();
      return;
    }
    d.dpy = dpy;
  });
  return d;
}

}  // namespace

EglContext::EglContext() {
  const Display& shared = shared_display();
  if (shared.dpy == EGL_NO_DISPLAY) throw EglError("EGL unavailable: " + shared.error, shared.code, true);
  EGLDisplay dpy = shared.dpy;
  const char* ext = eglQueryString(dpy, EGL_EXTENSIONS);
  if (!ext || !std::strstr(ext, "EGL_KHR_surfaceless_context"))
    throw EglError("EGL unavailable: the display lacks EGL_KHR_surfaceless_context", 0, true);

  const EGLint config_attribs[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8,
                                   EGL_DEPTH_SIZE, 24, EGL_STENCIL_SIZE, 8, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   // EGL_SURFACE_TYPE defaults to EGL_WINDOW_BIT, which the
                                   // surfaceless platform never offers.
                                   EGL_SURFACE_TYPE, EGL_PBUFFER_BIT,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint nconfig = 0;
  if (!eglChooseConfig(dpy, config_attribs, &config, 1, &nconfig) || nconfig < 1)
    throw EglError("EGL unavailable: no RGBA8/depth24 desktop-OpenGL config", eglGetError(), true);
  if (!eglBindAPI(EGL_OPENGL_API)) throw EglError("EGL unavailable: eglBindAPI(EGL_OPENGL_API) failed", eglGetError(), true);
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, nullptr);
  if (ctx == EGL_NO_CONTEXT) throw EglError("eglCreateContext failed", eglGetError(), true);
  display_ = dpy;
  context_ = ctx;
  try {
    make_current();
  } catch (...) {
    eglDestroyContext(dpy, ctx);
    throw;
  }
}

EglContext::~EglContext() {
  if (!context_) return;
  if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

void EglContext::make_current() const {
  if (eglGetCurrentContext() == context_) return;
  if (!eglBindAPI(EGL_OPENGL_API)) throw EglError("eglBindAPI(EGL_OPENGL_API) failed", eglGetError(), false);
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw EglError("eglMakeCurrent without a surface failed", eglGetError(), false);
}

void EglContext::release() const {
  if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

}  // namespace detail
}  // namespace vtla::sim

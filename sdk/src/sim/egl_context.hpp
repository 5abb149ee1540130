#pragma once
// A headless EGL context for MuJoCo's renderer (not installed; see egl_context.cpp).
namespace vtla::sim::detail {

class EglContext {
 public:
  EglContext();  // EglError on any failure
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  void make_current() const;  // EglError on failure
  void release() const;       // unbind from this thread

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
};

}  // namespace vtla::sim::detail

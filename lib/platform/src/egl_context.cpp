#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "findpath/platform/context.hpp"
#include "findpath/platform/driver_allocations.hpp"

namespace findpath {

namespace {

class EglContext : public GlContext {
 public:
  EglContext() {
    const DriverAllocations driver;
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (getPlatformDisplay == nullptr) throw ContextError("EGL: no eglGetPlatformDisplayEXT");
    display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, nullptr, nullptr)) {
      throw ContextError("EGL: no surfaceless Mesa display on this machine");
    }
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                    EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    eglChooseConfig(display_, configAttribs, &config, 1, &count);
    if (!eglBindAPI(EGL_OPENGL_API)) fail("cannot bind the OpenGL API");
    const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 3,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    ctx_ = eglCreateContext(display_, count > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                            ctxAttribs);
    if (ctx_ == EGL_NO_CONTEXT) fail("cannot create an OpenGL 3.3 core context");
    pinDrivers();
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) {
      fail("cannot make the context current without a surface");
    }
  }
  ~EglContext() override {
    const DriverAllocations driver;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (ctx_ != EGL_NO_CONTEXT) eglDestroyContext(display_, ctx_);
    eglTerminate(display_);
  }

  GlProc proc(const char* name) const override {
    return reinterpret_cast<GlProc>(eglGetProcAddress(name));
  }
  std::string kind() const override { return "EGL surfaceless"; }

 private:
  [[noreturn]] void fail(const std::string& what) {
    eglTerminate(display_);
    throw ContextError("EGL: " + what);
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<GlContext> makeEglContext() {
  return std::make_unique<EglContext>();
}

}  // namespace findpath

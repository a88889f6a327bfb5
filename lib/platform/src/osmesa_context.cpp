#include <GL/osmesa.h>

#include <vector>

#include "findpath/platform/context.hpp"
#include "findpath/platform/driver_allocations.hpp"

#ifdef FINDPATH_LSAN
// What Mesa's libraries keep until the process ends (LeakSanitizer reads this hook from the
// executable; libOSMesa allocates lazily, on first draws too, so a scope cannot cover it all).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\nleak:libEGL_mesa.so\nleak:libGLX_mesa.so\nleak:libglapi.so\n"
         "leak:libgallium\nleak:_dri.so\n";
}
#endif

namespace findpath {

namespace {

class OsMesaContext : public GlContext {
 public:
  OsMesaContext() {
    const DriverAllocations driver;
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (ctx_ == nullptr) throw ContextError("OSMesa: cannot create an OpenGL 3.3 core context");
    // The default framebuffer is never drawn to (the renderer has its own); it only needs to
    // exist for MakeCurrent.
    buffer_.resize(4 * 16 * 16);
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16)) {
      OSMesaDestroyContext(ctx_);
      throw ContextError("OSMesa: cannot make the context current");
    }
  }
  ~OsMesaContext() override { OSMesaDestroyContext(ctx_); }

  GlProc proc(const char* name) const override {
    return reinterpret_cast<GlProc>(OSMesaGetProcAddress(name));
  }
  std::string kind() const override { return "OSMesa"; }

 private:
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<GlContext> makeOsMesaContext() {
  return std::make_unique<OsMesaContext>();
}

std::unique_ptr<GlContext> makeHeadlessContext(const std::string& backend) {
  if (backend == "osmesa") return makeOsMesaContext();
  if (backend == "egl") return makeEglContext();
  throw ContextError("unknown GL backend \"" + backend + "\" (expected osmesa or egl)");
}

}  // namespace findpath

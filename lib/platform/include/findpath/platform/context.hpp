// OpenGL contexts: where the renderer's GL calls go. The renderer never creates one; the app
// picks one here (OSMesa headless by default, EGL surfaceless where available).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace findpath {

using GlProc = void (*)();

// An OpenGL 3.3+ core context made current on the calling thread for its lifetime.
class GlContext {
 public:
  virtual ~GlContext() = default;
  // The address of a GL function of this context (nullptr if it has none).
  virtual GlProc proc(const char* name) const = 0;
  // "OSMesa" or "EGL surfaceless".
  virtual std::string kind() const = 0;
};

// A context that cannot be created: says which and why.
class ContextError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Off-screen through Mesa's OSMesa (llvmpipe): no display, no GPU.
std::unique_ptr<GlContext> makeOsMesaContext();

// Off-screen through EGL on Mesa's surfaceless platform. Throws ContextError where this build or
// machine has none.
std::unique_ptr<GlContext> makeEglContext();

// "osmesa" or "egl"; throws ContextError naming the choices for anything else.
std::unique_ptr<GlContext> makeHeadlessContext(const std::string& backend);

}  // namespace findpath

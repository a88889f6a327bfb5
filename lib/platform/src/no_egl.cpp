#include "findpath/platform/context.hpp"

namespace findpath {

std::unique_ptr<GlContext> makeEglContext() {
  throw ContextError("EGL: this build has no EGL support (configure with -DFINDPATH_WITH_EGL=ON)");
}

}  // namespace findpath

// The GL drivers keep allocations for the life of the process (Mesa's dispatch tables and
// contexts' shared state): under LeakSanitizer they would read as findpath's leaks. Allocations
// made while a DriverAllocations lives are not reported, nor any made inside Mesa's libraries
// (suppressions by library name, in osmesa_context.cpp). In a build without AddressSanitizer
// none of this does anything.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define FINDPATH_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FINDPATH_LSAN 1
#endif
#endif

#ifdef FINDPATH_LSAN
#include <sanitizer/lsan_interface.h>
#endif

namespace findpath {

// Keeps the DRI drivers that EGL and GLX have loaded in memory until the process ends, so that
// LeakSanitizer can still name them (and the suppressions apply) after eglTerminate or
// glfwTerminate would have unloaded them. Nothing without AddressSanitizer.
void pinDrivers();

class DriverAllocations {
 public:
#ifdef FINDPATH_LSAN
  DriverAllocations() {
    __lsan_disable();
  }
  ~DriverAllocations() {
    __lsan_enable();
  }
#else
  // User-provided, so that a scope that holds one is not an unused variable.
  DriverAllocations() {}
  ~DriverAllocations() {}
#endif
  DriverAllocations(const DriverAllocations&) = delete;
  DriverAllocations& operator=(const DriverAllocations&) = delete;
};

}  // namespace findpath

#include "findpath/platform/driver_allocations.hpp"

#ifdef FINDPATH_LSAN
#include <dlfcn.h>
#include <link.h>

#include <cstring>
#endif

namespace findpath {

void pinDrivers() {
#ifdef FINDPATH_LSAN
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void*) {
        if (info->dlpi_name && std::strstr(info->dlpi_name, "_dri.so")) {
          // Already loaded: this only marks it never to be unloaded.
          dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
        }
        return 0;
      },
      nullptr);
#endif
}

}  // namespace findpath

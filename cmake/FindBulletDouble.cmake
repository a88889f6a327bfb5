# Bullet in double precision, for findpath's plug-in, as the imported target findpath::bullet:
# Bullet's own CMake package where it is installed (its double-precision config where there is
# one, as Debian's BulletConfig-float64.cmake), else pkg-config (bullet-float64, then bullet).
# A Bullet built in single precision is refused at configure time: the plug-in exchanges
# btScalar (double) with the world, and a float Bullet would not match it.
if(TARGET findpath::bullet)
  return()
endif()

# The package's folders (ARGN) as absolute paths: a relative one is below its root, _root.
function(_findpath_bullet_under_root out)
  set(dirs "")
  foreach(dir IN LISTS ARGN)
    if(IS_ABSOLUTE "${dir}")
      list(APPEND dirs "${dir}")
    else()
      list(APPEND dirs "${_root}/${dir}")
    endif()
  endforeach()
  set(${out} "${dirs}" PARENT_SCOPE)
endfunction()

set(_findpath_bullet_how "")
find_package(Bullet QUIET CONFIG CONFIGS BulletConfig-float64.cmake BulletConfig.cmake)
if(Bullet_FOUND OR BULLET_FOUND)
  set(_root "${BULLET_ROOT_DIR}")
  _findpath_bullet_under_root(_includes ${BULLET_INCLUDE_DIRS})
  _findpath_bullet_under_root(_dirs ${BULLET_LIBRARY_DIRS})
  set(_libs "")
  # The libraries the plug-in uses, in link order, from where the package says they are.
  foreach(lib IN LISTS BULLET_LIBRARIES)
    if(lib MATCHES "^(BulletSoftBody|BulletDynamics|BulletCollision|LinearMath)")
      find_library(_findpath_bullet_${lib} NAMES ${lib} HINTS ${_dirs} NO_DEFAULT_PATH)
      find_library(_findpath_bullet_${lib} NAMES ${lib})
      if(_findpath_bullet_${lib})
        list(APPEND _libs "${_findpath_bullet_${lib}}")
      endif()
    endif()
  endforeach()
  list(REVERSE _libs)
  if(_libs AND _includes)
    string(REPLACE "-D" "" _defs "${BULLET_DEFINITIONS}")
    separate_arguments(_defs)
    add_library(findpath::bullet INTERFACE IMPORTED)
    set_target_properties(findpath::bullet PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${_includes}"
      INTERFACE_COMPILE_DEFINITIONS "${_defs}"
      INTERFACE_LINK_LIBRARIES "${_libs}")
    set(_findpath_bullet_how "Bullet's CMake package (${BULLET_VERSION_STRING}, ${_root})")
  endif()
endif()
if(NOT TARGET findpath::bullet)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(BulletPc QUIET IMPORTED_TARGET bullet-float64)
    if(NOT BulletPc_FOUND)
      pkg_check_modules(BulletPc QUIET IMPORTED_TARGET bullet)
    endif()
    if(BulletPc_FOUND)
      add_library(findpath::bullet INTERFACE IMPORTED)
      set_target_properties(findpath::bullet PROPERTIES INTERFACE_LINK_LIBRARIES PkgConfig::BulletPc)
      set(_findpath_bullet_how "pkg-config (${BulletPc_MODULE_NAME} ${BulletPc_VERSION})")
    endif()
  endif()
endif()
if(NOT TARGET findpath::bullet)
  message(FATAL_ERROR "findpath: Bullet Physics was not found, neither its CMake package "
    "(BulletConfig.cmake) nor pkg-config's bullet-float64 or bullet. Expected Bullet 3 built in "
    "double precision: on Debian and Ubuntu, apt-get install libbullet-dev (it ships "
    "bullet-float64); elsewhere build Bullet with -DUSE_DOUBLE_PRECISION=ON and point "
    "CMAKE_PREFIX_PATH at it.")
endif()

# The check that matters: btScalar is a double with the flags the plug-in will be built with.
get_target_property(_inc findpath::bullet INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(_def findpath::bullet INTERFACE_COMPILE_DEFINITIONS)
get_target_property(_lnk findpath::bullet INTERFACE_LINK_LIBRARIES)
if(_lnk STREQUAL "PkgConfig::BulletPc")
  set(_inc ${BulletPc_INCLUDE_DIRS})
  set(_def "")
  foreach(flag IN LISTS BulletPc_CFLAGS_OTHER)
    if(flag MATCHES "^-D(.*)")
      list(APPEND _def "${CMAKE_MATCH_1}")
    endif()
  endforeach()
endif()
set(_probe "${CMAKE_BINARY_DIR}/CMakeFiles/findpath_bullet_double.cpp")
file(WRITE "${_probe}" "#include <LinearMath/btScalar.h>\n"
  "static_assert(sizeof(btScalar) == sizeof(double), \"Bullet is built in single precision\");\n"
  "int main() { return 0; }\n")
set(_probe_defs "")
foreach(d IN LISTS _def)
  if(d)
    list(APPEND _probe_defs "-D${d}")
  endif()
endforeach()
try_compile(_findpath_bullet_double "${CMAKE_BINARY_DIR}/CMakeFiles/findpath_bullet_probe"
  SOURCES "${_probe}"
  COMPILE_DEFINITIONS ${_probe_defs}
  CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${_inc}"
  OUTPUT_VARIABLE _probe_out)
if(NOT _findpath_bullet_double)
  message(FATAL_ERROR "findpath: the Bullet found through ${_findpath_bullet_how} is built in "
    "single precision (btScalar is float): findpath's plug-in exchanges doubles with the world. "
    "Expected Bullet built with -DUSE_DOUBLE_PRECISION=ON (Debian's libbullet-dev: bullet-float64, "
    "BulletConfig-float64.cmake).")
endif()
message(STATUS "findpath: Bullet in double precision through ${_findpath_bullet_how}")

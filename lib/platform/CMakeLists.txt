# findpath::platform: GL contexts. OSMesa (headless default) and EGL surfaceless (optional:
# Mesa 25.1 removed OSMesa, EGL is its successor). The renderer only receives a proc loader.
pkg_check_modules(OSMesa REQUIRED IMPORTED_TARGET osmesa)
add_library(findpath_platform src/osmesa_context.cpp)
if(FINDPATH_WITH_EGL)
  pkg_check_modules(Egl REQUIRED IMPORTED_TARGET egl)
  target_sources(findpath_platform PRIVATE src/egl_context.cpp)
  target_link_libraries(findpath_platform PRIVATE PkgConfig::Egl)
else()
  target_sources(findpath_platform PRIVATE src/no_egl.cpp)
endif()
add_library(findpath::platform ALIAS findpath_platform)
target_include_directories(findpath_platform PUBLIC include)
target_link_libraries(findpath_platform PRIVATE PkgConfig::OSMesa findpath_flags)

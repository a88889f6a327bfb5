# findpath::core: the paper's mathematics. Eigen only: no Bullet, GL, JSON or assimp.
add_library(findpath_core
  src/controller.cpp
  src/format.cpp
  src/integrator.cpp
  src/metrics.cpp
  src/memory.cpp
  src/mesh.cpp
  src/model.cpp
  src/rk4.cpp
  src/run_data.cpp
  src/sample_loop.cpp
  src/scenario.cpp
  src/spatial.cpp
  src/synthetic.cpp
  src/thread_pool.cpp)
add_library(findpath::core ALIAS findpath_core)
target_include_directories(findpath_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(findpath_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE $<BUILD_INTERFACE:findpath_flags>)
# Public: Eigen's fixed-size types align to the vector width, so everything that shares them
# with findpath must be compiled for the same processor level.
if(FINDPATH_ARCH)
  target_compile_options(findpath_core PUBLIC -march=${FINDPATH_ARCH})
endif()
# A sanitized build's libraries need the sanitizer's runtime wherever they are linked.
if(FINDPATH_SANITIZE)
  target_link_options(findpath_core INTERFACE $<INSTALL_INTERFACE:-fsanitize=${FINDPATH_SANITIZE}>)
endif()
# Installed with the plug-in: find_package(findpath) gives findpath::core.
set_target_properties(findpath_core PROPERTIES EXPORT_NAME core)
install(TARGETS findpath_core EXPORT findpathTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

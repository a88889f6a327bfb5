# findpath::core: the paper's mathematics. Eigen only: no Bullet, GL, JSON or assimp.
add_library(findpath_core
  src/braking.cpp
  src/build.cpp
  src/controller.cpp
  src/format.cpp
  src/integrator.cpp
  src/metrics.cpp
  src/memory.cpp
  src/mesh.cpp
  src/model.cpp
  src/normalization.cpp
  src/rk4.cpp
  src/data.cpp
  src/sample_loop.cpp
  src/scenario.cpp
  src/spatial.cpp
  src/synthetic.cpp
  src/thread_pool.cpp)
findpath_plugin_library(findpath_core core)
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

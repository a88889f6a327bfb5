# findpath::core: the paper's mathematics. Eigen only: no Bullet, GL, JSON or assimp.
add_library(findpath_core
  src/controller.cpp
  src/format.cpp
  src/metrics.cpp
  src/memory.cpp
  src/mesh.cpp
  src/model.cpp
  src/rk4.cpp
  src/scenario.cpp
  src/synthetic.cpp
  src/thread_pool.cpp
  src/validation.cpp)
add_library(findpath::core ALIAS findpath_core)
target_include_directories(findpath_core PUBLIC include)
target_link_libraries(findpath_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE findpath_flags)
# Public: Eigen's fixed-size types align to the vector width, so everything that shares them
# with findpath must be compiled for the same processor level.
if(FINDPATH_ARCH)
  target_compile_options(findpath_core PUBLIC -march=${FINDPATH_ARCH})
endif()

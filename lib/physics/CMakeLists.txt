# findpath::physics: the Bullet plug-in (double-precision Bullet), the world of a scenario and
# the contact monitor. Knows nothing of GL.
add_library(findpath_physics
  src/bullet_engine.cpp
  src/liapunov_steering.cpp)
add_library(findpath::physics ALIAS findpath_physics)
target_include_directories(findpath_physics PUBLIC include)
target_link_libraries(findpath_physics PUBLIC findpath::core PkgConfig::Bullet PRIVATE findpath_flags)

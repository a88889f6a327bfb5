# findpath::physics: the Bullet plug-in (double-precision Bullet), the world of a scenario and
# the contact monitor. Knows nothing of GL.
add_library(findpath_physics
  src/bullet_engine.cpp
  src/liapunov_steering.cpp)
findpath_plugin_library(findpath_physics physics)
target_link_libraries(findpath_physics PUBLIC findpath::core findpath::bullet PRIVATE $<BUILD_INTERFACE:findpath_flags>)

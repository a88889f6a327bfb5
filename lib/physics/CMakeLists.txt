# findpath::physics: the Bullet plug-in (double-precision Bullet), the world of a scenario and
# the contact monitor. Knows nothing of GL.
add_library(findpath_physics
  src/bullet_engine.cpp
  src/liapunov_steering.cpp)
add_library(findpath::physics ALIAS findpath_physics)
target_include_directories(findpath_physics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(findpath_physics PUBLIC findpath::core findpath::bullet PRIVATE $<BUILD_INTERFACE:findpath_flags>)
# Installed with the plug-in: find_package(findpath) gives findpath::physics.
set_target_properties(findpath_physics PROPERTIES EXPORT_NAME physics)
install(TARGETS findpath_physics EXPORT findpathTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

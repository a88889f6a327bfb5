# findpath::render: draws a SceneView into the current GL 3.3 core context and reads it back;
# builds SceneViews from runs. Creates no context and links no GL library: functions come from
# the context's proc loader. Knows nothing of Bullet.
pkg_check_modules(FreeType REQUIRED IMPORTED_TARGET freetype2)
add_library(findpath_render src/camera.cpp src/renderer.cpp src/scene_builder.cpp src/text.cpp)
add_library(findpath::render ALIAS findpath_render)
target_include_directories(findpath_render PUBLIC include)
target_link_libraries(findpath_render PUBLIC findpath::core PRIVATE PkgConfig::FreeType findpath_flags)

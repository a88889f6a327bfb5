# findpath::media: PNG files (libpng) and H.264 video (an ffmpeg process), fed in parallel.
pkg_check_modules(Png REQUIRED IMPORTED_TARGET libpng)
# The page's 3D replay draws with three.js as Debian ships it (libjs-three, r111): copied beside
# each page when it is written, from where the package installs it (the build's and the
# installed findpath alike, as the renderer's font is read from fonts-dejavu-core's path).
find_file(FINDPATH_THREE_JS three.min.js PATHS /usr/share/javascript/three/build NO_DEFAULT_PATH)
find_file(FINDPATH_ORBIT_CONTROLS_JS OrbitControls.js
  PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH)
foreach(_file FINDPATH_THREE_JS FINDPATH_ORBIT_CONTROLS_JS)
  if(NOT ${_file} OR NOT EXISTS "${${_file}}")
    message(FATAL_ERROR "findpath: three.js not found (${_file} is \"${${_file}}\"; Debian "
      "installs three.min.js and OrbitControls.js under /usr/share/javascript/three): every "
      "run's page draws its 3D replay with it; expected apt-get install libjs-three "
      "(.ci/install does), or -D${_file}=... naming a copy of three.js r111's file")
  endif()
endforeach()
# The page's own script (replay/replay.js), compiled in: the page writer writes it beside the
# page. Editing it configures again.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.js)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/replay/replay.js FINDPATH_REPLAY_JS)
configure_file(replay/replay_script.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/replay_script.hpp
  @ONLY)
add_library(findpath_media src/png.cpp src/frame_pipeline.cpp src/plot.cpp src/run_plots.cpp
  src/report_page.cpp src/replay.cpp src/base64.cpp src/process.cpp)
add_library(findpath::media ALIAS findpath_media)
target_include_directories(findpath_media PUBLIC include
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(findpath_media PRIVATE FINDPATH_THREE_JS="${FINDPATH_THREE_JS}"
  FINDPATH_ORBIT_CONTROLS_JS="${FINDPATH_ORBIT_CONTROLS_JS}")
target_link_libraries(findpath_media PUBLIC findpath::core Threads::Threads PRIVATE findpath::io
  PkgConfig::Png nlohmann_json::nlohmann_json findpath_flags)

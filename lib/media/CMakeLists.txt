# findpath::media: PNG files (libpng) and H.264 video (an ffmpeg process), fed in parallel.
pkg_check_modules(Png REQUIRED IMPORTED_TARGET libpng)
add_library(findpath_media src/png.cpp src/frame_pipeline.cpp src/plot.cpp src/run_plots.cpp
  src/report_page.cpp src/process.cpp)
add_library(findpath::media ALIAS findpath_media)
target_include_directories(findpath_media PUBLIC include)
target_link_libraries(findpath_media PUBLIC findpath::core Threads::Threads PRIVATE findpath::io PkgConfig::Png findpath_flags)

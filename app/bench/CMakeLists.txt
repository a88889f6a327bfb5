add_executable(findpath-bench bench.cpp)
target_link_libraries(findpath-bench PRIVATE findpath::core findpath::io findpath::physics findpath::render
  findpath::platform benchmark::benchmark findpath_flags)
target_compile_definitions(findpath-bench PRIVATE FINDPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FINDPATH_EXE="$<TARGET_FILE:findpath>")
add_dependencies(findpath-bench findpath)
# `cmake --build build --target bench` runs them and reports medians of repeated runs.
add_custom_target(bench
  COMMAND findpath-bench --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
          --benchmark_display_aggregates_only=true
  DEPENDS findpath-bench USES_TERMINAL)

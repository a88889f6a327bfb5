# The libFuzzer build of the scenario fuzzer (FINDPATH_FUZZ=ON, clang only): see tests/fuzz/run.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FINDPATH_FUZZ needs clang (libFuzzer): CXX=clang++ cmake ...")
endif()
add_executable(scenario_fuzzer scenario_fuzzer.cpp)
target_link_libraries(scenario_fuzzer PRIVATE findpath::io findpath_flags)
target_compile_definitions(scenario_fuzzer PRIVATE
  FINDPATH_FUZZ_BASE="${PROJECT_SOURCE_DIR}/assets/scenarios")
target_link_options(scenario_fuzzer PRIVATE -fsanitize=fuzzer)
# The second target: scenarios without meshes, through the model and a few controller steps.
add_executable(model_fuzzer model_fuzzer.cpp)
target_link_libraries(model_fuzzer PRIVATE findpath::io findpath_flags)
target_link_options(model_fuzzer PRIVATE -fsanitize=fuzzer)

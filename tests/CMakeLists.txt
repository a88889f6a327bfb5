include(Catch)

add_library(findpath_test_main OBJECT test_main.cpp)
target_link_libraries(findpath_test_main PUBLIC Catch2::Catch2)
target_include_directories(findpath_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Where the tests find the committed scenarios and the independently derived vectors.
set(FINDPATH_TEST_DEFINES
  FINDPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FINDPATH_VECTORS_DIR="${PROJECT_SOURCE_DIR}/../shared/vectors"
  FINDPATH_EXE="$<TARGET_FILE:findpath>")

# A name that matches no test case (a ';' in a name splits it in two for CTest) must fail, not
# pass having run nothing; and a test case that asserts nothing is a failure too.
set(FINDPATH_TEST_PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched")

add_executable(core_tests
  core/controller_test.cpp
  core/liapunov_test.cpp
  core/model_test.cpp
  core/rk4_test.cpp
  core/metrics_test.cpp
  core/mesh_test.cpp
  core/memory_test.cpp)
target_link_libraries(core_tests PRIVATE findpath_test_main findpath::core findpath::io
  nlohmann_json::nlohmann_json findpath_flags)
target_compile_definitions(core_tests PRIVATE ${FINDPATH_TEST_DEFINES})
catch_discover_tests(core_tests TEST_PREFIX "core: " EXTRA_ARGS --warn NoAssertions
  PROPERTIES ${FINDPATH_TEST_PROPERTIES})

add_executable(io_tests io/scenario_json_test.cpp io/results_test.cpp)
target_link_libraries(io_tests PRIVATE findpath_test_main findpath::io nlohmann_json::nlohmann_json
  findpath_flags)
target_compile_definitions(io_tests PRIVATE ${FINDPATH_TEST_DEFINES})
catch_discover_tests(io_tests TEST_PREFIX "io: " EXTRA_ARGS --warn NoAssertions
  PROPERTIES ${FINDPATH_TEST_PROPERTIES})

add_executable(cli_tests app/cli_test.cpp)
target_link_libraries(cli_tests PRIVATE findpath_test_main findpath::io nlohmann_json::nlohmann_json
  findpath_flags)
target_compile_definitions(cli_tests PRIVATE ${FINDPATH_TEST_DEFINES})
add_dependencies(cli_tests findpath)
catch_discover_tests(cli_tests TEST_PREFIX "cli: " EXTRA_ARGS --warn NoAssertions
  PROPERTIES ${FINDPATH_TEST_PROPERTIES})

add_executable(physics_tests physics/bullet_test.cpp)
target_link_libraries(physics_tests PRIVATE findpath_test_main findpath::physics findpath::io
  findpath_flags)
target_compile_definitions(physics_tests PRIVATE ${FINDPATH_TEST_DEFINES})
catch_discover_tests(physics_tests TEST_PREFIX "physics: " EXTRA_ARGS --warn NoAssertions
  PROPERTIES ${FINDPATH_TEST_PROPERTIES})

add_executable(render_tests render/renderer_test.cpp)
target_link_libraries(render_tests PRIVATE findpath_test_main findpath::render findpath::platform
  findpath::media findpath::io findpath_flags)
target_compile_definitions(render_tests PRIVATE ${FINDPATH_TEST_DEFINES})
catch_discover_tests(render_tests TEST_PREFIX "render: " EXTRA_ARGS --warn NoAssertions
  PROPERTIES ${FINDPATH_TEST_PROPERTIES})

add_executable(media_tests media/media_test.cpp media/plots_test.cpp)
target_link_libraries(media_tests PRIVATE findpath_test_main findpath::media findpath::io findpath_flags)
target_compile_definitions(media_tests PRIVATE ${FINDPATH_TEST_DEFINES})
catch_discover_tests(media_tests TEST_PREFIX "media: " EXTRA_ARGS --warn NoAssertions
  PROPERTIES ${FINDPATH_TEST_PROPERTIES})

# The scenario fuzzer's target with a plain main: the seeds (every committed scenario, good and
# bad) and every input the fuzzer ever failed on must pass it.
add_executable(fuzz_replay fuzz/scenario_fuzzer.cpp fuzz/replay_main.cpp)
target_link_libraries(fuzz_replay PRIVATE findpath::io findpath_flags)
target_compile_definitions(fuzz_replay PRIVATE
  FINDPATH_FUZZ_BASE="${PROJECT_SOURCE_DIR}/assets/scenarios")
add_test(NAME "fuzz: the seeds and the regression inputs replay clean"
  COMMAND fuzz_replay ${PROJECT_SOURCE_DIR}/assets/scenarios
    ${PROJECT_SOURCE_DIR}/tests/io/bad_scenarios ${PROJECT_SOURCE_DIR}/tests/fuzz/regressions)

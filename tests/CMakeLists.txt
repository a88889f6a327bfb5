include(Catch)

add_library(findpath_test_main OBJECT test_main.cpp)
target_link_libraries(findpath_test_main PUBLIC Catch2::Catch2)
target_include_directories(findpath_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Where the tests find the committed scenarios and data (tests/data/) and the executable.
set(FINDPATH_TEST_DEFINES
  FINDPATH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FINDPATH_EXE="$<TARGET_FILE:findpath>")

# One Catch2 executable per folder of lib/ (and the CLI): its tests appear in CTest as
# "PREFIX: name". A name that matches no test case (a ';' in a name splits it in two for CTest)
# fails instead of passing having run nothing, and so does a test case that asserts nothing.
function(findpath_test_suite target prefix)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "LOCK" "SOURCES;LIBS")
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE findpath_test_main ${ARG_LIBS} findpath_flags)
  target_compile_definitions(${target} PRIVATE ${FINDPATH_TEST_DEFINES})
  set(lock)
  if(ARG_LOCK)
    set(lock RESOURCE_LOCK ${ARG_LOCK})
  endif()
  catch_discover_tests(${target} TEST_PREFIX "${prefix}: " EXTRA_ARGS --warn NoAssertions
    PROPERTIES FAIL_REGULAR_EXPRESSION "No test cases matched" ${lock})
endfunction()

findpath_test_suite(core_tests core
  SOURCES core/controller_test.cpp core/integrator_test.cpp core/liapunov_test.cpp
    core/braking_test.cpp core/step_test.cpp core/format_test.cpp core/limits_test.cpp core/model_test.cpp
    core/rk4_test.cpp
    core/metrics_test.cpp core/mesh_test.cpp core/memory_test.cpp core/spatial_test.cpp
    core/thread_pool_test.cpp
  LIBS findpath::core findpath::io nlohmann_json::nlohmann_json)
findpath_test_suite(io_tests io
  SOURCES io/scenario_json_test.cpp io/results_test.cpp io/trajectory_file_test.cpp
  LIBS findpath::io findpath::platform nlohmann_json::nlohmann_json)
# The CLI, black box: one file per command.
findpath_test_suite(cli_tests cli
  SOURCES app/cli_test.cpp app/simulate_test.cpp app/validate_test.cpp app/sweep_test.cpp
    app/shipped_test.cpp app/tune_test.cpp app/generate_test.cpp app/readme_test.cpp
    app/progress_test.cpp
  LIBS findpath::io nlohmann_json::nlohmann_json)
add_dependencies(cli_tests findpath)
# The README's render commands need OSMesa, as the GL tests do.
if(FINDPATH_BUILD_GL_TESTS)
  target_compile_definitions(cli_tests PRIVATE FINDPATH_TEST_RENDER)
endif()
findpath_test_suite(platform_tests platform
  SOURCES platform/memory_test.cpp
  LIBS findpath::platform)
findpath_test_suite(physics_tests physics
  SOURCES physics/bullet_test.cpp
  LIBS findpath::physics findpath::io)
# What needs OpenGL (OSMesa, EGL), an X server (Xvfb) or a browser (Chromium).
if(FINDPATH_BUILD_GL_TESTS)
  findpath_test_suite(render_tests render
    SOURCES render/renderer_test.cpp
    LIBS findpath::render findpath::platform findpath::media findpath::io)
  findpath_test_suite(cli_gl_tests cli
    SOURCES app/render_test.cpp app/page_test.cpp
    LIBS findpath::io nlohmann_json::nlohmann_json)
  add_dependencies(cli_gl_tests findpath)
  # One X server at a time: two xvfb-run -a starting together can pick the same display.
  findpath_test_suite(cli_view_tests cli
    SOURCES app/view_test.cpp
    LIBS findpath::io nlohmann_json::nlohmann_json
    LOCK xvfb)
  add_dependencies(cli_view_tests findpath)
endif()
# The run's page in headless Chromium: its 3D replay checked against the run's trajectory, driven
# over --remote-debugging-pipe by Debian's python3 (its standard library alone, whichever python3
# comes first in PATH). Under the sanitizers the warehouse's run took 3 minutes and the lattice's
# most of one, and they run no code of findpath that Example 1's pages do not: there they are
# left to the plain build (the last field: "plain"). The limited swap's (637 objects, a 10 s run
# here, minutes under the sanitizers; every other sample, so that the one where an object came
# nearest its top speed, t = 68.25 s, is in the page) also saves the README's picture of the
# replay in browser/sphere-swap-limited-replay.png (tests/browser/readme-picture copies it to
# renders/).
if(FINDPATH_BUILD_GL_TESTS)
  set(_browser_tests
    "example1|simulate|Example 1's page draws its replay offline, as the run went, and picks by click|"
    "warehouse|simulate|the warehouse's page (mesh shelves) draws its replay offline, as the run went, and picks by click|plain"
    "example1|render|a render's page: the replay's poster camera shows each object at the poster's pixel, within 2|"
    "example1|validate --controller paper|a validate page with Bullet's contacts (the printed controller) marks them while they last|"
    "lattice1000|simulate --sample-every 50|a crowd's page (1000 objects) draws its discs offline, as the run went, and picks by click|plain"
    "sphere-swap-limited|simulate --sample-every 2 --screenshot=${CMAKE_CURRENT_BINARY_DIR}/browser/sphere-swap-limited-replay.png|the limited swap's page rings the objects at a limit and says the limits, and its screenshot (the README's) is the replay's drawing|plain")
  foreach(t ${_browser_tests})
    string(REPLACE "|" ";" t "${t}")
    list(GET t 0 scenario)
    list(GET t 1 command)
    list(GET t 2 what)
    list(GET t 3 where)
    if(FINDPATH_SANITIZE AND where STREQUAL "plain")
      continue()
    endif()
    separate_arguments(command)
    add_test(NAME "browser: ${what}"
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser/replay_test.py
        $<TARGET_FILE:findpath> assets/scenarios/${scenario}.json
        ${CMAKE_CURRENT_BINARY_DIR}/browser --${command}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties("browser: ${what}" PROPERTIES LABELS browser TIMEOUT 120
      ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()
findpath_test_suite(media_tests media
  SOURCES media/media_test.cpp media/plots_test.cpp media/replay_test.cpp
  LIBS findpath::media findpath::io nlohmann_json::nlohmann_json)

# The Python module's tests (pytest, Debian's python3-pytest; app/python/tests), one CTest test a
# file, labelled python. The top-level CMakeLists leaves the module, and so these, out of a
# sanitized build (the module cannot be loaded into an uninstrumented python3).
if(FINDPATH_PYTHON_MODULE)
  set(_tests
    "test_api.py|scenarios load, edit and round-trip, every layout generates, help explains"
    "test_bits.py|simulate, validate and sweep give the CLI's bits, report.json and rows"
    "test_step.py|a Data steps from the user's loop to simulate's bits, copies, resets and checks a state written from outside"
    "test_errors.py|every error names its file and field with the CLI's message"
    "test_interrupt.py|Ctrl-C raises KeyboardInterrupt within a fraction of a second"
    "test_memory.py|a 10,000-object trajectory is viewed, not copied"
    "test_examples.py|the examples run and draw their figures"
    "test_install.py|cmake --install and pip install . give an importable package"
    "test_tune.py|tune searches as the CLI does, refuses what it refuses, and stops on Ctrl-C"
    "test_progress.py|every verb shows the progress line on a terminal when asked, sweep and tune included")
  if(FINDPATH_BUILD_GL_TESTS)
    list(APPEND _tests "test_render.py|render writes the CLI's frames, poster and run files")
  endif()
  foreach(t ${_tests})
    string(REPLACE "|" ";" t "${t}")
    list(GET t 0 file)
    list(GET t 1 what)
    set(name "python: ${what}")
    add_test(NAME "${name}"
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
        ${PROJECT_SOURCE_DIR}/app/python/tests/${file})
    set_tests_properties("${name}" PROPERTIES LABELS python TIMEOUT 300
      ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;FINDPATH_EXE=$<TARGET_FILE:findpath>;FINDPATH_BUILD_DIR=${CMAKE_BINARY_DIR};MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# The scenario fuzzer's target with a plain main: the seeds (every committed scenario, good and
# bad) and every input the fuzzer ever failed on must pass it.
add_executable(fuzz_replay fuzz/scenario_fuzzer.cpp fuzz/replay_main.cpp)
target_link_libraries(fuzz_replay PRIVATE findpath::io findpath_flags)
target_compile_definitions(fuzz_replay PRIVATE
  FINDPATH_FUZZ_BASE="${PROJECT_SOURCE_DIR}/assets/scenarios")
add_test(NAME "fuzz: the seeds and the regression inputs replay clean"
  COMMAND fuzz_replay ${PROJECT_SOURCE_DIR}/assets/scenarios
    ${PROJECT_SOURCE_DIR}/tests/io/bad_scenarios ${PROJECT_SOURCE_DIR}/tests/fuzz/regressions)
# Likewise the model fuzzer's (scenarios without meshes, a few steps of the controller).
add_executable(fuzz_replay_model fuzz/model_fuzzer.cpp fuzz/replay_main.cpp)
target_link_libraries(fuzz_replay_model PRIVATE findpath::io findpath_flags)
add_test(NAME "fuzz: the model fuzzer's seeds and regression inputs replay clean"
  COMMAND fuzz_replay_model ${PROJECT_SOURCE_DIR}/assets/scenarios
    ${PROJECT_SOURCE_DIR}/tests/io/bad_scenarios ${PROJECT_SOURCE_DIR}/tests/fuzz/regressions)

# How a configure decides on the Python module, where the first python3 lacks NumPy.
add_test(NAME "configure: the Python module is built with a python3 that has NumPy, and only the user's choice is cached"
  COMMAND ${PROJECT_SOURCE_DIR}/tests/configure/python_module ${PROJECT_SOURCE_DIR})
set_tests_properties("configure: the Python module is built with a python3 that has NumPy, and only the user's choice is cached"
  PROPERTIES LABELS configure SKIP_RETURN_CODE 77 TIMEOUT 300)

add_test(NAME "configure: without three.js (libjs-three) the configure fails and says what to install"
  COMMAND ${PROJECT_SOURCE_DIR}/tests/configure/three_js ${PROJECT_SOURCE_DIR})
set_tests_properties("configure: without three.js (libjs-three) the configure fails and says what to install"
  PROPERTIES LABELS configure TIMEOUT 300)

# The plug-in installed and used from another CMake project (the README's example), and refused
# by a program of another build; then the same from a plug-in-only build (Eigen and Bullet alone),
# which configures and compiles findpath's core again: labelled, so that the sanitizer pass,
# which adds nothing to it, leaves it out.
add_test(NAME "install: a Bullet program of its own finds findpath::physics and steers with it"
  COMMAND ${PROJECT_SOURCE_DIR}/tests/install/run_consumer ${CMAKE_BINARY_DIR})
add_test(NAME "install: -DFINDPATH_BUILD_APP=OFF installs the plug-in with Eigen and Bullet alone"
  COMMAND ${PROJECT_SOURCE_DIR}/tests/install/run_consumer --plugin ${PROJECT_SOURCE_DIR})
set_tests_properties("install: -DFINDPATH_BUILD_APP=OFF installs the plug-in with Eigen and Bullet alone"
  PROPERTIES LABELS configure TIMEOUT 600)

# Real distributed engines: OpenMPI's mpirun, where MPI was found (the settings it needs on a
# 2-core machine, as root, are in tests/cluster/mpi_sweep.sh).
if(FINDPATH_MPIEXEC)
  foreach(mode identical killed)
    if(mode STREQUAL identical)
      set(name "mpi: mpirun -np 3 (oversubscribed) sweeps and tunes byte for byte as one process does")
    else()
      set(name "mpi: a killed rank fails the sweep, keeps its rows, and the sweep resumes")
    endif()
    add_test(NAME "${name}"
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_sweep.sh $<TARGET_FILE:findpath>
        ${FINDPATH_MPIEXEC} ${PROJECT_SOURCE_DIR} ${mode})
    set_tests_properties("${name}" PROPERTIES RESOURCE_LOCK cores TIMEOUT 300)
  endforeach()
else()
  message(STATUS "findpath: no MPI: the mpi: tests are skipped (apt-get install libopenmpi-dev)")
endif()

# A real single-host Slurm cluster with munge (two emulated nodes), started and stopped around
# the test that submits assets/cluster/sweep.sbatch as it ships.
find_program(FINDPATH_SLURMCTLD slurmctld PATHS /usr/sbin)
find_program(FINDPATH_MUNGED munged PATHS /usr/sbin)
if(FINDPATH_SLURMCTLD AND FINDPATH_MUNGED)
  set(cluster ${CMAKE_BINARY_DIR}/slurm-fixture)
  add_test(NAME "slurm: start a cluster of two nodes"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_cluster.sh start ${cluster})
  add_test(NAME "slurm: stop every daemon the cluster started"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_cluster.sh stop ${cluster})
  add_test(NAME "slurm: sweep.sbatch shards on both nodes, and the merge job writes one sweep's files"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_sweep.sh $<TARGET_FILE:findpath>
      ${PROJECT_SOURCE_DIR} ${cluster})
  set_tests_properties("slurm: start a cluster of two nodes" PROPERTIES FIXTURES_SETUP slurm)
  set_tests_properties("slurm: stop every daemon the cluster started" PROPERTIES
    FIXTURES_CLEANUP slurm)
  set_tests_properties(
    "slurm: sweep.sbatch shards on both nodes, and the merge job writes one sweep's files"
    PROPERTIES FIXTURES_REQUIRED slurm RESOURCE_LOCK cores TIMEOUT 300)
else()
  message(STATUS "findpath: no slurmctld or munged: the slurm: tests are skipped "
                 "(apt-get install slurm-wlm munge)")
endif()

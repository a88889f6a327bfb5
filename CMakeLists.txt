cmake_minimum_required(VERSION 3.25)
project(findpath VERSION 0.1.0 LANGUAGES CXX)

# OFF: only the Bullet plug-in and the core (findpath::physics, findpath::core), with Eigen and
# Bullet alone: no CLI11, nlohmann-json, assimp, NLopt, GL, FreeType or ffmpeg.
option(FINDPATH_BUILD_APP "Build the findpath tool and the libraries it alone needs" ON)
# Tests and benchmarks are findpath's own business: off when it is built inside another project.
if(FINDPATH_BUILD_APP AND PROJECT_IS_TOP_LEVEL)
  set(_findpath_own ON)
else()
  set(_findpath_own OFF)
endif()
option(FINDPATH_BUILD_TESTS "Build the Catch2 tests" ${_findpath_own})
option(FINDPATH_BUILD_GL_TESTS
  "Also build the tests that need OpenGL (OSMesa, EGL), Xvfb or Chromium" ON)
option(FINDPATH_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ${_findpath_own})
# x86-64-v3 is AVX2 + FMA: Eigen's 4-wide packets. (-march=native would add AVX-512 here, where
# GCC 12 warns falsely inside its own intrinsics and Zen 4 gains little.) Empty: the default.
set(FINDPATH_ARCH "x86-64-v3" CACHE STRING "Value of -march for findpath's own code")
option(FINDPATH_WERROR "Treat warnings as errors (CI)" OFF)
option(FINDPATH_WITH_VIEWER "Build the desktop viewer (GLFW, Dear ImGui): findpath view" ON)
option(FINDPATH_WITH_EGL "Also offer an EGL surfaceless GL context beside OSMesa" ON)
# Sanitizers for every target of the build, e.g. "address,undefined" (the CI job .ci/sanitize).
set(FINDPATH_SANITIZE "" CACHE STRING "Value of -fsanitize= for the whole build (empty: none)")
option(FINDPATH_FUZZ "Build the libFuzzer scenario fuzzer (clang; see tests/fuzz/run)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(FINDPATH_SANITIZE)
  # Any report is a failure: no recovery, and frames kept for readable stacks.
  add_compile_options(-fsanitize=${FINDPATH_SANITIZE} -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FINDPATH_SANITIZE})
endif()
if(FINDPATH_FUZZ)
  # Coverage for libFuzzer in every library the fuzzer reaches.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Flags every findpath target shares, kept off the imported libraries.
add_library(findpath_flags INTERFACE)
# GCC 12 reports false -Wrestrict on std::string's operator+ at -O2 (GCC bug 105329).
target_compile_options(findpath_flags INTERFACE -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${FINDPATH_WERROR}>:-Werror>
  # Identical bits for identical input: no contraction into FMA behind the source's back.
  -ffp-contract=off)

# The Python module `findpath` (app/python), with Python 3, its headers, NumPy and pybind11
# (Debian: python3-dev python3-numpy pybind11-dev). AUTO builds it where they are found and says
# why not elsewhere; only the user's ON or OFF is kept, so that the next configure looks again.
# Never in a sanitized build: the module would be loaded into an uninstrumented python3, where
# ASan's runtime is not the first library and aborts the import.
set(_findpath_python_doc
  "Build the Python module findpath (pybind11, NumPy): AUTO where it can be, ON (or fail), OFF")
# The option used to be a BOOL that cached AUTO's OFF as if the user had chosen it: ask again.
get_property(_findpath_python_old_doc CACHE FINDPATH_PYTHON PROPERTY HELPSTRING)
if(_findpath_python_old_doc STREQUAL "Build the Python module findpath (pybind11, NumPy)")
  set(FINDPATH_PYTHON AUTO CACHE STRING "${_findpath_python_doc}" FORCE)
endif()
set(FINDPATH_PYTHON AUTO CACHE STRING "${_findpath_python_doc}")
set_property(CACHE FINDPATH_PYTHON PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${FINDPATH_PYTHON}" _findpath_python_asked)
if(NOT _findpath_python_asked MATCHES "^(AUTO|ON|OFF|TRUE|FALSE|YES|NO|Y|N|1|0)$")
  message(FATAL_ERROR "findpath: FINDPATH_PYTHON is \"${FINDPATH_PYTHON}\"; expected AUTO, ON or OFF")
endif()
set(_findpath_python_why "")
if(NOT _findpath_python_asked STREQUAL "AUTO" AND NOT FINDPATH_PYTHON)
  set(_findpath_python_why "FINDPATH_PYTHON is OFF")
elseif(NOT FINDPATH_BUILD_APP)
  set(_findpath_python_why "FINDPATH_BUILD_APP is OFF")
elseif(FINDPATH_SANITIZE)
  set(_findpath_python_why "a sanitized build (FINDPATH_SANITIZE=${FINDPATH_SANITIZE}) cannot be loaded into python3")
else()
  # FindPython takes the first python3 it meets, with or without NumPy (pyenv's and conda's
  # come before Debian's): unless told which, take the first of these that has NumPy and headers.
  if(NOT Python3_EXECUTABLE)
    find_program(_findpath_python_first python3 NO_CACHE)
    foreach(_candidate IN ITEMS ${_findpath_python_first} /usr/bin/python3)
      execute_process(COMMAND ${_candidate} -c
        "import os, sysconfig, numpy; assert os.path.isfile(os.path.join(sysconfig.get_paths()['include'], 'Python.h'))"
        RESULT_VARIABLE _findpath_python_fails OUTPUT_QUIET ERROR_QUIET)
      if(_findpath_python_fails EQUAL 0)
        set(Python3_EXECUTABLE ${_candidate})
        break()
      endif()
    endforeach()
  endif()
  find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy QUIET)
  if(NOT Python3_FOUND)
    set(_findpath_python_why "no Python 3 with its headers and NumPy found (Debian: python3-dev python3-numpy; another interpreter: -DPython3_EXECUTABLE=...)")
  else()
    find_package(pybind11 2.6 CONFIG QUIET)
    if(NOT pybind11_FOUND)
      set(_findpath_python_why "pybind11 not found (Debian: pybind11-dev)")
    endif()
  endif()
endif()
if(_findpath_python_why STREQUAL "")
  set(FINDPATH_PYTHON_MODULE ON)
  # The module is a shared object: every static library it links must be position-independent.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  message(STATUS "findpath: Python module built (Python ${Python3_VERSION} at ${Python3_EXECUTABLE}, "
    "NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION}): import findpath with "
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python; -DFINDPATH_PYTHON=OFF leaves it out")
elseif(_findpath_python_asked STREQUAL "AUTO" OR NOT FINDPATH_PYTHON)
  set(FINDPATH_PYTHON_MODULE OFF)
  message(STATUS "findpath: Python module not built: ${_findpath_python_why}")
else()
  message(FATAL_ERROR "findpath: FINDPATH_PYTHON is ON, but ${_findpath_python_why}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# Bullet in double precision, as findpath::bullet (its CMake package or pkg-config, checked).
include(cmake/FindBulletDouble.cmake)

# A library of the plug-in, installed for find_package(findpath) as findpath::NAME: its headers
# (the caller's include/) and the target in findpathTargets. Public C++20: the headers need it
# (a defaulted operator==, among others), whatever standard the consumer's compiler defaults to.
function(findpath_plugin_library target name)
  add_library(findpath::${name} ALIAS ${target})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT findpathTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

add_subdirectory(lib/core)
add_subdirectory(lib/physics)
if(FINDPATH_BUILD_APP)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(CLI11 2.1 REQUIRED)
  find_package(PkgConfig REQUIRED)
  add_subdirectory(lib/io)
  add_subdirectory(lib/render)
  add_subdirectory(lib/platform)
  add_subdirectory(lib/media)
  add_subdirectory(app/findpath)
  if(FINDPATH_PYTHON_MODULE)
    add_subdirectory(app/python)
  endif()
endif()

# The Bullet plug-in, installable: `cmake --install build --prefix P`, then in a user's project
# find_package(findpath CONFIG REQUIRED) and target_link_libraries(app PRIVATE findpath::physics)
# (findpath::core comes along, with Eigen, double-precision Bullet and the -march it was built
# for). The findpath executable is installed too.
if(FINDPATH_BUILD_APP)
  install(TARGETS findpath RUNTIME)
endif()
install(EXPORT findpathTargets NAMESPACE findpath:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/findpath)
configure_package_config_file(cmake/findpathConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/findpathConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/findpath)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/findpathConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/findpathConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/findpathConfigVersion.cmake cmake/FindBulletDouble.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/findpath)

if(FINDPATH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(app/bench)
endif()

if(FINDPATH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(FINDPATH_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()

# The command-line tool: one file per command, the run pipeline they share, and main.
# findpath tune's optimiser: NLopt (Debian: libnlopt-cxx-dev), in the pipeline for both front ends.
pkg_check_modules(NLopt REQUIRED IMPORTED_TARGET nlopt_cxx>=2.7)
# The run pipeline and what the front ends share (the CLI here, the Python module in app/python):
# loading with overrides, the Model, the engines, the report, the verdict, generate's scenarios,
# a study's runs. One library, linked by both, so that there is no second implementation.
# (ranks.cpp, a sweep's MPI ranks, is each front end's own: MPI in the executable where found,
# one process in the Python module.)
add_library(findpath_pipeline STATIC cli.cpp pipeline.cpp progress.cpp verdict.cpp generate.cpp
  study.cpp sweep.cpp render.cpp tune.cpp)
target_include_directories(findpath_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(findpath_pipeline PUBLIC findpath::core findpath::io findpath::physics
  findpath::render findpath::platform findpath::media CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::NLopt findpath_flags)
target_compile_definitions(findpath_pipeline PUBLIC FINDPATH_VERSION="${PROJECT_VERSION}")
add_executable(findpath main.cpp simulate.cpp validate.cpp ranks.cpp merge.cpp)
target_link_libraries(findpath PRIVATE findpath_pipeline findpath_flags)
# MPI (mpirun -np K findpath sweep ...): built where CMake finds it.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_link_libraries(findpath PRIVATE MPI::MPI_CXX)
  target_compile_definitions(findpath PRIVATE FINDPATH_WITH_MPI)
  message(STATUS "findpath: MPI found (${MPIEXEC_EXECUTABLE}): sweep runs under mpirun and srun")
else()
  message(STATUS "findpath: MPI not found: sweep runs on one machine (its MPI tests are skipped)")
endif()
if(MPI_CXX_FOUND)
  set(FINDPATH_MPIEXEC "${MPIEXEC_EXECUTABLE}" CACHE INTERNAL "mpiexec for the MPI tests")
else()
  set(FINDPATH_MPIEXEC "" CACHE INTERNAL "mpiexec for the MPI tests")
endif()
if(FINDPATH_WITH_VIEWER)
  pkg_check_modules(ImGui REQUIRED IMPORTED_TARGET imgui)
  target_sources(findpath PRIVATE view.cpp)
  target_compile_definitions(findpath PRIVATE FINDPATH_WITH_VIEWER)
  target_link_libraries(findpath PRIVATE PkgConfig::ImGui ${CMAKE_DL_LIBS})
endif()

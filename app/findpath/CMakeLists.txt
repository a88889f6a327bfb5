# The command-line tool: one file per command, the run pipeline they share, and main.
# findpath tune's optimiser: NLopt (Debian: libnlopt-cxx-dev).
pkg_check_modules(NLopt REQUIRED IMPORTED_TARGET nlopt_cxx>=2.7)
add_executable(findpath main.cpp cli.cpp pipeline.cpp progress.cpp verdict.cpp
  simulate.cpp validate.cpp render.cpp study.cpp sweep.cpp ranks.cpp merge.cpp tune.cpp generate.cpp)
target_link_libraries(findpath PRIVATE findpath::core findpath::io findpath::physics findpath::render
  findpath::platform findpath::media CLI11::CLI11 PkgConfig::NLopt nlohmann_json::nlohmann_json
  findpath_flags)
target_compile_definitions(findpath PRIVATE FINDPATH_VERSION="${PROJECT_VERSION}")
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

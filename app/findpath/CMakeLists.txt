add_executable(findpath main.cpp sweep.cpp)
target_link_libraries(findpath PRIVATE findpath::core findpath::io findpath::physics findpath::render
  findpath::platform findpath::media CLI11::CLI11 nlohmann_json::nlohmann_json findpath_flags)
if(FINDPATH_WITH_VIEWER)
  pkg_check_modules(ImGui REQUIRED IMPORTED_TARGET imgui)
  target_sources(findpath PRIVATE view.cpp)
  target_compile_definitions(findpath PRIVATE FINDPATH_WITH_VIEWER)
  target_link_libraries(findpath PRIVATE PkgConfig::ImGui nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
endif()

add_executable(findpath main.cpp sweep.cpp)
target_link_libraries(findpath PRIVATE findpath::core findpath::io findpath::physics findpath::render
  findpath::platform findpath::media CLI11::CLI11 findpath_flags)

# A Bullet program of someone else's that uses findpath's plug-in from an installed findpath:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where findpath was installed>
cmake_minimum_required(VERSION 3.25)
project(steered_world LANGUAGES CXX)
find_package(findpath CONFIG REQUIRED)
# No C++ standard of its own: findpath::physics brings the C++20 its headers need.
add_executable(steered_world main.cpp)
target_link_libraries(steered_world PRIVATE findpath::physics)
# The same program's kind compiled for another processor level: the plug-in must refuse it.
add_executable(wrong_build wrong_build.cpp right_build.cpp)
target_link_libraries(wrong_build PRIVATE findpath::physics)
# A source's own options come after the usage requirements' -march, so they win.
set_source_files_properties(wrong_build.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64")

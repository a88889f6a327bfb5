# A Bullet program of someone else's that uses findpath's plug-in from an installed findpath:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where findpath was installed>
cmake_minimum_required(VERSION 3.25)
project(steered_world LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(findpath CONFIG REQUIRED)
add_executable(steered_world main.cpp)
target_link_libraries(steered_world PRIVATE findpath::physics)

# findpath::io: scenario files in, results out.
find_package(assimp REQUIRED)
add_library(findpath_io
  src/csv.cpp
  src/mesh_file.cpp
  src/output.cpp
  src/results.cpp
  src/trajectory_file.cpp
  src/trajectory_reader.cpp
  src/scenario_json.cpp)
add_library(findpath::io ALIAS findpath_io)
target_include_directories(findpath_io PUBLIC include)
target_link_libraries(findpath_io PUBLIC findpath::core PRIVATE nlohmann_json::nlohmann_json assimp::assimp findpath_flags)

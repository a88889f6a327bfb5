// Meshes in through assimp (OBJ, STL, PLY, glTF, ...), out as plain MeshData.
#pragma once

#include <filesystem>
#include <stdexcept>

#include "findpath/core/mesh.hpp"

namespace findpath {

class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// All the file's meshes, triangulated, with smooth normals and the first material's diffuse
// colour. Throws MeshError: no such file, a format assimp cannot read, no triangles.
MeshData loadMesh(const std::filesystem::path& file);

}  // namespace findpath

// Meshes in through assimp (OBJ, STL, PLY, glTF, ...), out as plain MeshData.
#pragma once

#include <filesystem>

#include "findpath/core/mesh.hpp"
#include "findpath/io/errors.hpp"

namespace findpath {

// All the file's meshes, triangulated, with smooth normals and the first material's diffuse
// colour. Throws MeshError: no such file, a format assimp cannot read, no triangles.
MeshData loadMesh(const std::filesystem::path& file);

}  // namespace findpath

#include "findpath/io/mesh_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

namespace findpath {

MeshData loadMesh(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw MeshError("no such file");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_GenSmoothNormals |
                                           aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw MeshError(std::string("assimp cannot read it (") + importer.GetErrorString() + ")");
  }
  MeshData out;
  int vertices = 0, triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    vertices += static_cast<int>(scene->mMeshes[m]->mNumVertices);
    for (unsigned f = 0; f < scene->mMeshes[m]->mNumFaces; ++f)
      triangles += scene->mMeshes[m]->mFaces[f].mNumIndices == 3;
  }
  out.vertices.resize(vertices, 3);
  out.normals.resize(vertices, 3);
  out.triangles.resize(triangles, 3);
  int v0 = 0, t = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      out.vertices.row(v0 + v) << mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z;
      if (mesh->HasNormals()) {
        out.normals.row(v0 + v) << mesh->mNormals[v].x, mesh->mNormals[v].y, mesh->mNormals[v].z;
      } else {
        out.normals.row(v0 + v) << 0, 0, 1;
      }
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.row(t++) << v0 + static_cast<int>(face.mIndices[0]),
          v0 + static_cast<int>(face.mIndices[1]), v0 + static_cast<int>(face.mIndices[2]);
    }
    v0 += static_cast<int>(mesh->mNumVertices);
  }
  if (out.empty()) throw MeshError("the file holds no triangles");
  for (int v = 0; v < out.vertices.rows(); ++v) {
    if (!out.vertices.row(v).allFinite()) {
      throw MeshError("vertex " + std::to_string(v + 1) + " is not a finite point");
    }
  }
  if (scene->mNumMaterials > 0) {
    aiColor4D c;
    if (scene->mMaterials[scene->mMeshes[0]->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, c) ==
        AI_SUCCESS) {
      out.colour = Eigen::Vector3f(c.r, c.g, c.b);
    }
  }
  return out;
}

}  // namespace findpath

// Triangle meshes as plain data (what the assimp loader returns), and the spheres that cover
// one, which is all the controller knows of it.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace findpath {

struct MeshData {
  Eigen::Matrix<double, Eigen::Dynamic, 3>
      vertices;                                      // scene units (after the obstacle's transform)
  Eigen::Matrix<double, Eigen::Dynamic, 3> normals;  // one per vertex, unit length
  Eigen::Matrix<int, Eigen::Dynamic, 3> triangles;   // vertex indices
  Eigen::Vector3f colour = Eigen::Vector3f(0.6f, 0.6f, 0.62f);  // base colour, 0..1

  bool empty() const { return triangles.rows() == 0; }
  // The same sizes and numbers (Eigen's own == is for matrices of one size).
  bool operator==(const MeshData& o) const;
  // The mesh scaled, rotated (degrees about x, then y, then z) and moved to `position`.
  MeshData transformed(const Eigen::Vector3d& position, const Eigen::Vector3d& rotationDegrees,
                       const Eigen::Vector3d& scale) const;
};

struct CoverSphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

// Spheres whose union contains every point of every triangle: each triangle is split into four
// until the sphere around it (centred on its centroid, through its farthest vertex) has a radius
// of at most maxRadius, and that sphere holds it since a sphere is convex. Spheres inside others
// are dropped. Smaller maxRadius: a tighter cover, more spheres.
std::vector<CoverSphere> sphereCover(const MeshData& mesh, double maxRadius);

// Distance from p to the nearest point of any triangle.
double distanceToMesh(const MeshData& mesh, const Eigen::Vector3d& p);

// Whether p lies inside the closed surface (a ray along +x crosses it an odd number of times).
bool insideMesh(const MeshData& mesh, const Eigen::Vector3d& p);

}  // namespace findpath

#include "findpath/core/mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

namespace findpath {

MeshData MeshData::transformed(const Eigen::Vector3d& position, const Eigen::Vector3d& rot,
                               const Eigen::Vector3d& scale) const {
  const double d = M_PI / 180.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(rot(2) * d, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(rot(1) * d, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rot(0) * d, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  MeshData out = *this;
  for (int v = 0; v < vertices.rows(); ++v) {
    out.vertices.row(v) =
        (r * scale.cwiseProduct(vertices.row(v).transpose()) + position).transpose();
    if (v < normals.rows()) {
      // Normals transform by the inverse transpose of the linear part.
      out.normals.row(v) =
          (r * normals.row(v).transpose().cwiseQuotient(scale)).normalized().transpose();
    }
  }
  return out;
}

namespace {

void cover(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
           double maxRadius, int depth, std::vector<CoverSphere>& out) {
  const Eigen::Vector3d centre = (a + b + c) / 3.0;
  const double r = std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()});
  if (r <= maxRadius || depth >= 16) {
    out.push_back({centre, r});
    return;
  }
  const Eigen::Vector3d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
  cover(a, ab, ca, maxRadius, depth + 1, out);
  cover(ab, b, bc, maxRadius, depth + 1, out);
  cover(ca, bc, c, maxRadius, depth + 1, out);
  cover(ab, bc, ca, maxRadius, depth + 1, out);
}

}  // namespace

std::vector<CoverSphere> sphereCover(const MeshData& mesh, double maxRadius) {
  std::vector<CoverSphere> all;
  for (int t = 0; t < mesh.triangles.rows(); ++t) {
    cover(mesh.vertices.row(mesh.triangles(t, 0)).transpose(),
          mesh.vertices.row(mesh.triangles(t, 1)).transpose(),
          mesh.vertices.row(mesh.triangles(t, 2)).transpose(), maxRadius, 0, all);
  }
  // Drop spheres inside another (neighbours of a grid cell only: a sphere can only contain one
  // of at most its own size nearby). Largest first, so the keepers are the big ones.
  std::sort(all.begin(), all.end(), [](const CoverSphere& p, const CoverSphere& q) {
    return p.radius > q.radius ||
           (p.radius == q.radius &&
            std::lexicographical_compare(p.center.data(), p.center.data() + 3, q.center.data(),
                                         q.center.data() + 3));
  });
  const double cell = 2.0 * maxRadius;
  std::map<std::array<long, 3>, std::vector<int>> grid;
  std::vector<CoverSphere> kept;
  for (const CoverSphere& s : all) {
    const std::array<long, 3> key = {std::lround(s.center(0) / cell),
                                     std::lround(s.center(1) / cell),
                                     std::lround(s.center(2) / cell)};
    bool inside = false;
    for (long dx = -1; dx <= 1 && !inside; ++dx) {
      for (long dy = -1; dy <= 1 && !inside; ++dy) {
        for (long dz = -1; dz <= 1 && !inside; ++dz) {
          auto it = grid.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == grid.end()) continue;
          for (int k : it->second) {
            if ((kept[k].center - s.center).norm() + s.radius <= kept[k].radius) inside = true;
          }
        }
      }
    }
    if (inside) continue;
    grid[key].push_back(static_cast<int>(kept.size()));
    kept.push_back(s);
  }
  return kept;
}

}  // namespace findpath

#include "findpath/core/mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace findpath {

bool MeshData::operator==(const MeshData& o) const {
  auto same = [](const auto& a, const auto& b) {
    return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
  };
  return same(vertices, o.vertices) && same(normals, o.normals) && same(triangles, o.triangles) &&
         colour == o.colour;
}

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

namespace {

// Nearest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

double distanceToMesh(const MeshData& m, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < m.triangles.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(m.triangles(t, 0)).transpose();
    const Eigen::Vector3d b = m.vertices.row(m.triangles(t, 1)).transpose();
    const Eigen::Vector3d c = m.vertices.row(m.triangles(t, 2)).transpose();
    best = std::min(best, (closestOnTriangle(p, a, b, c) - p).norm());
  }
  return best;
}

bool insideMesh(const MeshData& m, const Eigen::Vector3d& p) {
  // A slightly tilted ray, so that it does not run along the edges of axis-aligned meshes.
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 1e-3, 2e-3).normalized();
  int crossings = 0;
  for (int t = 0; t < m.triangles.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(m.triangles(t, 0)).transpose();
    const Eigen::Vector3d e1 = m.vertices.row(m.triangles(t, 1)).transpose() - a;
    const Eigen::Vector3d e2 = m.vertices.row(m.triangles(t, 2)).transpose() - a;
    // Moller-Trumbore.
    const Eigen::Vector3d h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    crossings += e2.dot(q) / det > 0;
  }
  return crossings % 2 == 1;
}

}  // namespace findpath

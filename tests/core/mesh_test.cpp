// The sphere cover of a mesh: every point of every triangle inside some sphere.
#include <catch2/catch.hpp>
#include <random>

#include "findpath/core/mesh.hpp"
#include "findpath/io/mesh_file.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

bool covered(const std::vector<CoverSphere>& cover, const Eigen::Vector3d& p) {
  for (const CoverSphere& s : cover) {
    if ((s.center - p).norm() <= s.radius * (1 + 1e-12)) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("The sphere cover contains every vertex and every triangle's points", "[mesh][cover]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const char* name : {"pillar", "shelf", "wall_window", "quadrotor"}) {
    const MeshData mesh =
        loadMesh(test::sourceDir() / "assets" / "meshes" / (std::string(name) + ".obj"))
            .transformed({3, -2, 1}, {10, 20, 30}, {20, 8, 12});
    for (double r : {4.0, 1.5, 0.6}) {
      const auto cover = sphereCover(mesh, r);
      INFO(name << " at radius " << r << ": " << cover.size() << " spheres");
      REQUIRE(!cover.empty());
      for (const CoverSphere& s : cover) CHECK(s.radius <= r);
      int missed = 0;
      for (int v = 0; v < mesh.vertices.rows(); ++v)
        missed += !covered(cover, mesh.vertices.row(v).transpose());
      // Random points of every triangle (barycentric), and its edge midpoints.
      for (int t = 0; t < mesh.triangles.rows(); ++t) {
        const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)).transpose();
        const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(t, 1)).transpose();
        const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(t, 2)).transpose();
        for (int k = 0; k < 20; ++k) {
          double x = u(rng), y = u(rng);
          if (x + y > 1) x = 1 - x, y = 1 - y;
          missed += !covered(cover, a + x * (b - a) + y * (c - a));
        }
        missed += !covered(cover, 0.5 * (a + b)) + !covered(cover, 0.5 * (b + c));
      }
      CHECK(missed == 0);
    }
  }
}

TEST_CASE("A tighter cover has more, smaller spheres", "[mesh][cover]") {
  const MeshData wall = loadMesh(test::sourceDir() / "assets" / "meshes" / "wall_window.obj")
                            .transformed({0, 0, 0}, {0, 0, 0}, {60, 20, 60});
  const auto loose = sphereCover(wall, 6.0), tight = sphereCover(wall, 1.5);
  CHECK(tight.size() > 4 * loose.size());
}

TEST_CASE("Inside and distance to a mesh", "[mesh]") {
  const MeshData pillar = loadMesh(test::sourceDir() / "assets" / "meshes" / "pillar.obj")
                              .transformed({10, 0, 0}, {0, 0, 0}, {2, 2, 10});
  CHECK(insideMesh(pillar, {10, 0, 5}));
  CHECK_FALSE(insideMesh(pillar, {15, 0, 5}));
  CHECK_FALSE(insideMesh(pillar, {10, 0, 12}));
  // Along +x the nearest point is a vertex of the octagon (radius 2); at 22.5 degrees, the middle
  // of a face, cos(22.5 deg) * 2 from the axis.
  CHECK(distanceToMesh(pillar, {15, 0, 5}) == Approx(3.0).epsilon(1e-9));
  const double a = M_PI / 8;
  CHECK(distanceToMesh(pillar, {10 + 5 * std::cos(a), 5 * std::sin(a), 5}) ==
        Approx(5 - 2 * std::cos(a)).epsilon(1e-6));  // the OBJ keeps 6 decimals
  CHECK(distanceToMesh(pillar, {10, 0, 13}) == Approx(3.0).epsilon(1e-9));
}

// The neighbour lists against a scan of all pairs: what they list, and in what order.
#include <catch2/catch.hpp>

#include "findpath/core/spatial.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace findpath;

namespace {

// n spheres of radii in [0.5, 2] at random in a box of half side `half`.
void randomSpheres(int n, double half, std::uint64_t seed, Points& x, Eigen::VectorXd& r) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> at(-half, half), size(0.5, 2.0);
  x.resize(n, 3);
  r.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) x(i, a) = at(rng);
    r(i) = size(rng);
  }
}

}  // namespace

TEST_CASE("Neighbour lists hold exactly the pairs within reach plus skin, in ascending order",
          "[spatial]") {
  // Dense enough that a sphere has dozens of candidates around it, with unequal radii, so that
  // the candidates' groups of four end anywhere and a sphere's own lane falls anywhere in them.
  const int n = 1500;
  Points x;
  Eigen::VectorXd r;
  randomSpheres(n, 20.0, 3, x, r);
  const double reach = 4.0, skin = 1.0;
  ThreadPool pool(2);
  NeighbourLists one(reach, skin), two(reach, skin);
  REQUIRE(one.update(x, r, nullptr, 1));
  REQUIRE(two.update(x, r, &pool, 2));
  REQUIRE(one.entries() == two.entries());
  long long listed = 0, missing = 0, extra = 0;
  for (int s = 0; s < n; ++s) {
    const int i = one.order()[s];
    int count = 0, count2 = 0;
    const int* row = one.row(s, count);
    const int* row2 = two.row(s, count2);
    REQUIRE(count == count2);
    std::vector<char> in(n, 0);
    for (int e = 0; e < count; ++e) {
      REQUIRE(row[e] == row2[e]);
      REQUIRE(row[e] >= 0);
      REQUIRE(row[e] < n);
      if (e > 0) REQUIRE(row[e] > row[e - 1]);  // ascending: no pair twice
      in[one.order()[row[e]]] = 1;
    }
    for (int j = 0; j < n; ++j) {
      const double d = (x.row(i) - x.row(j)).norm() - r(i) - r(j);
      const bool near = j != i && d < reach + skin - 1e-9;
      const bool far = j == i || d > reach + skin + 1e-9;
      missing += near && !in[j];
      extra += far && in[j];
    }
    listed += count;
  }
  CHECK(missing == 0);
  CHECK(extra == 0);
  CHECK(listed > 20 * n);  // dense: the groups of four were exercised
}

TEST_CASE("The grids take any cell size and any points: no overflow, no endless loop",
          "[spatial][errors]") {
  // Issue 26: a cell of 1e-300 over a planar box (one axis of extent 0) gave a grid of billions
  // of cells (SIGSEGV), and a point that was not finite made the cell size NaN (an endless loop).
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Points planar(3, 3);
  planar << 200, 90, 200, 150, 50, 200, 100, 90, 200;
  Points strange = planar;
  strange(1, 0) = nan;
  strange(2, 2) = inf;
  for (const Points* x : {&planar, &strange}) {
    for (double cell : {1e-300, 1e-200, 1e-9, 4.0, 1e300, inf, nan, 0.0, -1.0}) {
      INFO("cell " << cell << (x == &strange ? ", points not finite" : ""));
      CellGrid grid;
      grid.build(*x, cell);
      CHECK(grid.cell() > 0.0);
      CHECK(std::isfinite(grid.cell()));
      REQUIRE(grid.order().size() == 3u);
      std::vector<std::pair<int, int>> runs;
      // Every point lies in the grid, and the finite ones within a cell of each other find
      // each other (a cell too small is enlarged, never the contract broken).
      for (int i = 0; i < 3; ++i) {
        grid.neighbourRuns(i, runs);
        int found = 0;
        for (const auto& [b, e] : runs) found += e - b;
        CHECK(found >= 1);
      }
      SphereGrid spheres;
      spheres.build(*x, Eigen::VectorXd::Constant(3, 5.0), cell);
      int count = 0;
      spheres.candidates(Eigen::Vector3d(nan, 0, 0), count);
      CHECK(count == 0);
      spheres.candidates(Eigen::Vector3d(inf, -inf, 0), count);
      CHECK(count == 0);
    }
  }
}

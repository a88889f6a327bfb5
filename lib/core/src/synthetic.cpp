#include "findpath/core/synthetic.hpp"

#include <cmath>
#include <random>

namespace findpath {

Scenario latticeScenario(int n, int obstacles, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  // The top 53 bits as a double in [0, 1): the same on every standard library.
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const int count = std::max(n, obstacles);
  const int side = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count)))));
  constexpr double spacing = 10.0, jitter = 0.5;
  auto site = [&](int index, double offset) {
    Eigen::Vector3d p(index % side, (index / side) % side, index / (side * side));
    for (int a = 0; a < 3; ++a) p(a) = spacing * (p(a) + offset) + jitter * (unit() - 0.5);
    return p;
  };
  Scenario sc;
  sc.name = "lattice" + std::to_string(n);
  sc.description = "generated: objects, targets and obstacles on three interleaved lattices";
  sc.duration = 10.0;
  sc.step = 0.01;
  sc.alpha = 2.0;
  sc.beta = 2.0;
  // A random permutation sends each object across the lattice, so paths cross.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(unit() * (i + 1))]);
  for (int i = 0; i < n; ++i) {
    ObjectSpec o;
    o.name = "A" + std::to_string(i + 1);
    o.position = site(i, 0.0);
    o.velocity = Eigen::Vector3d(unit() - 0.5, unit() - 0.5, unit() - 0.5);
    o.radius = 1.0;
    o.target = {"T" + std::to_string(i + 1), site(order[i], 0.5), 1.5};
    o.convergence = Eigen::Vector3d::Constant(3.0);
    sc.objects.push_back(o);
  }
  for (int k = 0; k < obstacles; ++k) {
    sc.obstacles.push_back(ObstacleSpec::sphere("O" + std::to_string(k + 1), site(k, 0.25), 2.0));
  }
  return sc;
}

}  // namespace findpath

#include "findpath/core/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <unordered_map>

#include "findpath/core/format.hpp"
#include "findpath/core/spatial.hpp"

namespace findpath {

Scenario latticeScenario(int n, int obstacles, std::uint64_t seed, double spacing) {
  std::mt19937_64 rng(seed);
  // The top 53 bits as a double in [0, 1): the same on every standard library.
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const int count = std::max(n, obstacles);
  const int side = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(count)))));
  const double jitter = spacing / 20.0;
  auto site = [&](int index, double offset) {
    Eigen::Vector3d p(index % side, (index / side) % side, index / (side * side));
    for (int a = 0; a < 3; ++a) p(a) = spacing * (p(a) + offset) + jitter * (unit() - 0.5);
    return p;
  };
  Scenario sc;
  sc.name = "lattice" + std::to_string(n);
  sc.description =
      "generated: " + countOf(n, "object", "objects") + " on a cubic lattice of spacing " +
      formatNumber(spacing, 6) +
      ", each sent to a target on a second lattice offset by half a spacing" +
      (obstacles > 0 ? ", and " + std::to_string(obstacles) +
                           (obstacles == 1 ? " obstacle" : " obstacles") + " on a third"
                     : "");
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

namespace findpath {

namespace {

// What every generated swarm shares: the paper's parameters (Table I) for the gains and the
// convergence, solid avoidance (the spheres themselves kept apart), the local L, and targets
// that are not avoided (a swap sends every object through the others' targets).
Scenario swarmBase(const std::string& name, const SwarmSpec& spec) {
  Scenario sc;
  sc.name = name;
  sc.duration = 60.0;
  sc.step = 0.01;
  sc.alpha = 6.0;
  sc.beta = 6.0;
  sc.avoidance = AvoidanceKind::Solid;
  sc.targetsAvoided = false;
  sc.interactionRange =
      spec.interactionRange > 0.0 ? spec.interactionRange : 8.0 * spec.objectRadius;
  sc.integrator = IntegratorKind::Adaptive;
  return sc;
}

ObjectSpec swarmObject(int i, const Eigen::Vector3d& from, const Eigen::Vector3d& to, double r) {
  ObjectSpec o;
  o.name = "A" + std::to_string(i + 1);
  o.position = from;
  o.velocity = Eigen::Vector3d::Zero();
  o.radius = r;
  o.target = {"T" + std::to_string(i + 1), to, 2.0 * r};
  o.convergence = Eigen::Vector3d::Constant(6.0);
  return o;
}

// n objects at radius times the unit points onUnit(i) of a shape ("sphere" or "ring", as
// swarmSize knows them), each sent to the point opposite; `shape` names it in the description.
template <class OnUnit>
Scenario oppositeSwap(const SwarmSpec& spec, const std::string& kind, const std::string& name,
                      const std::string& shape, OnUnit onUnit) {
  const int n = spec.count;
  const double radius = spec.size > 0.0 ? spec.size : swarmSize(kind, n, spec.objectRadius);
  Scenario sc = swarmBase(name + "-" + std::to_string(n), spec);
  sc.description = "generated: " + countOf(n, "object", "objects") + " on " + shape +
                   " of radius " + formatNumber(radius, 6) + ", each sent to the point opposite";
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = onUnit(i);
    sc.objects.push_back(swarmObject(i, radius * p, -radius * p, spec.objectRadius));
  }
  return sc;
}

}  // namespace

double swarmSize(const std::string& kind, int count, double r) {
  const double spacing = 8.0 * r;
  if (kind == "ring") return std::max(20.0 * r, spacing * count / (2.0 * M_PI));
  if (kind == "random")
    return std::max(20.0 * r, 0.5 * spacing * std::cbrt(static_cast<double>(count)));
  return std::max(100.0, spacing * std::sqrt(count / (4.0 * M_PI)));
}

Scenario sphereSwap(const SwarmSpec& spec) {
  const int n = spec.count;
  // A Fibonacci lattice: evenly spread, deterministic.
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  Scenario sc = oppositeSwap(spec, "sphere", "sphere-swap", "a sphere", [&](int i) {
    const double z = n == 1 ? 0.0 : 1.0 - 2.0 * (i + 0.5) / n;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Eigen::Vector3d(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
  });
  sc.description += " (the antipodal swap)";
  return sc;
}

Scenario ringSwap(const SwarmSpec& spec) {
  const int n = spec.count;
  return oppositeSwap(spec, "ring", "ring-swap", "a circle", [&](int i) {
    const double a = 2.0 * M_PI * i / n;
    return Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
  });
}

Scenario randomSwarm(const SwarmSpec& spec) {
  const int n = spec.count;
  const double half = spec.size > 0.0 ? spec.size : swarmSize("random", n, spec.objectRadius);
  Scenario sc = swarmBase("random-" + std::to_string(n), spec);
  sc.description = "generated: " + countOf(n, "object", "objects") +
                   " at random points of a box of half side " + formatNumber(half, 6) + " (seed " +
                   std::to_string(spec.seed) + "), each to another's start";
  std::mt19937_64 rng(spec.seed);
  auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  // Starts on a jittered lattice, so that none overlap; targets a random permutation of it.
  const int side = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n)))));
  const double spacing = 2.0 * half / side;
  std::vector<Eigen::Vector3d> sites;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d p(i % side, (i / side) % side, i / (side * side));
    for (int a = 0; a < 3; ++a) p(a) = -half + spacing * (p(a) + 0.5 + 0.3 * (unit() - 0.5));
    sites.push_back(p);
  }
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(unit() * (i + 1))]);
  // No object to its own start: each one the shuffle left in place trades targets with the next
  // (neither of the two is then in place; every shuffle without such objects is kept as it is).
  for (int i = 0; i < n && n > 1; ++i) {
    if (order[i] == i) std::swap(order[i], order[(i + 1) % n]);
  }
  for (int i = 0; i < n; ++i) {
    sc.objects.push_back(swarmObject(i, sites[i], sites[order[i]], spec.objectRadius));
  }
  return sc;
}

Scenario latticeSwarm(const SwarmSpec& spec) {
  const int n = spec.count;
  const int side = std::max(1, static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n)))));
  // By default lattice1000.json's spacing, 10 for objects of radius 1.5, scaled with the radius.
  const double spacing = spec.size > 0.0 ? 2.0 * spec.size / side : 10.0 * spec.objectRadius / 1.5;
  const Scenario lattice = latticeScenario(n, 0, spec.seed, spacing);
  Scenario sc = swarmBase(lattice.name, spec);
  sc.description = lattice.description;
  sc.objects = lattice.objects;
  sc.duration = 40.0;  // time for the farthest (about 15 spacings) to arrive
  for (ObjectSpec& o : sc.objects) {
    o.radius = spec.objectRadius;
    o.target.radius = 2.0 * spec.objectRadius;
  }
  return sc;
}

double closestStarts(const Scenario& sc) {
  const int n = static_cast<int>(sc.objects.size());
  Points x(n, 3);
  for (int i = 0; i < n; ++i) x.row(i) = sc.objects[i].position.transpose();
  return closestPair(x);
}

double closestTargets(const Scenario& sc) {
  const int n = static_cast<int>(sc.objects.size());
  Points x(n, 3);
  for (int i = 0; i < n; ++i) x.row(i) = sc.objects[i].target.center.transpose();
  return closestPair(x);
}

double closestPair(const Points& x) {
  const int n = static_cast<int>(x.rows());
  double best = std::numeric_limits<double>::infinity();
  if (n < 2) return best;
  // Grid cells of the mean spacing, widened until a pair is found no farther than a cell: the
  // closest pair is then among the neighbours searched.
  const Eigen::Vector3d extent = x.colwise().maxCoeff() - x.colwise().minCoeff();
  double cell = std::max(1e-9, extent.maxCoeff() / std::cbrt(static_cast<double>(n)));
  CellGrid grid;
  std::vector<std::pair<int, int>> runs;
  for (int round = 0; round < 64 && !(best <= grid.cell()); ++round) {
    if (std::isfinite(best)) cell = best;
    grid.build(x, cell);
    cell *= 2.0;
    for (int i = 0; i < n; ++i) {
      grid.neighbourRuns(i, runs);
      for (const auto& [b, e] : runs) {
        for (int s = b; s < e; ++s) {
          const int j = grid.order()[s];
          if (j != i) best = std::min(best, (x.row(i) - x.row(j)).norm());
        }
      }
    }
  }
  return best;
}

Scenario sphereSwapRings(const SwarmSpec& spec, double spacing) {
  const double radius = spec.size > 0.0 ? spec.size : 100.0;
  const double r = spec.objectRadius;
  Scenario sc = swarmBase("sphere-swap-rings", spec);
  // The example's loop, in doubles; the starts placed so far in cells of a diameter, so that an
  // overlap is looked for among the 27 cells around a start alone.
  std::vector<Eigen::Vector3d> starts;
  std::unordered_map<long long, std::vector<int>> cells;
  auto cellOf = [&](const Eigen::Vector3d& p, int dx, int dy, int dz) {
    const auto c = [&](double v, int d) {
      return static_cast<long long>(std::floor(v / (2.0 * r))) + d + (1LL << 20);
    };
    return (c(p(0), dx) << 42) ^ (c(p(1), dy) << 21) ^ c(p(2), dz);
  };
  for (int i = 0; i < 5.0 * 2.0 * M_PI; ++i) {
    const double z = radius * std::cos(i / 10.0), ring = radius * std::sin(i / 10.0);
    for (int j = 0; j < ring / spacing; ++j) {
      const double a = 2.0 * M_PI * j / (ring / spacing);
      const Eigen::Vector3d p(ring * std::cos(a), ring * std::sin(a), z);
      bool free = true;
      for (int d = 0; d < 27 && free; ++d) {
        const auto it = cells.find(cellOf(p, d % 3 - 1, d / 3 % 3 - 1, d / 9 - 1));
        if (it == cells.end()) continue;
        for (int q : it->second) free = free && (p - starts[q]).norm() >= 2.0 * r;
      }
      if (!free) continue;
      cells[cellOf(p, 0, 0, 0)].push_back(static_cast<int>(starts.size()));
      starts.push_back(p);
    }
  }
  for (size_t i = 0; i < starts.size(); ++i) {
    sc.objects.push_back(swarmObject(static_cast<int>(i), starts[i], -starts[i], r));
  }
  sc.name = "sphere-swap-rings-" + std::to_string(starts.size());
  sc.description = "generated: " + std::to_string(starts.size()) +
                   " objects on RVO2-3D's rings (examples/Sphere.cc: rings 0.1 rad apart on a "
                   "sphere of radius " +
                   formatNumber(radius) + ", spacing " + formatNumber(spacing) +
                   "; an object that would overlap an earlier one left out), each sent to the "
                   "point opposite";
  return sc;
}

}  // namespace findpath

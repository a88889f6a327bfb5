// Safety by construction under an acceleration limit (braking.hpp): the spheroids' separation
// against brute force, braking never closing a pair, and, on random crowds in random brakeable
// states, the limits held, no object saturated and every object's share of dL/dt <= 0, with L
// written here from its definition and differentiated by finite differences.
#include <catch2/catch.hpp>
#include <random>

#include "control_support.hpp"
#include "findpath/core/braking.hpp"
#include "findpath/core/liapunov.hpp"
#include "findpath/core/limits.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

Eigen::Vector3d randomVector(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> noise(0.0, 1.0);
  return scale * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
}

// max_m f(m) by brute force: the best of many directions, then a few rounds of shrinking
// random perturbations around it.
double bruteSeparation(const Eigen::Vector3d& d, const Eigen::Vector3d& wi,
                       const Eigen::Vector3d& wj, std::mt19937_64& rng) {
  auto f = [&](const Eigen::Vector3d& m) {
    return m.dot(d) - supportValue(-m, wi) - supportValue(m, wj);
  };
  Eigen::Vector3d best = d.normalized();
  double value = f(best);
  const int k = 4000;
  for (int s = 0; s < k; ++s) {  // a Fibonacci sphere
    const double z = 1.0 - (2.0 * s + 1.0) / k, rad = std::sqrt(1.0 - z * z);
    const double phi = s * 2.399963229728653;
    const Eigen::Vector3d m(rad * std::cos(phi), rad * std::sin(phi), z);
    if (const double v = f(m); v > value) value = v, best = m;
  }
  for (double step = 0.05; step > 1e-9; step *= 0.7) {
    for (int t = 0; t < 40; ++t) {
      const Eigen::Vector3d m = (best + randomVector(rng, step)).normalized();
      if (const double v = f(m); v > value) value = v, best = m;
    }
  }
  return value;
}

// psi of braking.hpp's barrier in h (range rho), written again here.
double psiOf(double h, double rho) {
  if (h >= rho) return 0.0;
  const double t = 1.0 - h / rho;
  return t * t * t / h;
}

// braking.hpp's L from its definition, every pair by brute force: sum_i A_i + K_i +
// sum_{j != i} beta_ij psi(h_ij) + sum_k alpha_ik psi(h_ik).
double brakingL(const Model& m, const Points& x, const Points& r) {
  const int n = m.objectCount();
  const double rho = m.local() ? m.interactionRange() : std::numeric_limits<double>::infinity();
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d xi = x.row(i).transpose();
    const Eigen::Vector3d wi = brakingVector(r.row(i).transpose(), m.brakingRate()(i));
    total += attractionTerm((xi - m.targetCenter().row(i).transpose()).squaredNorm(),
                            m.attractionKnee()(i));
    total += kineticTerm(r.row(i).squaredNorm(), m.maxSpeed()(i), m.speedBarrier()(i));
    for (int j = 0; j < n; ++j) {
      if (j == i || !(m.beta(i, j) > 0.0)) continue;
      const Eigen::Vector3d wj = brakingVector(r.row(j).transpose(), m.brakingRate()(j));
      const double h =
          separation(xi - x.row(j).transpose(), wi, wj).value - m.movingAvoidRadius(i, j);
      const double reach = std::isfinite(rho) ? rho : m.movingAvoidRadius(i, j);
      total += m.beta(i, j) * psiOf(h, reach);
    }
    for (int k = 0; k < m.fixedCount(); ++k) {
      if (!(m.alpha(i, k) > 0.0)) continue;
      const double h =
          separation(xi - m.fixedCenter().row(k).transpose(), wi, Eigen::Vector3d::Zero()).value -
          m.fixedAvoidRadius(i, k);
      const double reach = std::isfinite(rho) ? rho : m.fixedAvoidRadius(i, k);
      total += m.alpha(i, k) * psiOf(h, reach);
    }
  }
  return total;
}

// Object i's share of dL/dt under control ui, the others held: d/de L(x_i + e r_i, r_i + e u_i)
// by central differences.
double shareOf(const Model& m, const Points& x, const Points& r, int i, const Eigen::Vector3d& ui,
               double eps) {
  Points xp = x, xm = x, rp = r, rm = r;
  xp.row(i) += eps * r.row(i);
  xm.row(i) -= eps * r.row(i);
  rp.row(i) += eps * ui.transpose();
  rm.row(i) -= eps * ui.transpose();
  return (brakingL(m, xp, rp) - brakingL(m, xm, rm)) / (2.0 * eps);
}

// Crowds with neighbours on every side: a tight lattice of 27 (the others' targets avoided too),
// point and solid, local and global, per-object limits, gyroscopic steering.
std::vector<Scenario> crowds() {
  std::vector<Scenario> out;
  for (AvoidanceKind av : {AvoidanceKind::Point, AvoidanceKind::Solid}) {
    Scenario sc = latticeScenario(27, 0, 3, 5.0);
    sc.avoidance = av;
    sc.maxSpeed = 3.0;
    sc.maxAcceleration = 2.0;
    sc.interactionRange = 1.5;
    out.push_back(sc);
    sc.interactionRange = 0.0;
    sc.objects[4].maxSpeed = 5.0;
    sc.objects[7].maxAcceleration = 0.5;
    sc.gyroscopic = 2.0;
    out.push_back(sc);
  }
  return out;
}

// A random brakeable state near the start: positions perturbed, speeds up to the top speed in
// random directions (many near it), every pair's braking paths apart.
State brakeableState(const Model& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> share(0.0, 1.0);
  for (;;) {
    State s = m.initialState();
    for (int i = 0; i < s.position.rows(); ++i) {
      s.position.row(i) += randomVector(rng, 0.3).transpose();
      const double f = share(rng);
      s.velocity.row(i) =
          (m.maxSpeed()(i) * (f < 0.4 ? 0.99 - 0.1 * f : f) * randomVector(rng, 1.0).normalized())
              .transpose();
    }
    if (findDomainViolation(m, s.position).object < 0 &&
        findBrakingViolation(m, s.position, s.velocity).object < 0)
      return s;
  }
}

}  // namespace

TEST_CASE("braking: the spheroids' separation is their brute-force maximum, with its gradients",
          "[braking]") {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d d = randomVector(rng, 3.0);
    const Eigen::Vector3d wi = k % 5 == 0 ? Eigen::Vector3d::Zero() : randomVector(rng, 1.0);
    const Eigen::Vector3d wj = k % 7 == 0 ? Eigen::Vector3d::Zero() : randomVector(rng, 1.0);
    const Separation s = separation(d, wi, wj);
    const double brute = bruteSeparation(d, wi, wj, rng);
    INFO("draw " << k << ": " << s.value << " against " << brute << " in " << s.iterations);
    // Newton's maximum is at least as high as any direction tried, and not above the best.
    CHECK(s.value >= brute - 1e-9);
    CHECK(s.value <= brute + 1e-6);
    if (!(s.value > 0.0)) continue;
    // Danskin: the maximum's gradient in d is m*, in the w's what braking.hpp says.
    const double eps = 1e-6;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = eps * Eigen::Vector3d::Unit(a);
      const double byD =
          (separation(d + e, wi, wj).value - separation(d - e, wi, wj).value) / (2 * eps);
      CHECK(byD == Approx(s.m(a)).margin(1e-6));
      if (wi.squaredNorm() > 0.0) {
        const double byWi =
            (separation(d, wi + e, wj).value - separation(d, wi - e, wj).value) / (2 * eps);
        CHECK(byWi == Approx(s.byWi(a)).margin(1e-6));
      }
      if (wj.squaredNorm() > 0.0) {
        const double byWj =
            (separation(d, wi, wj + e).value - separation(d, wi, wj - e).value) / (2 * eps);
        CHECK(byWj == Approx(s.byWj(a)).margin(1e-6));
      }
    }
  }
}

TEST_CASE("braking: an object that brakes never brings its braking path nearer anything",
          "[braking]") {
  // Object i brakes at lambda in [b, a] (here b = 1, a up to 2); j's state is held. Over a short
  // time h of exact braking, the separation may not fall, whatever j's braking vector.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> share(0.0, 1.0);
  int pairs = 0;
  for (int k = 0; k < 3000; ++k) {
    const double b = 1.0, lambda = 1.0 + share(rng);
    const Eigen::Vector3d ri = randomVector(rng, 1.5), wj = randomVector(rng, 0.8);
    const Eigen::Vector3d d = randomVector(rng, 2.0);
    const Separation before = separation(d, brakingVector(ri, b), wj);
    if (!(before.value > 0.0)) continue;
    ++pairs;
    const double h = 1e-3, speed = ri.norm();
    if (lambda * h >= speed) continue;
    // Exact braking along r_i: the speed falls by lambda h, the position moves by the mean speed.
    const Eigen::Vector3d dir = ri / speed;
    const Eigen::Vector3d riAfter = (speed - lambda * h) * dir;
    const Eigen::Vector3d dAfter = d + (speed * h - 0.5 * lambda * h * h) * dir;
    const Separation after = separation(dAfter, brakingVector(riAfter, b), wj);
    INFO("draw " << k << ": " << before.value << " -> " << after.value);
    CHECK(after.value >= before.value - 1e-12 * (1.0 + d.norm()));
  }
  CHECK(pairs > 1000);
}

TEST_CASE(
    "braking: in random brakeable crowds the control keeps the limits, no object saturates, and "
    "every object's share of dL/dt is <= 0, as is braking's",
    "[braking][property]") {
  std::mt19937_64 rng(29);
  int states = 0, projected = 0;
  for (const Scenario& sc : crowds()) {
    const Model m(sc);
    REQUIRE(m.braking());
    for (int k = 0; k < 6; ++k, ++states) {
      const State s = brakeableState(m, rng);
      Points u;
      const Evaluation e = test::evaluateOnce(m, s.position, s.velocity, u);
      INFO(sc.name << " " << toString(sc.avoidance) << " range " << sc.interactionRange << " state "
                   << k);
      REQUIRE(e.inDomain);
      CHECK(e.saturated == 0);
      projected += e.projected;
      CHECK(e.liapunov == Approx(brakingL(m, s.position, s.velocity)).epsilon(1e-9));
      double total = 0.0, scale = 0.0;
      for (int i = 0; i < m.objectCount(); ++i) {
        const double a = m.maxAcceleration()(i);
        CHECK(u.row(i).norm() <= a);
        const Eigen::Vector3d ui = u.row(i).transpose();
        const double eps = 1e-6;
        const double share = shareOf(m, s.position, s.velocity, i, ui, eps);
        total += share;
        scale += std::abs(share);
        CHECK(share <= 1e-5 * (1.0 + std::abs(share)));
        // Braking at b_i alone, the object's share is <= 0 (the proof of braking.hpp).
        const Eigen::Vector3d ri = s.velocity.row(i).transpose();
        if (std::isfinite(m.brakingRate()(i)) && ri.norm() > 0.0) {
          const double braking =
              shareOf(m, s.position, s.velocity, i, -m.brakingRate()(i) * ri.normalized(), eps);
          CHECK(braking <= 1e-5 * (1.0 + std::abs(braking)));
        }
      }
      // dL/dt is what the controller says it is.
      CHECK(total == Approx(-e.dissipation).margin(1e-5 * (1.0 + scale)));
    }
  }
  INFO(states << " states, " << projected << " object-states projected");
  // The filter acted: the desired control was not admissible somewhere.
  CHECK(projected > 0);
}

TEST_CASE("braking: a start from which two objects cannot brake clear is refused, naming both",
          "[braking]") {
  Scenario sc = latticeScenario(8, 0, 1, 4.0);
  sc.maxSpeed = 3.0;
  sc.maxAcceleration = 1.0;
  // A1 flies at A2 at 2.9: it would need 2.9^2 / (2 * 0.9) = 4.7 to stop, and the gap is 1.
  const Eigen::Vector3d toward = sc.objects[1].position - sc.objects[0].position;
  sc.objects[0].velocity = 2.9 * toward.normalized();
  try {
    const Model m(sc);
    FAIL("the start was accepted");
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(e.field() == "objects[0].velocity");
    CHECK(what.find("A1 cannot brake clear of object A2") != std::string::npos);
    CHECK(what.find("stops within 4.672") != std::string::npos);
  }
  // The same speed away from A2, or side by side, is a start that can brake.
  sc.objects[0].velocity = -2.9 * toward.normalized();
  CHECK_NOTHROW(Model(sc));
  // An acceleration limit without a top speed is refused: nothing bounds the braking distance.
  sc.maxSpeed = 0.0;
  sc.objects[0].velocity.setZero();
  CHECK_THROWS_AS(Model(sc), ScenarioError);
}

TEST_CASE("braking: a flock in formation, every neighbour 0.2 apart at speed 1.9, can brake",
          "[braking]") {
  // RVO2-3D's rings, every vehicle already flying at 1.9 toward the point opposite: neighbours
  // 3.2 apart (gaps of 0.2 between radii of 1.5) moving almost in parallel. The whole stopping
  // distance (1.0) counted against every neighbour would refuse it.
  Scenario sc = loadScenario(test::scenarioPath("sphere-swap-limited"));
  for (ObjectSpec& o : sc.objects) o.velocity = 1.9 * (o.target.center - o.position).normalized();
  const Model m(sc);
  CHECK(findBrakingViolation(m, m.initialState().position, m.initialState().velocity).object < 0);
}

TEST_CASE("braking: a top speed that is never approached changes no bit of the run", "[braking]") {
  // Example 1's top speed is 27.85: limits of 1e6 and 1e12 are far above it, where the speed
  // barrier is exactly |r|^2 / 2 (it used to add eta / (V^2 - s) - eta / V^2: rounding).
  const Scenario plain = loadScenario(test::scenarioPath("example1"));
  const Model free(plain);
  const Trajectory reference = runRk4(free);
  REQUIRE(reference.failure.empty());
  for (double top : {1e6, 1e12}) {
    Scenario sc = plain;
    sc.maxSpeed = top;
    const Model m(sc);
    const Trajectory tr = runRk4(m);
    INFO("max_speed " << top);
    REQUIRE(tr.failure.empty());
    REQUIRE(tr.samples() == reference.samples());
    bool same = true;
    for (int s = 0; s < tr.samples(); ++s)
      same = same && tr.position(s) == reference.position(s) &&
             tr.velocity(s) == reference.velocity(s) && tr.control(s) == reference.control(s);
    CHECK(same);
  }
}

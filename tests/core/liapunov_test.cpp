// L of eq. (3) and the controllers of eq. (4)-(6): against the sympy vectors, against Eigen's
// automatic differentiation, and the certificate dL/dt = -sum r^T K r.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <random>
#include <unsupported/Eigen/AutoDiff>

#include "autodiff_support.hpp"
#include "control_support.hpp"
#include "findpath/core/controller.hpp"
#include "findpath/core/liapunov.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/mesh_file.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;
using test::autodiff;
using test::AutoGradient;
using test::relativeError;

namespace {

Points fromJson(const nlohmann::json& rows) {
  Points p(rows.size(), 3);
  for (size_t i = 0; i < rows.size(); ++i) {
    for (int a = 0; a < 3; ++a) p(i, a) = rows[i][a].get<double>();
  }
  return p;
}

// Scenarios that reach every branch of the controller: point and solid, uniform parameters and
// per-pair overrides (including 0, which switches a pair off), few objects (scalar loop) and
// enough for the 8-wide loop.
// Random states checked per scenario against automatic differentiation. Under the sanitizers
// (CI's second pass, built -O1) AutoDiffScalar costs some forty times what it does here: one
// state per scenario there still runs every scenario's code for memory errors, and the plain
// build checks them all.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
int statesPer(int states) {
  return kSanitized ? 1 : states;
}

std::vector<Scenario> variedScenarios() {
  std::vector<Scenario> out;
  for (AvoidanceKind av : {AvoidanceKind::Point, AvoidanceKind::Solid}) {
    Scenario big = latticeScenario(27, 11, 3);
    big.avoidance = av;
    out.push_back(big);
    Scenario overridden = big;
    overridden.pairs = {{PairOverride::Parameter::Alpha, "A3", "O2", 0.0},
                        {PairOverride::Parameter::Alpha, "A3", "T9", 7.5},
                        {PairOverride::Parameter::Beta, "A3", "A12", 0.0},
                        {PairOverride::Parameter::Beta, "A20", "A3", 4.0},
                        {PairOverride::Parameter::Beta, "A5", "A6", 0.25}};
    out.push_back(overridden);
    Scenario small = latticeScenario(3, 1, 9);
    small.avoidance = av;
    out.push_back(small);
    // A mesh obstacle: its cover spheres carry weighted alphas (the Weighted path, and with an
    // override the per-pair one).
    Scenario mesh = latticeScenario(12, 0, 4);
    mesh.avoidance = av;
    ObstacleSpec pillar;
    pillar.name = "P1";
    pillar.meshFile = "pillar.obj";
    pillar.coverRadius = 0.8;
    pillar.mesh = loadMesh(test::sourceDir() / "assets" / "meshes" / "pillar.obj")
                      .transformed({10, 5, -5}, {0, 0, 0}, {1.2, 1.2, 30});  // between the targets
    mesh.obstacles.push_back(pillar);
    out.push_back(mesh);
    mesh.pairs = {{PairOverride::Parameter::Alpha, "A2", "P1", 5.0}};
    out.push_back(mesh);
  }
  return out;
}

// A random state near the model's start that stays inside D(L).
State perturbed(const Model& m, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  State s = m.initialState();
  for (;;) {
    State t = s;
    for (int i = 0; i < t.position.rows(); ++i) {
      for (int a = 0; a < 3; ++a) {
        t.position(i, a) += 0.6 * noise(rng);
        t.velocity(i, a) = 2.0 * noise(rng);
      }
    }
    if (findDomainViolation(m, t.position).object < 0) return t;
  }
}

// For each scenario, at `perScenario` perturbed states: the controller's -dL/dx equals minus
// autodiff's gradient of L, dL/dr is r, and the value of L the controller reports is autodiff's.
// Returns how many states were checked.
int checkAgainstAutodiff(const std::vector<Scenario>& scenarios, unsigned seed, int perScenario) {
  std::mt19937_64 rng(seed);
  int states = 0;
  for (const Scenario& sc : scenarios) {
    const Model m(sc);
    for (int k = 0; k < perScenario; ++k, ++states) {
      const State s = perturbed(m, rng);
      const AutoGradient ad = autodiff(m, s.position, s.velocity);
      Points u;
      const Points g = test::minusGradient(sc, s.position);
      INFO(sc.name << " " << toString(sc.avoidance) << " range " << sc.interactionRange << " pairs "
                   << sc.pairs.size() << " targets avoided " << sc.targetsAvoided);
      CHECK(relativeError(g, (-ad.dx).eval()) < 1e-9);
      // The velocity part of L is |r|^2 / 2: its gradient is r itself.
      CHECK(relativeError(ad.dr, s.velocity) < 1e-15);
      const Evaluation e = test::evaluateOnce(m, s.position, s.velocity, u);
      CHECK(e.liapunov == Approx(ad.value).epsilon(1e-10));
    }
  }
  return states;
}

// dL/dt along system (2) at state s under the controls u (from autodiff's dL/dx and dL/dr), and
// the certificate -sum r^T K r it must equal under the gradient controller.
std::pair<double, double> rateAndCertificate(const Model& m, const AutoGradient& ad, const State& s,
                                             const Points& u) {
  const double dldt =
      (ad.dx.array() * s.velocity.array()).sum() + (ad.dr.array() * u.array()).sum();
  return {dldt, -(m.convergence().array() * s.velocity.array().square()).sum()};
}

// The same at a random state of m, under m's own controller.
std::pair<double, double> rateAtRandomState(const Model& m, std::mt19937_64& rng) {
  const State s = perturbed(m, rng);
  const AutoGradient ad = autodiff(m, s.position, s.velocity);
  Points u;
  test::evaluateOnce(m, s.position, s.velocity, u);
  return rateAndCertificate(m, ad, s, u);
}

}  // namespace

TEST_CASE("L and -dL/dx match the sympy vectors", "[liapunov][vectors]") {
  const nlohmann::json vectors = test::liapunovVectors();
  REQUIRE(vectors["cases"].size() == 12);
  int index = 0;
  for (const nlohmann::json& c : vectors["cases"]) {
    INFO("case " << index++ << ", avoidance " << c["avoidance"].get<std::string>());
    const Scenario sc = parseScenario(test::vectorCaseScenario(c, "gradient"), "vector");
    const Model m(sc);
    const State& s = m.initialState();
    CHECK(liapunov(m, s.position, s.velocity) == Approx(c["L"].get<double>()).epsilon(1e-12));
    const Points g = test::minusGradient(sc, s.position);
    CHECK(relativeError(g, fromJson(c["minus_grad_L"])) < 1e-12);
  }
}

TEST_CASE("The paper controller matches eq. (4)-(6) as printed in the vectors",
          "[liapunov][vectors]") {
  // Held by name: a range-for over test::liapunovVectors()["cases"] would read a destroyed
  // temporary (AddressSanitizer found it).
  const nlohmann::json vectors = test::liapunovVectors();
  for (const nlohmann::json& c : vectors["cases"]) {
    const Model m(parseScenario(test::vectorCaseScenario(c, "paper"), "vector"));
    Points u;
    test::evaluateOnce(m, m.initialState().position, m.initialState().velocity, u);
    // The vectors leave out the damping term -K r.
    const Points undamped =
        (u.array() + m.convergence().array() * m.initialState().velocity.array()).matrix();
    CHECK(relativeError(undamped, fromJson(c["paper_u_without_damping"])) < 1e-12);
  }
}

TEST_CASE("The gradient controller equals minus the autodiff gradient of L",
          "[liapunov][autodiff]") {
  CHECK(checkAgainstAutodiff(variedScenarios(), 42, statesPer(8)) == 10 * statesPer(8));
}

TEST_CASE("Along the gradient controller dL/dt = -sum r^T K r exactly, not along the paper's",
          "[liapunov][certificate]") {
  std::mt19937_64 rng(7);
  for (const Scenario& base : variedScenarios()) {
    for (ControllerKind kind : {ControllerKind::Gradient, ControllerKind::Paper}) {
      Scenario sc = base;
      sc.controller = kind;
      const auto [dldt, certificate] = rateAtRandomState(Model(sc), rng);
      if (kind == ControllerKind::Gradient) {
        CHECK(dldt == Approx(certificate).epsilon(1e-9));
      } else {
        CHECK(std::abs(dldt - certificate) > 1e-6 * std::abs(certificate));
      }
    }
  }
}

TEST_CASE("The paper controller differs from the gradient by twice its last sum",
          "[liapunov][paper]") {
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  sc.controller = ControllerKind::Paper;
  const Model paper(sc);
  sc.controller = ControllerKind::Gradient;
  const Model gradient(sc);
  const State& s = gradient.initialState();
  Points up, ug;
  test::evaluateOnce(paper, s.position, s.velocity, up);
  test::evaluateOnce(gradient, s.position, s.velocity, ug);
  // The printed sum is + beta_ji G_j / V_ji^2 (x_j - x_i); the derivative of eq. (3) gives
  // + beta_ji G_j / V_ji^2 (x_i - x_j). So gradient - paper = 2 sum_j beta_ji G_j / V_ji^2 (x_i -
  // x_j).
  const int n = gradient.objectCount();
  Points expected = Points::Zero(n, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const double r = gradient.movingAvoidRadius(j, i);
      const double v = 0.5 * ((s.position.row(j) - s.position.row(i)).squaredNorm() - r * r);
      const double gj = 0.5 * (s.position.row(j) - gradient.targetCenter().row(j)).squaredNorm();
      expected.row(i) +=
          2.0 * gradient.beta(j, i) * gj / (v * v) * (s.position.row(i) - s.position.row(j));
    }
  }
  const Points diff = ug - up;
  CHECK(relativeError(diff, expected) < 1e-12);
  // How much: at Example 1's start the difference is several percent of the control itself.
  const double share = diff.rowwise().norm().maxCoeff() / ug.rowwise().norm().maxCoeff();
  INFO("largest |u_gradient - u_paper| / largest |u_gradient| = " << share);
  CHECK(share > 0.01);
}

TEST_CASE("L vanishes at the equilibrium x_e and is positive elsewhere in D(L)", "[liapunov]") {
  for (const char* name : {"example1", "example2"}) {
    const Model m(loadScenario(test::scenarioPath(name)));
    const Points atTargets = m.targetCenter();
    REQUIRE(findDomainViolation(m, atTargets).object < 0);
    CHECK(liapunov(m, atTargets, Points::Zero(m.objectCount(), 3)) == 0.0);
    std::mt19937_64 rng(11);
    for (int k = 0; k < 50; ++k) {
      const State s = perturbed(m, rng);
      CHECK(liapunov(m, s.position, s.velocity) > 0.0);
    }
    // A velocity alone, at the targets, is not the equilibrium either.
    Points v = Points::Zero(m.objectCount(), 3);
    v(0, 2) = 1e-3;
    CHECK(liapunov(m, atTargets, v) > 0.0);
  }
}

namespace {

// Scenarios of the local L: ranges that leave some pairs in reach and others out (the lattice
// spacing is 10), both avoidance modes, overrides, targets not avoided, a mesh's weights.
std::vector<Scenario> localScenarios() {
  std::vector<Scenario> out;
  for (const Scenario& base : variedScenarios()) {
    for (double range : {3.0, 9.0}) {
      Scenario sc = base;
      sc.interactionRange = range;
      out.push_back(sc);
    }
  }
  Scenario free = latticeScenario(27, 11, 3);
  free.targetsAvoided = false;
  free.interactionRange = 6.0;
  out.push_back(free);
  free.pairs = {{PairOverride::Parameter::Alpha, "A3", "T9", 7.5}};
  out.push_back(free);
  return out;
}

}  // namespace

TEST_CASE("The local controller equals minus the autodiff gradient of the local L",
          "[liapunov][local][autodiff]") {
  const std::vector<Scenario> scenarios = localScenarios();
  CHECK(checkAgainstAutodiff(scenarios, 11, statesPer(4)) == statesPer(4) * 22);
  for (const Scenario& sc : scenarios) {
    // Some pairs in reach, not all (except where nothing is avoided).
    if (sc.beta > 0.0 && sc.objects.size() > 3 && sc.interactionRange > 5.0) {
      const Model m(sc);
      Points u;
      // Counted by the call: who is in reach.
      const long long terms =
          test::evaluateOnce(m, m.initialState().position, m.initialState().velocity, u).pairTerms;
      CHECK(terms > 0);
      const long long all = static_cast<long long>(sc.objects.size()) *
                            (static_cast<long long>(sc.objects.size()) - 1 + m.fixedCount() - 1);
      CHECK(terms < all);
    }
  }
}

TEST_CASE("Along the local gradient controller dL/dt = -sum r^T K r exactly",
          "[liapunov][local][certificate]") {
  std::mt19937_64 rng(5);
  for (const Scenario& sc : localScenarios()) {
    const auto [dldt, certificate] = rateAtRandomState(Model(sc), rng);
    CHECK(dldt == Approx(certificate).epsilon(1e-9));
  }
}

TEST_CASE("The global controller with targets not avoided is the gradient of that L",
          "[liapunov][autodiff]") {
  std::mt19937_64 rng(3);
  Scenario sc = latticeScenario(27, 11, 3);
  sc.targetsAvoided = false;
  const Model m(sc);
  CHECK(m.alpha(0, 5) == 0.0);   // another object's target
  CHECK(m.alpha(0, 30) == 2.0);  // an obstacle
  CHECK(m.globalPairTerms() == 27LL * 26 + 27LL * 11);
  const State s = perturbed(m, rng);
  const AutoGradient ad = autodiff(m, s.position, s.velocity);
  Points u;
  CHECK(test::evaluateOnce(m, s.position, s.velocity, u).pairTerms == m.globalPairTerms());
  const Points g = test::minusGradient(sc, s.position);
  CHECK(relativeError(g, (-ad.dx).eval()) < 1e-9);
}

TEST_CASE("As its range grows the local L tends to eq. (3): Example 1 ends where it ends",
          "[liapunov][local]") {
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  const Trajectory global = runRk4(Model(sc));
  sc.interactionRange = 1e7;
  const Trajectory local = runRk4(Model(sc));
  REQUIRE(global.failure.empty());
  REQUIRE(local.failure.empty());
  const double gap = (global.position(global.samples() - 1) - local.position(local.samples() - 1))
                         .cwiseAbs()
                         .maxCoeff();
  INFO("largest difference of the final positions " << gap);
  CHECK(gap < 1e-6);
  CHECK(gap > 0.0);  // a different function, not the same code path
}

// Gyroscopic steering (controller.hpp): its part of u is omega_i x r_i, so it does no work.
TEST_CASE("Gyroscopic steering does no work: dL/dt and -dL/dx are unchanged, and u is not",
          "[liapunov][gyroscopic]") {
  std::mt19937_64 rng(11);
  int turned = 0;
  for (Scenario sc : variedScenarios()) {
    sc.gyroscopic = 2.0;
    const Model m(sc);
    const State s = perturbed(m, rng);
    const AutoGradient ad = autodiff(m, s.position, s.velocity);
    const Points g = test::minusGradient(sc, s.position);
    INFO(sc.name << " " << toString(sc.avoidance));
    CHECK(relativeError(g, (-ad.dx).eval()) < 1e-9);  // not a gradient: not in L
    Data d(m, nullptr);
    Points u, gyro;
    d.evaluate(s.position, s.velocity, u);
    gyroscopicSteering(m, *d.neighbours(), nullptr, s.position, s.velocity, gyro);
    // u = -dL/dx - K r + gyro, and each object's gyro is perpendicular to its velocity.
    CHECK(relativeError(
              u - gyro,
              (g.array() - m.convergence().array() * s.velocity.array()).matrix().eval()) < 1e-12);
    for (int i = 0; i < m.objectCount(); ++i) {
      const double scale = gyro.row(i).norm() * s.velocity.row(i).norm();
      CHECK(std::abs(gyro.row(i).dot(s.velocity.row(i))) <= 1e-12 * scale);
      if (gyro.row(i).norm() > 0.0) ++turned;
    }
    const auto [dldt, certificate] = rateAndCertificate(m, ad, s, u);
    CHECK(dldt == Approx(certificate).epsilon(1e-9));
  }
  CHECK(turned > 0);  // some object had a neighbour near enough to be turned
}

TEST_CASE(
    "A head-on pair that stalls without gyroscopic steering arrives with it, "
    "certificate kept",
    "[liapunov][gyroscopic]") {
  Scenario sc = loadScenario(test::scenarioPath("head-on"));
  const Model plain(sc);
  const Report without = analyse(plain, runRk4(plain));
  sc.gyroscopic = 1.0;
  const Model turned(sc);
  const Report with = analyse(turned, runRk4(turned));
  CHECK_FALSE(without.allArrived);
  for (const ObjectResult& o : without.objects) CHECK(o.stalled.has_value());
  CHECK(with.allArrived);
  CHECK_FALSE(with.overlap());
  CHECK(with.liapunov.monotone);
  // The residual of dL/dt = -sum r^T K r along the run: the integrator's error, no larger
  // than without the gyroscopic part.
  CHECK(with.liapunov.certificateResidual <= without.liapunov.certificateResidual);
}

// The limits' construction (limits.hpp): against the automatic derivative of its L, the limits
// held at every state, and along runs of both integrators.
#include <catch2/catch.hpp>
#include <random>

#include "autodiff_support.hpp"
#include "control_support.hpp"
#include "findpath/core/limits.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;
using test::autodiff;
using test::AutoGradient;

namespace {

// Scenes under a top speed alone (an acceleration limit is braking.hpp's, braking_test.cpp):
// point and solid, global and local L, per-pair overrides, an object without a top speed of
// its own among limited ones, gyroscopic steering.
std::vector<Scenario> limitedScenarios() {
  std::vector<Scenario> out;
  for (AvoidanceKind av : {AvoidanceKind::Point, AvoidanceKind::Solid}) {
    Scenario sc = latticeScenario(27, 11, 3);
    sc.avoidance = av;
    sc.maxSpeed = 3.0;
    out.push_back(sc);
    sc.interactionRange = 6.0;
    sc.pairs = {{PairOverride::Parameter::Beta, "A3", "A12", 0.0},
                {PairOverride::Parameter::Alpha, "A5", "O2", 9.0}};
    sc.objects[4].maxSpeed = 5.0;
    out.push_back(sc);
  }
  Scenario speed = latticeScenario(12, 4, 5);
  speed.maxSpeed = 2.5;
  speed.gyroscopic = 2.0;
  speed.interactionRange = 8.0;
  out.push_back(speed);
  return out;
}

// A state near the start, inside D(L): positions perturbed, each object at a random speed below
// its top speed (some near it), its direction random.
State nearLimits(const Model& m, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> share(0.0, 1.0);
  for (;;) {
    State s = m.initialState();
    for (int i = 0; i < s.position.rows(); ++i) {
      Eigen::Vector3d d(noise(rng), noise(rng), noise(rng));
      for (int a = 0; a < 3; ++a) s.position(i, a) += 0.6 * noise(rng);
      const double top = std::isfinite(m.maxSpeed()(i)) ? m.maxSpeed()(i) : 4.0;
      const double f = share(rng);
      s.velocity.row(i) = (top * (f < 0.3 ? 0.999 - 0.05 * f : f) * d.normalized()).transpose();
    }
    if (findDomainViolation(m, s.position).object < 0) return s;
  }
}

}  // namespace

TEST_CASE(
    "Under a top speed, L is the automatic derivative's and dL/dt is what the controller says",
    "[limits][autodiff]") {
  std::mt19937_64 rng(23);
  int states = 0, aboveKnee = 0;
  for (const Scenario& sc : limitedScenarios()) {
    const Model m(sc);
    REQUIRE_FALSE(m.braking());
    for (int k = 0; k < 12; ++k, ++states) {
      const State s = nearLimits(m, rng);
      const AutoGradient ad = autodiff(m, s.position, s.velocity);
      Points u;
      const Evaluation e = test::evaluateOnce(m, s.position, s.velocity, u);
      INFO(sc.name << " " << toString(sc.avoidance) << " range " << sc.interactionRange << " state "
                   << k);
      CHECK(e.liapunov == Approx(ad.value).epsilon(1e-10));
      const double dldt =
          (ad.dx.array() * s.velocity.array()).sum() + (ad.dr.array() * u.array()).sum();
      const double scale = (ad.dx.array() * s.velocity.array()).abs().sum() +
                           (ad.dr.array() * u.array()).abs().sum();
      CHECK(std::abs(dldt + e.dissipation) <= 1e-9 * scale);
      CHECK(e.saturated == 0);
      for (int i = 0; i < m.objectCount(); ++i) {
        // The velocity barrier's gradient is c_i r_i: parallel to r_i, c_i >= 1, and exactly 1
        // below the knee.
        const double s2 = s.velocity.row(i).squaredNorm();
        const double c = ad.dr.row(i).dot(s.velocity.row(i)) / s2;
        CHECK((ad.dr.row(i) - c * s.velocity.row(i)).norm() <= 1e-9 * ad.dr.row(i).norm());
        CHECK(c >= 1.0);
        const double knee = kSpeedKnee * m.maxSpeed()(i);
        if (s2 < knee * knee) CHECK(c == 1.0);
        aboveKnee += s2 > knee * knee;
        // u is the gradient controller -q / c - K r, plus the gyroscopic part, which does no work.
        if (m.gyroscopic() == 0.0) {
          const Eigen::RowVector3d expected =
              -ad.dx.row(i) / c - m.convergence().row(i).cwiseProduct(s.velocity.row(i));
          CHECK((u.row(i) - expected).norm() <= 1e-9 * (expected.norm() + 1.0));
        }
      }
    }
  }
  INFO(states << " states, " << aboveKnee << " object-states above the knee");
  CHECK(aboveKnee > 0);
}

TEST_CASE("The nearest admissible control: within the ball, on the plane, or on their circle",
          "[limits]") {
  const Eigen::Vector3d p(2.0, 0.0, 0.0);
  // Admissible: untouched.
  const Admissible free = nearestAdmissible({0.3, 0.2, 0.0}, p, 1.0, 1.0);
  CHECK_FALSE(free.projected);
  CHECK(free.u.isApprox(Eigen::Vector3d(0.3, 0.2, 0.0)));
  // Outside the ball, inside the halfspace: the radial clip.
  const Admissible clip = nearestAdmissible({-3.0, 4.0, 0.0}, p, 0.0, 1.0);
  CHECK(clip.projected);
  CHECK_FALSE(clip.saturated);
  CHECK(clip.u.isApprox(Eigen::Vector3d(-0.6, 0.8, 0.0)));
  // Inside the ball, beyond the plane p . u = bound: onto the plane.
  const Admissible plane = nearestAdmissible({0.5, 0.5, 0.0}, p, -0.4, 2.0);
  CHECK(plane.u.isApprox(Eigen::Vector3d(-0.2, 0.5, 0.0)));
  // Beyond both: the circle where they meet.
  const Admissible circle = nearestAdmissible({0.0, 3.0, 0.0}, p, -1.2, 1.0);
  CHECK(circle.u.isApprox(Eigen::Vector3d(-0.6, 0.8, 0.0)));
  // The set is empty: the hardest push against p, and saturated.
  const Admissible hard = nearestAdmissible({0.0, 0.0, 0.0}, p, -3.0, 1.0);
  CHECK(hard.saturated);
  CHECK(hard.u.isApprox(Eigen::Vector3d(-1.0, 0.0, 0.0)));
  // p = 0 (at rest): only the ball binds.
  const Admissible rest = nearestAdmissible({0.0, 6.0, 8.0}, Eigen::Vector3d::Zero(), 0.0, 2.0);
  CHECK(rest.u.isApprox(Eigen::Vector3d(0.0, 1.2, 1.6)));
}

TEST_CASE("The nearest admissible control is never longer than the limit, not even by an ulp",
          "[limits]") {
  // A new user's report: sphere-swap-limited (limit 2) reported a worst acceleration of
  // 2.0000000000000004, so that tune's --require 'max_acceleration<=2' could never be met. The
  // clip (a / |u|) u rounds to either side of the ball; every branch is drawn here.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> share(0.0, 1.0);
  int projected = 0;
  Points rows(1, 3);
  for (int draw = 0; draw < 20000; ++draw) {
    const double a = std::vector<double>{2.0, 0.5, 1.0, 50.0, 0.1, 3.7}[draw % 6];
    const Eigen::Vector3d u(noise(rng), noise(rng), noise(rng));
    const Eigen::Vector3d p = draw % 7 == 0 ? Eigen::Vector3d::Zero()
                                            : Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    // A bound the ball can meet (>= -a |p|), as braking.hpp guarantees.
    const double bound = -a * p.norm() * share(rng);
    const Admissible ad = nearestAdmissible(10.0 * a * u, p, bound, a);
    projected += ad.projected;
    rows.row(0) = ad.u.transpose();  // as the trajectory holds it, and the report reads it
    INFO("draw " << draw << ", |u| - a = " << ad.u.norm() - a);
    REQUIRE_FALSE(ad.saturated);
    REQUIRE(ad.u.norm() <= a);
    REQUIRE(rows.rowwise().norm()(0) <= a);
    REQUIRE(p.dot(ad.u) <= bound + 1e-12 * (1.0 + std::abs(bound)));
  }
  CHECK(projected > 15000);
}

TEST_CASE(
    "Example 1 with max_speed 3 and max_acceleration 1 arrives, the limits held and L never "
    "rising",
    "[limits][example]") {
  // Table I's objects start at 6 to 7.3 units/s, above a top speed of 3, which a scenario may not
  // do: here they start in the same directions at 2.5.
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  for (ObjectSpec& o : sc.objects) o.velocity = 2.5 * o.velocity.normalized();
  sc.maxSpeed = 3.0;
  sc.maxAcceleration = 1.0;
  sc.duration = 200.0;
  // Solid: the braking clearance keeps the solids apart (point avoidance, the paper's, keeps the
  // centres out of the others' spheres, and lets these spheres overlap).
  sc.avoidance = AvoidanceKind::Solid;
  const Model m(sc);
  const Trajectory tr = runRk4(m);
  REQUIRE(tr.failure.empty());
  const Report rep = analyse(m, tr);
  CHECK(rep.allArrived);
  CHECK(rep.limits.held);
  CHECK(rep.liapunov.monotone);
  CHECK_FALSE(rep.overlap());
  for (int s = 0; s < tr.samples(); ++s) {
    CHECK(tr.velocity(s).rowwise().norm().maxCoeff() < 3.0);
    CHECK(tr.control(s).rowwise().norm().maxCoeff() <= 1.0);
  }
  CHECK(rep.limits.acceleration.value <= 1.0);
  // The limits bind: without them Example 1 moves faster and pushes harder.
  const Model free(loadScenario(test::scenarioPath("example1")));
  const Report unbounded = analyse(free, runRk4(free));
  double fastest = 0.0, hardest = 0.0;
  for (const ObjectResult& o : unbounded.objects) {
    fastest = std::max(fastest, o.maxSpeed);
    hardest = std::max(hardest, o.maxControl);
  }
  CHECK(fastest > 3.0);
  CHECK(hardest > 1.0);
}

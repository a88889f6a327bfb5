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

// Scenes that reach every branch: point and solid, global and local L, per-pair overrides, an
// object without limits of its own among limited ones, speed alone, acceleration alone.
std::vector<Scenario> limitedScenarios() {
  std::vector<Scenario> out;
  for (AvoidanceKind av : {AvoidanceKind::Point, AvoidanceKind::Solid}) {
    Scenario sc = latticeScenario(27, 11, 3);
    sc.avoidance = av;
    sc.maxSpeed = 3.0;
    sc.maxAcceleration = 2.0;
    out.push_back(sc);
    sc.interactionRange = 6.0;
    sc.pairs = {{PairOverride::Parameter::Beta, "A3", "A12", 0.0},
                {PairOverride::Parameter::Alpha, "A5", "O2", 9.0}};
    sc.objects[4].maxSpeed = 5.0;
    sc.objects[7].maxAcceleration = 0.5;
    out.push_back(sc);
  }
  Scenario speed = latticeScenario(12, 4, 5);
  speed.maxSpeed = 2.5;
  out.push_back(speed);
  Scenario push = latticeScenario(12, 4, 6);
  push.maxAcceleration = 1.5;
  push.gyroscopic = 2.0;
  push.interactionRange = 8.0;
  out.push_back(push);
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

TEST_CASE("Under limits, L is the automatic derivative's and dL/dt is what the controller says",
          "[limits][autodiff]") {
  std::mt19937_64 rng(23);
  int projected = 0, saturated = 0, states = 0;
  for (const Scenario& sc : limitedScenarios()) {
    const Model m(sc);
    for (int k = 0; k < 12; ++k, ++states) {
      const State s = nearLimits(m, rng);
      const AutoGradient ad = autodiff(m, s.position, s.velocity);
      Points u;
      const Evaluation e = test::evaluateOnce(m, s.position, s.velocity, u);
      INFO(sc.name << " " << toString(sc.avoidance) << " range " << sc.interactionRange << " state "
                   << k);
      CHECK(e.liapunov == Approx(ad.value).epsilon(1e-10));
      // dL/dt along system (2) under this u, from the derivative of L's definition.
      const double dldt =
          (ad.dx.array() * s.velocity.array()).sum() + (ad.dr.array() * u.array()).sum();
      const double scale = (ad.dx.array() * s.velocity.array()).abs().sum() +
                           (ad.dr.array() * u.array()).abs().sum();
      CHECK(std::abs(dldt + e.dissipation) <= 1e-9 * scale);
      projected += e.projected;
      saturated += e.saturated;
      for (int i = 0; i < m.objectCount(); ++i) {
        CHECK(u.row(i).norm() <= m.maxAcceleration()(i) * (1.0 + 1e-12));
        // The velocity barrier's gradient is c_i r_i: parallel to r_i, c_i >= 1.
        const double c = ad.dr.row(i).dot(s.velocity.row(i)) / s.velocity.row(i).squaredNorm();
        CHECK((ad.dr.row(i) - c * s.velocity.row(i)).norm() <= 1e-9 * ad.dr.row(i).norm());
        CHECK(c >= 1.0);
        // Each object's own share of dL/dt dissipates, except where it saturated.
        const double share = ad.dx.row(i).dot(s.velocity.row(i)) + ad.dr.row(i).dot(u.row(i));
        const bool saturatedHere =
            std::find(std::begin(e.saturatedObjects), std::end(e.saturatedObjects), i) !=
            std::end(e.saturatedObjects);
        if (!saturatedHere && e.saturated <= static_cast<int>(Evaluation::kSaturatedNamed)) {
          CHECK(share <= 1e-9 * (std::abs(ad.dx.row(i).dot(s.velocity.row(i))) + 1.0));
        }
        // Where the limit did not act, u is the gradient controller -q / c - w K r (plus the
        // gyroscopic part, which does no work), w the bounded attraction's weight.
        if (m.gyroscopic() == 0.0 && u.row(i).norm() < 0.999 * m.maxAcceleration()(i)) {
          const double knee = m.attractionKnee()(i);
          const double e2 = (s.position.row(i) - m.targetCenter().row(i)).squaredNorm();
          const double w = std::isfinite(knee) ? 1.0 / std::sqrt(1.0 + e2 / (knee * knee)) : 1.0;
          const Eigen::RowVector3d expected =
              -ad.dx.row(i) / c - w * m.convergence().row(i).cwiseProduct(s.velocity.row(i));
          CHECK((u.row(i) - expected).norm() <= 1e-9 * (expected.norm() + 1.0));
        }
      }
    }
  }
  INFO(states << " states, " << projected << " projected, " << saturated << " saturated");
  // Every branch was taken: the limit acted, and somewhere no control kept the certificate.
  CHECK(projected > 0);
  CHECK(saturated > 0);
}

TEST_CASE("The nearest admissible control: within the ball, on the plane, or on their circle",
          "[limits]") {
  const Eigen::Vector3d k(0.5, 0.5, 0.5), r(1.0, 0.0, 0.0);
  // Within the limit: untouched, its dissipation c r^T K r.
  const LimitedControl free = limitControl({0.3, 0.2, 0.0}, r, {0.8, 0.2, 0.0}, k, 2.0, 1.0);
  CHECK_FALSE(free.projected);
  CHECK(free.dissipation == Approx(2.0 * 0.5));
  // Downhill (q . r < 0): the radial clip keeps the certificate.
  const LimitedControl clip = limitControl({3.0, 4.0, 0.0}, r, {3.0, 4.0, 0.0}, k, 1.0, 1.0);
  CHECK(clip.projected);
  CHECK_FALSE(clip.saturated);
  CHECK(clip.u.isApprox(Eigen::Vector3d(0.6, 0.8, 0.0)));
  // Uphill: the plane n . u = beta, then the circle where it meets the sphere.
  const LimitedControl plane = limitControl({-1.0, 3.0, 0.0}, r, {-0.9, 0.0, 0.0}, k, 1.0, 2.0);
  CHECK(plane.u.norm() <= 2.0 * (1.0 + 1e-12));
  CHECK(plane.dissipation == Approx(kTheta * 0.5));
  // No control brakes hard enough: the hardest braking, a positive share of dL/dt.
  const LimitedControl hard = limitControl({-9.0, 0.0, 0.0}, r, {-9.0, 0.0, 0.0}, k, 1.0, 1.0);
  CHECK(hard.saturated);
  CHECK(hard.u.isApprox(Eigen::Vector3d(-1.0, 0.0, 0.0)));
  CHECK(hard.dissipation == Approx(-9.0 + 1.0));
  // At rest nothing of u enters dL/dt: the radial clip.
  const LimitedControl rest =
      limitControl({0.0, 6.0, 8.0}, Eigen::Vector3d::Zero(), {0.0, 6.0, 8.0}, k, 1.0, 2.0);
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
  int projected = 0, saturated = 0;
  Points rows(1, 3);
  for (int draw = 0; draw < 20000; ++draw) {
    const double a = std::vector<double>{2.0, 0.5, 1.0, 50.0, 0.1, 3.7}[draw % 6];
    const Eigen::Vector3d u(noise(rng), noise(rng), noise(rng)),
        q(noise(rng), noise(rng), noise(rng));
    const Eigen::Vector3d r = draw % 7 == 0 ? Eigen::Vector3d::Zero()
                                            : Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const LimitedControl lc =
        limitControl(10.0 * a * u, r, 10.0 * a * q, Eigen::Vector3d::Constant(share(rng)),
                     1.0 + 3.0 * share(rng), a);
    projected += lc.projected;
    saturated += lc.saturated;
    rows.row(0) = lc.u.transpose();  // as the trajectory holds it, and the report reads it
    INFO("draw " << draw << ", |u| - a = " << lc.u.norm() - a);
    REQUIRE(lc.u.norm() <= a);
    REQUIRE(rows.rowwise().norm()(0) <= a);
  }
  CHECK(projected > 15000);
  CHECK(saturated > 0);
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

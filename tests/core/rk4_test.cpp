// RK4 as an integrator (its order on a known solution) and on the paper's examples.
#include <catch2/catch.hpp>
#include <cmath>

#include "findpath/core/liapunov.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/scenario_json.hpp"
#include "oscillator.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

// The oscillator of oscillator.hpp, over 10.0 s.
Scenario oscillator(double step) {
  return test::oscillator(step, 10.0);
}

}  // namespace

TEST_CASE("RK4's error falls about 16x per halving of the step", "[rk4][order]") {
  std::vector<double> errors;
  for (double h : {0.2, 0.1, 0.05, 0.025}) {
    const Scenario sc = oscillator(h);
    const Trajectory tr = runRk4(Model(sc));
    REQUIRE(tr.failure.empty());
    REQUIRE(tr.time.back() == 10.0);
    errors.push_back(test::endError(sc, tr));
  }
  test::checkHalvingRatios(errors, 14.0, 18.0);
}

TEST_CASE("A step that does not divide the duration ends exactly on it", "[rk4]") {
  Scenario sc = oscillator(0.3);
  const Model m(sc);
  CHECK(stepCount(m) == 34);
  const Trajectory tr = runRk4(m, {5});
  CHECK(tr.time.back() == 10.0);
  // Steps 0, 5, ..., 30, and the last (34).
  CHECK(tr.samples() == 8);
  sc.step = 0.01;
  CHECK(stepCount(Model(sc)) == 1000);
}

TEST_CASE("Examples 1 and 2 end inside their targets, and L never rises", "[rk4][examples]") {
  for (const char* name : {"example1", "example2"}) {
    for (AvoidanceKind av : {AvoidanceKind::Point, AvoidanceKind::Solid}) {
      Scenario sc = loadScenario(test::scenarioPath(name));
      sc.avoidance = av;
      const Model m(sc);
      const Trajectory tr = runRk4(m);
      INFO(name << ", " << toString(av) << " avoidance");
      REQUIRE(tr.failure.empty());
      REQUIRE(tr.samples() == 4001);
      const Report rep = analyse(m, tr);
      for (const ObjectResult& o : rep.objects) {
        INFO(o.name);
        CHECK(o.finalDistanceToTarget < m.targetRadius()(0));
        CHECK(o.timeToTarget.has_value());
      }
      // Strictly: every step's L is at most the previous one's.
      CHECK(rep.liapunov.maxIncrease == 0.0);
      CHECK(rep.liapunov.monotone);
      CHECK(rep.allArrived);
      CHECK(rep.liapunov.final < 1e-4 * rep.liapunov.initial);
      // Nothing collided in the sense the avoidance mode protects.
      CHECK((av == AvoidanceKind::Point ? rep.pointClearance : rep.solidClearance).value > 0.0);
    }
  }
}

TEST_CASE("The same scenario gives the same bits", "[rk4][determinism]") {
  const Model m(loadScenario(test::scenarioPath("example2")));
  ThreadPool two(2);
  const Trajectory a = runRk4(m, {1}), b = runRk4(m, {1, &two});
  REQUIRE(a.samples() == b.samples());
  for (int s = 0; s < a.samples(); s += 97) {
    CHECK((a.position(s).array() == b.position(s).array()).all());
    CHECK((a.control(s).array() == b.control(s).array()).all());
  }
  CHECK((a.velocity(a.samples() - 1).array() == b.velocity(b.samples() - 1).array()).all());
}

TEST_CASE("A step far too large for the scene stops with a diagnostic", "[rk4][failure]") {
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  sc.step = 2.0;
  const Trajectory tr = runRk4(Model(sc));
  CHECK_FALSE(tr.failure.empty());
  CHECK_THAT(tr.failure, Catch::Contains("smaller step"));
  CHECK_THAT(tr.failure, Catch::StartsWith("at t = "));
  // The diverged run names the object that ran away.
  CHECK_THAT(tr.failure, Catch::Matches(".*the fastest object, A[123], moved at .*"));
  CHECK(tr.time.back() < 40.0);
}

TEST_CASE("A step that jumps into an obstacle names the time, the object and the obstacle",
          "[rk4][failure]") {
  const Scenario sc = parseScenario(R"({"name": "jump", "duration": 2, "step": 0.1,
    "alpha": 1, "beta": 1,
    "objects": [{"name": "A1", "position": [0, 0, 0], "velocity": [40, 0, 0], "radius": 1,
                 "target": {"center": [30, 0.5, 0], "radius": 2}, "convergence": 1}],
    "obstacles": [{"name": "rock", "center": [10, 0, 0], "radius": 2}]})",
                                    "jump.json");
  const Trajectory tr = runRk4(Model(sc));
  CHECK(tr.failure ==
        "at t = 0.3 s A1 entered the avoided sphere of obstacle rock (the state left D(L)); try a "
        "smaller step than 0.1 s");
  // What was computed before is kept: t = 0, 0.1 and 0.2.
  CHECK(tr.samples() == 3);
  CHECK(tr.time.back() == Approx(0.2));
}

TEST_CASE("A failure names a top speed only where the object has one", "[rk4][errors]") {
  // A new user's report: with no limits set, a speed that overflowed to inf was "not below its
  // max_speed inf". Without limits it is a divergence; with a top speed, that limit.
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  const Model free(sc);
  const Points& x = free.initialState().position;
  Points v = free.initialState().velocity;
  v.row(1) = Eigen::RowVector3d(1e200, 1e200, 0.0);  // finite, its norm is not
  const std::string diverged = describeFailure(free, x, v, 1.5);
  INFO(diverged);
  CHECK(diverged.find("max_speed") == std::string::npos);
  CHECK(diverged.find("diverged") != std::string::npos);
  sc.maxSpeed = 30.0;
  const Model limited(sc);
  const std::string fast = describeFailure(limited, x, v, 1.5);
  INFO(fast);
  CHECK(fast.find("the speed of A2 reached inf, not below its max_speed 30") != std::string::npos);
}

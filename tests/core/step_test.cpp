// Stepping a Data from one's own loop (step.hpp): the bits of the run the commands make, a copy
// that steps as its original does, reset, forward after a state written from outside, and
// failures as values.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "findpath/core/rk4.hpp"
#include "findpath/core/step.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

template <class A, class B>
bool sameBits(const A& a, const B& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// A crowd with neighbour lists (the local L), limits on speed and acceleration (the braking
// construction) and the adaptive integrator: every part of a Data that decides the next bits.
Scenario limitedCrowd() {
  SwarmSpec spec;
  spec.count = 12;
  Scenario sc = ringSwap(spec);
  sc.maxSpeed = 3.0;
  sc.maxAcceleration = 3.0;
  sc.integrator = IntegratorKind::Adaptive;
  sc.duration = 20.0;
  return sc;
}

}  // namespace

TEST_CASE("step: a loop of steps gives the bits of the run simulate makes", "[step]") {
  for (const Scenario& sc : {loadScenario(test::scenarioPath("example1")), limitedCrowd()}) {
    const Model m(sc);
    const Trajectory reference = runRk4(m);
    REQUIRE(reference.failure.empty());
    Data d(m, nullptr);
    reset(m, d);
    REQUIRE(sameBits(d.x, reference.position(0)));
    for (int s = 1; s < reference.samples(); ++s) {
      const StepFailure f = step(m, d);
      REQUIRE_FALSE(f);
      INFO("sample " << s << " at t = " << reference.time[s]);
      REQUIRE(d.t == reference.time[s]);
      REQUIRE(sameBits(d.x, reference.position(s)));
      REQUIRE(sameBits(d.v, reference.velocity(s)));
    }
  }
}

TEST_CASE("step: a Data copied mid-run steps to the bits its original steps to", "[step]") {
  const Model m(limitedCrowd());
  ThreadPool pool(3, ThreadPool::Split::Always);
  Data d(m, &pool);
  reset(m, d);
  REQUIRE_FALSE(advance(m, d, 7.0));
  Data copy = d;  // its own lists and buffers, the same state and integrator
  REQUIRE(copy.t == d.t);
  Data assigned(m, nullptr);
  assigned = d;
  assigned.setPool(nullptr);  // the same bits on one thread
  for (int s = 0; s < 40; ++s) {
    REQUIRE_FALSE(step(m, d));
    REQUIRE_FALSE(step(m, copy));
    REQUIRE_FALSE(step(m, assigned));
  }
  CHECK(copy.t == d.t);
  CHECK(sameBits(copy.x, d.x));
  CHECK(sameBits(copy.v, d.v));
  CHECK(sameBits(assigned.x, d.x));
  CHECK(copy.now.liapunov == d.now.liapunov);
  CHECK(copy.stepping.stats.steps == d.stepping.stats.steps);
  // The copy was a copy: stepping it did not move the original, and the two now diverge when
  // one is stepped alone.
  const Points before = d.x;
  REQUIRE_FALSE(step(m, copy));
  CHECK(sameBits(d.x, before));
  CHECK_FALSE(sameBits(copy.x, d.x));
}

TEST_CASE("step: reset gives the Data a fresh one is, and advance lands on the time asked",
          "[step]") {
  const Model m(loadScenario(test::scenarioPath("example1")));
  Data fresh(m, nullptr);
  reset(m, fresh);
  Data d(m, nullptr);
  reset(m, d);
  REQUIRE_FALSE(advance(m, d, 3.33));  // between two grid points
  CHECK(d.t == 3.33);
  reset(m, d);
  CHECK(d.t == 0.0);
  CHECK(sameBits(d.x, fresh.x));
  CHECK(sameBits(d.u, fresh.u));
  CHECK(d.now.liapunov == fresh.now.liapunov);
  CHECK_THROWS_AS(advance(m, d, -1.0), std::invalid_argument);
  const Model other(loadScenario(test::scenarioPath("example1")));
  CHECK_THROWS_AS(step(other, d), std::invalid_argument);
}

TEST_CASE("step: forward evaluates a state written from outside, and says where it is not in D(L)",
          "[step]") {
  const Model m(loadScenario(test::scenarioPath("example1")));
  Data d(m, nullptr);
  reset(m, d);
  const double l0 = d.now.liapunov;
  d.x.row(0) += Eigen::RowVector3d(0.5, 0.0, 0.0);  // a position read from outside
  REQUIRE_FALSE(forward(m, d));
  CHECK(d.now.liapunov != l0);
  // Inside another object's avoided sphere: a failure that names both, and no step from there.
  d.x.row(0) = d.x.row(1);
  const StepFailure f = forward(m, d);
  REQUIRE(f);
  CHECK(f.kind == StepFailure::Kind::LeftDomain);
  CHECK(std::string(kindName(f.kind)) == "left_domain");
  REQUIRE(f.objects.size() == 2);
  CHECK(f.what.find("entered the avoided sphere") != std::string::npos);
  d.x(2, 1) = std::nan("");
  const StepFailure nan = forward(m, d);
  CHECK(nan.kind == StepFailure::Kind::NotFinite);
  CHECK(nan.objects == std::vector<int>{2});
}

TEST_CASE("step: a failed step is a value with its kind, objects and time", "[step]") {
  // Example 1 at a step of 0.5 s diverges under RK4 (at t = 12 s).
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  sc.step = 0.5;
  const Model m(sc);
  Data d(m, nullptr);
  reset(m, d);
  StepFailure f;
  while (d.t < m.duration() && !(f = step(m, d))) {
  }
  REQUIRE(f);
  CHECK(f.kind != StepFailure::Kind::None);
  CHECK(f.t > 0.0);
  CHECK_FALSE(f.objects.empty());
  CHECK(f.what.rfind("at t = ", 0) == 0);
}

TEST_CASE("step: where the limits saturated the failure advises no smaller step", "[step]") {
  // Saturation (no control within max_acceleration kept L falling) is no step's fault: the advice
  // is a larger max_acceleration, larger gaps or smaller gains, and nothing beside it contradicts.
  const Model m(loadScenario(test::scenarioPath("example1")));
  Points x = m.initialState().position;
  const Points v = Points::Zero(x.rows(), 3);
  x.row(0) = x.row(1);  // inside A2's avoided sphere
  const StepFailure plain = diagnoseFailure(m, x, v, 1.0, {false, 0});
  CHECK(plain.what.find("try a smaller step") != std::string::npos);
  const StepFailure saturated = diagnoseFailure(m, x, v, 1.0, {false, 3});
  CHECK(saturated.what.find("try a smaller step") == std::string::npos);
  CHECK(saturated.what.find("3 objects were saturated") != std::string::npos);
  CHECK(saturated.what.find("try a larger max_acceleration") != std::string::npos);
  const StepFailure bullet = diagnoseFailure(m, x, v, 1.0, {true, 1});
  CHECK(bullet.what.find("--physics-step") == std::string::npos);
  CHECK(bullet.what.find("1 object was saturated") != std::string::npos);
}

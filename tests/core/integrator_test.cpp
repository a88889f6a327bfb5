// The adaptive integrator (Dormand-Prince 5(4) with the certificate's guard), and every
// integrator's bits on any number of threads, at sizes forced to split.
#include <catch2/catch.hpp>
#include <cmath>

#include "findpath/core/integrator.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "oscillator.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

// The oscillator of oscillator.hpp, over 4.0 s, integrated adaptively on a grid of `step`.
Scenario oscillator(double step) {
  return test::oscillator(step, 4.0, IntegratorKind::Adaptive);
}

// The whole run: its end and what the integrator did.
struct Run {
  Trajectory trajectory;
  IntegrationStats stats;
};

Run integrate(const Model& m, ThreadPool* pool = nullptr) {
  Run r;
  Recorder recorder(r.trajectory, 1);
  Integrator integrator(m, pool);
  r.trajectory.failure = runSamples(m, integrator, nullptr, recorder).failure;
  r.stats = integrator.stats();
  return r;
}

}  // namespace

TEST_CASE("Dormand-Prince's error falls about 32x per halving of the step", "[integrator][order]") {
  // Grid steps small enough that every step passes the error control at its first try: one
  // fifth-order step per grid interval, so the error at the end is the method's own.
  std::vector<double> errors;
  for (double h : {0.1, 0.05, 0.025}) {
    const Scenario sc = oscillator(h);
    const Run r = integrate(Model(sc));
    REQUIRE(r.trajectory.failure.empty());
    INFO("h = " << h);
    CHECK(r.stats.steps == std::lround(sc.duration / h));
    CHECK(r.stats.rejectedForError + r.stats.rejectedForCertificate == 0);
    errors.push_back(test::endError(sc, r.trajectory));
  }
  test::checkHalvingRatios(errors, 26.0, 38.0);
}

TEST_CASE("A grid step too long for the tolerance is split: steps rejected for their error",
          "[integrator][error]") {
  const Scenario sc = oscillator(1.0);
  const Run r = integrate(Model(sc));
  REQUIRE(r.trajectory.failure.empty());
  CHECK(r.stats.rejectedForError > 0);
  CHECK(r.stats.steps > 4);
  CHECK(r.stats.smallestStep < 1.0);
  // Within the tolerance of the exact solution all the same.
  CHECK((r.trajectory.position(4).row(0).transpose() - test::oscillatorExact(sc, 4.0)).norm() <
        1e-4);
}

TEST_CASE("Steps on which L would rise are rejected by the certificate's guard, and L never rises",
          "[integrator][certificate]") {
  // The head-on pair on a grid of 0.5 s, adaptive: as the two brake into each other's barrier,
  // steps the error control would pass let L rise.
  Scenario sc = loadScenario(test::scenarioPath("head-on"));
  sc.integrator = IntegratorKind::Adaptive;
  sc.step = 0.5;
  const Model m(sc);
  const Run r = integrate(m);
  REQUIRE(r.trajectory.failure.empty());
  INFO(r.stats.steps << " steps, " << r.stats.rejectedForError << " rejected for error, "
                     << r.stats.rejectedForCertificate << " for the certificate");
  CHECK(r.stats.rejectedForCertificate > 0);
  const Report rep = analyse(m, r.trajectory);
  CHECK(rep.liapunov.monotone);
}

TEST_CASE("After the certificate rejects a step, the steps grow back gently, not by 5x at once",
          "[integrator][certificate][limits]") {
  // RVO2-3D's rings on a sphere of radius 400 (2,511 objects) under limits 2 and 2, the shipped
  // limited swap's gains and samples: as the step grows from 0.125 s at the start, steps let L
  // rise. Growing back by the error's factor (up to 5) after each rejection, 8 of 32 attempts
  // were rejected; probing upwards by 1.2x a step, 4 of 30 (and at 77,619 objects, 125 of 275
  // attempts against 8 of 113). Under braking.hpp's construction (range 0.34, as the shipped
  // swap since 2026-12-24), 7 of 48.
  const SwarmSpec spec{.size = 400.0};
  Scenario sc = sphereSwapRings(spec, 3.2);
  sc.alpha = sc.beta = 0.4;
  sc.interactionRange = 0.34;
  sc.step = 0.125;
  sc.duration = 2.0;
  sc.integrator = IntegratorKind::Adaptive;
  sc.maxSpeed = sc.maxAcceleration = 2.0;
  const Model m(sc);
  REQUIRE(m.objectCount() == 2511);
  const Run r = integrate(m);
  REQUIRE(r.trajectory.failure.empty());
  INFO(r.stats.steps << " steps, " << r.stats.rejectedForError << " rejected for error, "
                     << r.stats.rejectedForCertificate << " for the certificate");
  CHECK(r.stats.rejectedForCertificate > 0);
  CHECK(r.stats.rejectedForCertificate <= 7);
  CHECK(analyse(m, r.trajectory).liapunov.monotone);
}

TEST_CASE(
    "A run's controller evaluations are its stages': RK4 4 a step, Dormand-Prince 6 an "
    "attempt, the start once",
    "[integrator][evaluations]") {
  // The first same-as-last stage of Dormand-Prince is the last accepted step's seventh, not
  // evaluated again; a rejected attempt costs its six all the same.
  Scenario sc = loadScenario(test::scenarioPath("head-on"));
  sc.integrator = IntegratorKind::Adaptive;
  sc.step = 0.5;
  const Run adaptive = integrate(Model(sc));
  REQUIRE(adaptive.trajectory.failure.empty());
  const IntegrationStats& a = adaptive.stats;
  REQUIRE(a.rejectedForCertificate > 0);
  CHECK(a.evaluations == 6 * (a.steps + a.rejectedForError + a.rejectedForCertificate) + 1);

  sc.integrator = IntegratorKind::Rk4;
  sc.step = 0.05;
  const Run rk4 = integrate(Model(sc));
  REQUIRE(rk4.trajectory.failure.empty());
  CHECK(rk4.stats.steps == std::lround(sc.duration / sc.step));
  CHECK(rk4.stats.evaluations == 4 * rk4.stats.steps + 1);
}

TEST_CASE("RK4 and the adaptive integrator give the same bits on 1, 2 and 3 threads, split",
          "[integrator][determinism]") {
  // 300 objects of a random swarm with the local L, on pools that split every job (the stages'
  // arithmetic, the controller's rows, the lists): sizes no grain would split.
  const SwarmSpec spec{.count = 300};
  for (IntegratorKind kind : {IntegratorKind::Rk4, IntegratorKind::Adaptive}) {
    Scenario sc = randomSwarm(spec);
    sc.integrator = kind;
    sc.duration = 1.0;
    sc.gyroscopic = 1.0;
    const Model m(sc);
    std::vector<Run> runs;
    for (int threads : {1, 2, 3}) {
      ThreadPool pool(threads, ThreadPool::Split::Always);
      runs.push_back(integrate(m, &pool));
    }
    INFO(toString(kind));
    for (const Run& r : runs) {
      REQUIRE(r.trajectory.failure.empty());
      REQUIRE(r.trajectory.samples() == runs[0].trajectory.samples());
      CHECK(r.stats.steps == runs[0].stats.steps);
      for (int s = 0; s < r.trajectory.samples(); s += 10) {
        CHECK((r.trajectory.position(s).array() == runs[0].trajectory.position(s).array()).all());
        CHECK((r.trajectory.control(s).array() == runs[0].trajectory.control(s).array()).all());
      }
    }
  }
}

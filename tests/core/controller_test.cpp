// Properties of the controller implementation itself: threads, masking, scale.
#include <catch2/catch.hpp>

#include "control_support.hpp"
#include "findpath/core/controller.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

#include <random>

using namespace findpath;

namespace {

// The controller's accelerations at the start on 1, 2 and 3 threads, each pool made to split
// every job whatever its size, are the same bits; returns the pair terms of a call.
long long sameBitsOnAnyThreads(const Model& m) {
  ThreadPool pool2(2, ThreadPool::Split::Always), pool3(3, ThreadPool::Split::Always);
  const State& s = m.initialState();
  Points a, b, c;
  const Evaluation one = test::evaluateOnce(m, s.position, s.velocity, a);
  const Evaluation two = test::evaluateOnce(m, s.position, s.velocity, b, &pool2);
  const Evaluation three = test::evaluateOnce(m, s.position, s.velocity, c, &pool3);
  CHECK((a.array() == b.array()).all());
  CHECK((a.array() == c.array()).all());
  CHECK(one.liapunov == two.liapunov);
  CHECK(one.liapunov == three.liapunov);
  CHECK(one.pairTerms == two.pairTerms);
  CHECK(one.pairTerms == three.pairTerms);
  return one.pairTerms;
}

}  // namespace

TEST_CASE("Any number of threads gives the same bits", "[controller][determinism]") {
  for (AvoidanceKind av : {AvoidanceKind::Point, AvoidanceKind::Solid}) {
    Scenario sc = latticeScenario(400, 50, 1);
    sc.avoidance = av;
    sc.pairs = {{PairOverride::Parameter::Beta, "A7", "A300", 9.0}};
    CHECK(sameBitsOnAnyThreads(Model(sc)) == 400LL * 399 + 400LL * 449);
  }
}

TEST_CASE("A pair switched off contributes nothing, even on its surface", "[controller]") {
  Scenario sc = latticeScenario(2, 1, 4);
  // A1 sits exactly on the surface of O1, where W = 0; its alpha for O1 is 0.
  sc.objects[0].position = sc.obstacles[0].center + Eigen::Vector3d(sc.obstacles[0].radius, 0, 0);
  sc.pairs = {{PairOverride::Parameter::Alpha, "A1", "O1", 0.0}};
  const Model m(sc);
  Points u;
  test::evaluateOnce(m, m.initialState().position, m.initialState().velocity, u);
  CHECK(u.allFinite());
  // Removing the obstacle altogether gives the same control for A1.
  Scenario without = sc;
  without.obstacles.clear();
  without.pairs.clear();
  const Model m2(without);
  Points u2;
  test::evaluateOnce(m2, m2.initialState().position, m2.initialState().velocity, u2);
  CHECK((u.row(0) - u2.row(0)).norm() <= 1e-12 * u2.row(0).norm());
}

TEST_CASE("Without avoidance the controller is a damped spring to the target", "[controller]") {
  Scenario sc = latticeScenario(20, 5, 8);
  sc.alpha = 0.0;
  sc.beta = 0.0;
  const Model m(sc);
  CHECK(m.globalPairTerms() == 0);
  Points u;
  const State& s = m.initialState();
  CHECK(test::evaluateOnce(m, s.position, s.velocity, u).pairTerms == 0);
  const Points expected =
      -(s.position - m.targetCenter()) - Points(m.convergence().array() * s.velocity.array());
  CHECK((u - expected).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("The local controller gives the same bits for any number of threads",
          "[controller][local][determinism]") {
  // Pools that split every job: the rows, the lists' build and refresh, in parts at any size.
  Scenario sc = latticeScenario(700, 60, 2);
  sc.interactionRange = 8.0;
  sc.avoidance = AvoidanceKind::Solid;
  sc.pairs = {{PairOverride::Parameter::Beta, "A7", "A300", 9.0}};
  const long long terms = sameBitsOnAnyThreads(Model(sc));
  // Far fewer terms than all pairs: only neighbours within reach.
  CHECK(terms > 700);
  CHECK(terms < 700LL * 760 / 20);
}

TEST_CASE("The local controller's neighbour lists, kept across calls, miss no pair",
          "[controller][local]") {
  // A dense swarm moved a little at each call, as an integrator does: the controller that keeps
  // its lists agrees with a fresh one at every state, and rebuilt them some times, not always.
  const SwarmSpec spec{.count = 600};
  const Scenario sc = randomSwarm(spec);
  const Model m(sc);
  Data kept(m, nullptr);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> step(0.0, 0.15);
  Points x = m.initialState().position, u, fresh;
  const Points v = m.initialState().velocity;
  const int calls = 80;
  for (int k = 0; k < calls; ++k) {
    for (int i = 0; i < x.rows(); ++i) {
      for (int a = 0; a < 3; ++a) x(i, a) += step(rng);
    }
    kept.evaluate(x, v, u);
    test::evaluateOnce(m, x, v, fresh);
    INFO("call " << k);
    REQUIRE(((u - fresh).cwiseAbs().array() <= 1e-12 * (1.0 + fresh.cwiseAbs().array())).all());
  }
  CHECK(kept.neighbours()->builds() > 2);
  CHECK(kept.neighbours()->builds() < calls);
}

TEST_CASE("The local controller's lists, kept across calls on two threads, give one thread's bits",
          "[controller][local][determinism]") {
  // A pool that splits every job: the rows, the lists and their refresh in parts, moved at each
  // call so that the lists are kept some calls and rebuilt at others.
  const SwarmSpec spec{.count = 800};
  const Model m(randomSwarm(spec));
  ThreadPool pool(2, ThreadPool::Split::Always);
  Data one(m, nullptr), two(m, &pool);
  std::mt19937_64 rng(9);
  std::normal_distribution<double> step(0.0, 0.1);
  Points x = m.initialState().position, a, b;
  const Points v = m.initialState().velocity;
  for (int k = 0; k < 30; ++k) {
    for (int i = 0; i < x.rows(); ++i) {
      for (int c = 0; c < 3; ++c) x(i, c) += step(rng);
    }
    const Evaluation ea = one.evaluate(x, v, a);
    const Evaluation eb = two.evaluate(x, v, b);
    INFO("call " << k);
    REQUIRE((a.array() == b.array()).all());
    REQUIRE(ea.liapunov == eb.liapunov);
    REQUIRE(ea.inDomain == eb.inDomain);
  }
  CHECK(two.neighbours()->builds() > 1);
  CHECK(two.neighbours()->builds() < 30);
}

TEST_CASE("Equal radii take a shortcut that gives the general path's bits", "[controller][local]") {
  // Every object of a generated swarm has the same radius, and the local controller then leaves
  // r_j out of its gather. Make one object a little smaller: every row whose neighbours do not
  // include it must come out the same, to the bit, on the general path.
  const SwarmSpec spec{.count = 600};
  const Scenario same = randomSwarm(spec);
  Scenario other = same;
  other.objects[0].radius *= 0.9;
  const Model a(same), b(other);
  Points ua, ub;
  test::evaluateOnce(a, a.initialState().position, a.initialState().velocity, ua);
  test::evaluateOnce(b, b.initialState().position, b.initialState().velocity, ub);
  const Points& x = a.initialState().position;
  // Far beyond reach plus any skin of object 0, and near it.
  const double far = 3.0 * (a.interactionRange() + 2.0 * a.objectRadius().maxCoeff());
  int compared = 0;
  for (int i = 1; i < a.objectCount(); ++i) {
    if ((x.row(i) - x.row(0)).norm() < far) continue;
    ++compared;
    INFO("row " << i);
    CHECK((ua.row(i).array() == ub.row(i).array()).all());
  }
  CHECK(compared > a.objectCount() / 2);
  CHECK(ua.row(0) != ub.row(0));  // the smaller object's own row did change
}

TEST_CASE("Gyroscopic steering gives the same bits for any number of threads",
          "[controller][determinism][gyroscopic]") {
  // Pools that split every job, so that the gyroscopic rows are computed in parts.
  const SwarmSpec spec{.count = 500};
  Scenario sc = randomSwarm(spec);
  sc.gyroscopic = 1.5;
  const Model m(sc);
  Points v = Points::Random(m.objectCount(), 3);
  std::vector<Points> out, parts;
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads, ThreadPool::Split::Always);
    Data d(m, &pool);
    Points u, gyro;
    d.evaluate(m.initialState().position, v, u);
    gyroscopicSteering(m, *d.neighbours(), &pool, m.initialState().position, v, gyro);
    out.push_back(u);
    parts.push_back(gyro);
  }
  // Some objects were turned, and the part the controller added is this one.
  CHECK(parts[0].rowwise().norm().maxCoeff() > 0.0);
  CHECK(out[0] == out[1]);
  CHECK(out[0] == out[2]);
  CHECK(parts[0] == parts[1]);
  CHECK(parts[0] == parts[2]);
}

TEST_CASE("A stage's control alone is the u of a whole evaluation, bit for bit",
          "[controller][determinism]") {
  // The integrators ask their stage points for u alone (Controller::control, which skips L,
  // D(L) and the dissipation): the global L under both controllers and with gyroscopic steering
  // (whose lists the controller brings to each state itself), the local one with gyroscopic
  // steering, and limits, each along a few states so that kept lists are reused.
  Scenario paper = loadScenario(test::scenarioPath("example1"));
  paper.controller = ControllerKind::Paper;
  Scenario globalTurned = loadScenario(test::scenarioPath("example1"));
  globalTurned.gyroscopic = 1.5;
  Scenario turned = randomSwarm({.count = 600});
  turned.gyroscopic = 1.5;
  Scenario limited = randomSwarm({.count = 600});
  limited.maxSpeed = 3.0;
  limited.maxAcceleration = 4.0;
  ThreadPool pool(2, ThreadPool::Split::Always);
  for (const Scenario& sc :
       {loadScenario(test::scenarioPath("example1")), paper, globalTurned, turned, limited}) {
    INFO(sc.name << (sc.controller == ControllerKind::Paper ? ", paper" : "") << ", gyroscopic "
                 << sc.gyroscopic << ", max_speed " << sc.maxSpeed);
    const Model m(sc);
    Data whole(m, &pool), alone(m, &pool);
    Points x = m.initialState().position;
    std::srand(3);
    const Points r = 0.5 * Points::Random(m.objectCount(), 3);
    for (int k = 0; k < 3; ++k) {
      Points a, b;
      const Evaluation e = whole.evaluate(x, r, a);
      alone.control(x, r, b);
      CHECK(e.inDomain);
      CHECK((a.array() == b.array()).all());
      x += 0.05 * r;
    }
  }
}

// The report of a run, on trajectories whose answers are known by construction.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>

#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/core/thread_pool.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

Scenario twoObjects() {
  Scenario sc = test::bareScenario("pass", 2.0, 0.5, 0.0, 1.0);
  for (int i = 0; i < 2; ++i) {
    ObjectSpec o;
    o.name = i == 0 ? "A1" : "A2";
    o.position = Eigen::Vector3d(i == 0 ? -10 : 10, i == 0 ? 1.5 : -1.5, 0);
    o.velocity = Eigen::Vector3d::Zero();
    o.radius = i == 0 ? 1.0 : 2.0;
    o.target = {i == 0 ? "T1" : "T2", Eigen::Vector3d(i == 0 ? 10 : -10, 50, 0), 1.0};
    o.convergence = Eigen::Vector3d::Ones();
    sc.objects.push_back(o);
  }
  return sc;
}

// The reports of sc's RK4 run on 1, 2 and 3 threads, on pools that split every job; its
// clearances measured through the lists (pairs within reach), not over all pairs.
std::vector<Report> reportsOnSplitPools(const Scenario& sc) {
  const Model m(sc);
  REQUIRE(m.clearanceReach() > 0.0);
  const Trajectory tr = runRk4(m);
  REQUIRE(tr.failure.empty());
  std::vector<Report> reports;
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads, ThreadPool::Split::Always);
    reports.push_back(analyse(m, tr, &pool));
  }
  return reports;
}

}  // namespace

TEST_CASE("Clearances, pairs and times come from the samples", "[metrics]") {
  const Model m(twoObjects());
  // A hand-made trajectory: the two pass each other 3 apart (centre to centre) at t = 1.
  Trajectory tr;
  for (int s = 0; s <= 4; ++s) {
    const double t = 0.5 * s;
    Points x(2, 3);
    x << -10 + 10 * t, 1.5, 0, 10 - 10 * t, -1.5, 0;
    tr.append(t, x, Points::Zero(2, 3), Points::Zero(2, 3));
  }
  const Report rep = analyse(m, tr);
  // Point sense: A1's centre to A2's surface (the larger one): 3 - 2.
  CHECK(rep.pointClearance.value == Approx(1.0));
  CHECK(rep.pointClearance.a == "A1");
  CHECK(rep.pointClearance.b == "A2");
  CHECK(rep.pointClearance.t == 1.0);
  // Solid sense: 3 - 1 - 2 = 0, touching.
  CHECK(rep.solidClearance.value == Approx(0.0).margin(1e-12));
  CHECK_FALSE(rep.objects[0].timeToTarget.has_value());
  CHECK(rep.objects[0].finalDistanceToTarget ==
        Approx((Eigen::Vector3d(10, 1.5, 0) - Eigen::Vector3d(10, 50, 0)).norm()));
}

TEST_CASE("Arrival is the start of the last stay inside the target", "[metrics]") {
  // A1 starts at its target's centre, leaves it at 0.5 s, and comes back at 2.5 s to stay.
  const Model m(twoObjects());
  Trajectory tr;
  const double away[] = {0.0, 3.0, 6.0, 3.0, 2.0, 0.5, 0.2};
  for (int s = 0; s < 7; ++s) {
    Points x(2, 3);
    x << 10, 50 + away[s], 0, -10, 40, 0;
    tr.append(0.5 * s, x, Points::Zero(2, 3), Points::Zero(2, 3));
  }
  const Report rep = analyse(m, tr);
  REQUIRE(rep.objects[0].timeToTarget.has_value());
  CHECK(*rep.objects[0].timeToTarget == 2.5);
  CHECK(rep.objects[0].leftTarget == 0.5);
  CHECK(rep.objects[0].arrived);
  // Leaving again before the end: no arrival, whatever it was inside before.
  Points x(2, 3);
  x << 10, 55, 0, -10, 40, 0;
  tr.append(3.5, x, Points::Zero(2, 3), Points::Zero(2, 3));
  const Report left = analyse(m, tr);
  CHECK_FALSE(left.objects[0].timeToTarget.has_value());
  CHECK(left.objects[0].leftTarget == 3.5);
  CHECK_FALSE(left.objects[0].arrived);
}

TEST_CASE("An object that starts at its target centre has no path ratio", "[metrics]") {
  // A1 starts at its target's centre and is pushed 1 away and back; A2 goes straight home.
  Scenario sc = twoObjects();
  sc.objects[0].position = sc.objects[0].target.center;
  const Model m(sc);
  const Eigen::Vector3d a2(10, -1.5, 0), home2(-10, 50, 0);
  Trajectory tr;
  const double away[] = {0.0, 1.0, 0.0};
  for (int s = 0; s < 3; ++s) {
    const Eigen::Vector3d p2 = a2 + (home2 - a2) * (s / 2.0);
    Points x(2, 3);
    x << 10, 50 + away[s], 0, p2(0), p2(1), p2(2);
    tr.append(0.5 * s, x, Points::Zero(2, 3), Points::Zero(2, 3));
  }
  const Report rep = analyse(m, tr);
  CHECK(rep.objects[0].pathLength == Approx(2.0));
  CHECK_FALSE(rep.objects[0].pathRatio.has_value());
  REQUIRE(rep.objects[1].pathRatio.has_value());
  CHECK(*rep.objects[1].pathRatio == Approx(1.0));
}

TEST_CASE("Time to target is the first sample with the centre inside the target", "[metrics]") {
  const Model m(twoObjects());
  Trajectory tr;
  for (int s = 0; s <= 4; ++s) {
    Points x(2, 3);
    x << 10, 50 + 3.0 - s, 0, -10, 40, 0;  // A1 reaches distance 1 (its target radius) at s = 2
    tr.append(0.5 * s, x, Points::Zero(2, 3), Points::Zero(2, 3));
  }
  const Report rep = analyse(m, tr);
  REQUIRE(rep.objects[0].timeToTarget.has_value());
  CHECK(*rep.objects[0].timeToTarget == 1.0);
}

TEST_CASE("The certificate residual tells the gradient controller from the paper's", "[metrics]") {
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  const Model gradient(sc);
  const Report g = analyse(gradient, runRk4(gradient));
  sc.controller = ControllerKind::Paper;
  const Model paper(sc);
  const Report p = analyse(paper, runRk4(paper));
  INFO("gradient residual " << g.liapunov.certificateResidual << ", paper "
                            << p.liapunov.certificateResidual);
  CHECK(g.liapunov.certificateResidual < 0.01);
  CHECK(p.liapunov.certificateResidual > 0.5);
  CHECK(g.liapunov.monotone);
  CHECK_FALSE(p.liapunov.monotone);
  CHECK(p.liapunov.maxIncrease > 1.0);
}

TEST_CASE("The report of many objects is the same on 1, 2 and 3 threads, split",
          "[metrics][determinism]") {
  // 400 objects under limits (the clearances through the lists, the per-object pass, the
  // limits' nearest and the percentiles, all in parts; braking.hpp's L and controller), observed
  // on pools that split every job.
  const SwarmSpec spec{.count = 400};
  Scenario sc = randomSwarm(spec);
  sc.duration = 1.0;
  sc.maxSpeed = 3.0;
  sc.maxAcceleration = 4.0;
  // And under a top speed alone (limits.hpp's construction without braking.hpp's).
  const bool speedAlone = GENERATE(false, true);
  if (speedAlone) sc.maxAcceleration = 0.0;
  INFO((speedAlone ? "a top speed alone" : "a top speed and an acceleration limit"));
  const std::vector<Report> reports = reportsOnSplitPools(sc);
  const Report& one = reports[0];
  // What the comparison rests on is there to compare: limits named, clearances known.
  REQUIRE_FALSE(one.limits.speed.object.empty());
  REQUIRE(one.limits.acceleration.object.empty() == speedAlone);
  REQUIRE(one.solidClearance.known());
  REQUIRE(one.series.distancePercentiles.size() == 4);
  for (const Report& r : reports) {
    CHECK(r.solidClearance.value == one.solidClearance.value);
    CHECK(r.solidClearance.a == one.solidClearance.a);
    CHECK(r.solidClearance.b == one.solidClearance.b);
    CHECK(r.pointClearance.value == one.pointClearance.value);
    CHECK(r.limits.held == one.limits.held);
    CHECK(r.limits.speed.object == one.limits.speed.object);
    CHECK(r.limits.speed.value == one.limits.speed.value);
    CHECK(r.limits.speed.t == one.limits.speed.t);
    CHECK(r.limits.acceleration.object == one.limits.acceleration.object);
    CHECK(r.limits.acceleration.value == one.limits.acceleration.value);
    // L and the dissipation, summed object by object in one order: under braking.hpp they were
    // summed part by part, and their last bits followed the threads.
    CHECK(r.liapunov.initial == one.liapunov.initial);
    CHECK(r.liapunov.final == one.liapunov.final);
    CHECK(r.liapunov.certificateResidual == one.liapunov.certificateResidual);
    int differ = 0;
    for (size_t i = 0; i < one.objects.size(); ++i) {
      const ObjectResult &a = r.objects[i], &b = one.objects[i];
      differ += a.pathLength != b.pathLength || a.maxSpeed != b.maxSpeed ||
                a.maxControl != b.maxControl || a.minClearance != b.minClearance ||
                a.timeToTarget != b.timeToTarget;
    }
    CHECK(differ == 0);
    for (size_t k = 0; k < 4; ++k) {
      CHECK(r.series.distancePercentiles[k].points() == one.series.distancePercentiles[k].points());
      CHECK(r.series.controlPercentiles[k].points() == one.series.controlPercentiles[k].points());
    }
  }
}

TEST_CASE(
    "Of equal clearances the report names one neighbour pair, whatever the threads, and "
    "every object its own least",
    "[metrics][determinism][clearance]") {
  // 1000 objects at rest on a lattice of spacing 10 (each at its target, nothing to avoid), in
  // shuffled order: every neighbour pair is exactly 10 - 1.5 - 1.5 = 7 apart, at every step.
  // The clearances' pass meets each pair once, from the earlier of its two rows, so an object
  // whose neighbours all come before it learns its least from theirs.
  Scenario sc = test::bareScenario("still lattice", 0.05, 0.01);
  sc.interactionRange = 12.0;
  sc.targetsAvoided = false;
  std::vector<Eigen::Vector3d> at;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y)
      for (int z = 0; z < 10; ++z) at.emplace_back(10.0 * x, 10.0 * y, 10.0 * z);
  std::mt19937_64 rng(11);
  std::shuffle(at.begin(), at.end(), rng);
  for (size_t i = 0; i < at.size(); ++i) {
    ObjectSpec o;
    o.name = "A" + std::to_string(i + 1);
    o.position = at[i];
    o.velocity = Eigen::Vector3d::Zero();
    o.radius = 1.5;
    o.target = {"T" + std::to_string(i + 1), at[i], 3.0};
    o.convergence = Eigen::Vector3d::Constant(6.0);
    sc.objects.push_back(o);
  }
  const std::vector<Report> reports = reportsOnSplitPools(sc);
  for (const Report& r : reports) {
    CHECK(r.solidClearance.value == 7.0);
    CHECK(r.pointClearance.value == 8.5);
    CHECK(r.solidClearance.a == reports[0].solidClearance.a);
    CHECK(r.solidClearance.b == reports[0].solidClearance.b);
    CHECK(r.pointClearance.a == reports[0].pointClearance.a);
    CHECK(r.pointClearance.b == reports[0].pointClearance.b);
    int least = 0;
    for (const ObjectResult& o : r.objects) least += o.minClearance == 7.0;
    CHECK(least == 1000);
  }
  // The pair named is a pair of neighbours.
  auto index = [](const std::string& name) { return std::stoi(name.substr(1)) - 1; };
  const Report& one = reports[0];
  CHECK((at[index(one.solidClearance.a)] - at[index(one.solidClearance.b)]).norm() == 10.0);
}

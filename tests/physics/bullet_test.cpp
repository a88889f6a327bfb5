// The Bullet plug-in and Bullet as the judge of contact.
#include <catch2/catch.hpp>
#include <cmath>

#include "findpath/core/integrator.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/physics/liapunov_steering.hpp"
#include "support.hpp"
// A user's own Bullet world, without gravity, as the installed plug-in's consumer makes one.
#include "../install/consumer/world.hpp"

using namespace findpath;

namespace {

ObjectSpec object(const char* name, Eigen::Vector3d from, Eigen::Vector3d to, double k = 0.5) {
  ObjectSpec o;
  o.name = name;
  o.position = from;
  o.velocity = Eigen::Vector3d::Zero();
  o.radius = 1.0;
  o.target = {std::string("T") + name, to, 1.0};
  o.convergence = Eigen::Vector3d::Constant(k);
  return o;
}

// A1 from (-10, 0, 0) to (30, 0, 0) and A2 from (10, offset, 0) to (-30, offset, 0): head-on,
// `offset` apart sideways. With alpha = beta = 0 each is a damped spring, x2(t) = -x1(t).
Scenario crossing(double offset, double beta) {
  Scenario sc = test::bareScenario("crossing", 6.0, 0.01, 0.0, beta);
  sc.avoidance = AvoidanceKind::Solid;
  sc.objects = {object("A1", {-10, 0, 0}, {30, 0, 0}),
                object("A2", {10, offset, 0}, {-30, offset, 0})};
  return sc;
}

// x1(t) of the damped spring x'' + k x' + (x - 30) = 0 from x = -10 at rest.
double springX(double t) {
  const double k = 0.5, w = std::sqrt(1.0 - k * k / 4.0), a = -40.0, b = 0.5 * k * a / w;
  return 30.0 + std::exp(-0.5 * k * t) * (a * std::cos(w * t) + b * std::sin(w * t));
}

// First time the two unit spheres touch: |x1 - x2|^2 + offset^2 = 4, i.e. x1 = -sqrt(4 - o^2)/2.
double analyticContact(double offset) {
  const double x = -0.5 * std::sqrt(4.0 - offset * offset);
  double lo = 0.0, hi = 3.0;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (springX(mid) < x ? lo : hi) = mid;
  }
  return hi;
}

struct BulletRun {
  Trajectory trajectory;  // every sample of the Bullet run
  Validation validation;  // the judge's findings, and the deviation from RK4 where it ran beside
};

// The model in Bullet through the sample loop, as findpath validate runs it: every sample kept,
// and the RK4 reference stepping beside it where `judged`.
BulletRun runBullet(const Model& m, const BulletOptions& opt, bool judged = false) {
  BulletRun run;
  run.trajectory.reserve(stepCount(m) + 1, m.objectCount());
  Recorder recorder(run.trajectory, 1);
  BulletSession session(m, opt);
  Integrator reference(m, opt.pool);
  const LoopResult loop = runSamples(m, session, judged ? &reference : nullptr, recorder);
  recorder.finish();
  run.trajectory.failure = loop.failure;
  run.validation = session.validation();
  run.validation.deviationFromRk4 = loop.deviation;
  return run;
}

BulletRun validate(const Scenario& sc, double physicsStep = 0.0) {
  const Model m(sc);
  BulletOptions opt;
  opt.physicsStep = physicsStep;
  return runBullet(m, opt, true);
}

// A sphere of a user's own world for object o, at its start and with its velocity, observed by
// Bullet (no contact response) and never asleep.
std::unique_ptr<btRigidBody> userBody(btDiscreteDynamicsWorld& world, btSphereShape& shape,
                                      const ObjectSpec& o) {
  btRigidBody::btRigidBodyConstructionInfo info(1.0, nullptr, &shape);
  info.m_startWorldTransform.setOrigin(btVector3(o.position(0), o.position(1), o.position(2)));
  auto b = std::make_unique<btRigidBody>(info);
  b->setLinearVelocity(btVector3(o.velocity(0), o.velocity(1), o.velocity(2)));
  b->setActivationState(DISABLE_DEACTIVATION);
  b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  world.addRigidBody(b.get());
  return b;
}

// Steps a user's world steered by the plug-in for 1 s, 10 frames of 0.1 s of 20 internal
// substeps of 0.005 s each, and checks it against findpath's own driver at that step (sample
// 100 of ours): the two agree to rounding.
void stepOneSecondAgainst(btDiscreteDynamicsWorld& world, LiapunovSteering& steering,
                          const BulletRun& ours) {
  for (int frame = 0; frame < 10; ++frame) world.stepSimulation(0.1, 20, 0.005);
  CHECK(steering.substeps() == 200);
  Points x, v;
  steering.readState(x, v);
  const double gap = (x - ours.trajectory.position(100)).cwiseAbs().maxCoeff();
  INFO("gap " << gap);
  CHECK(gap < 1e-9);
}

// Largest distance between two runs' positions of any object at their common samples.
double largestDeviation(const Trajectory& a, const Trajectory& b) {
  double worst = 0.0;
  for (int s = 0; s < std::min(a.samples(), b.samples()); ++s)
    worst = std::max(worst, (a.position(s) - b.position(s)).rowwise().norm().maxCoeff());
  return worst;
}

}  // namespace

TEST_CASE("Bullet approaches the RK4 reference at first order as the substep shrinks",
          "[physics][order]") {
  const Scenario sc = loadScenario(test::scenarioPath("example1"));
  std::vector<double> dev;
  for (double h : {0.01, 0.005, 0.0025}) dev.push_back(validate(sc, h).validation.deviationFromRk4);
  // Semi-implicit Euler is first order: halving H halves the deviation. A force applied one
  // substep late, or accumulated over substeps, would show as a ratio off 2 or no convergence.
  test::checkHalvingRatios(dev, 1.9, 2.1);
}

TEST_CASE("Bullet and RK4 agree on Examples 1 and 2", "[physics][examples]") {
  for (const char* name : {"example1", "example2"}) {
    for (AvoidanceKind av : {AvoidanceKind::Point, AvoidanceKind::Solid}) {
      Scenario sc = loadScenario(test::scenarioPath(name));
      sc.avoidance = av;
      const BulletRun run = validate(sc);
      const Validation& v = run.validation;
      INFO(name << " " << toString(av) << ": deviation " << v.deviationFromRk4
                << " at H = " << v.bound.physicsStep);
      REQUIRE(run.trajectory.failure.empty());
      CHECK(v.bound.held);
      // First order with a measured constant of 32-44 scene units per second of H (0.32 and
      // 0.44 at H = 0.01 s, halving with H): 60 H leaves room, and is 0.3% of the scene's 200.
      CHECK(v.deviationFromRk4 < 60.0 * v.bound.physicsStep);
      CHECK(v.collisionFree());
      // Bullet's closest distance is the analytic solid clearance of its own run.
      const Report rep = analyse(Model(sc), run.trajectory);
      CHECK(v.bulletMinClearance.value == Approx(rep.solidClearance.value).margin(1e-6));
    }
  }
}

TEST_CASE("Crossing paths without avoidance are a contact, at the analytic time",
          "[physics][contact]") {
  const double offset = 0.5;
  const BulletRun run = validate(crossing(offset, 0.0));
  const Validation& v = run.validation;
  REQUIRE(v.contacts.size() == 1);
  const ContactEvent& c = v.contacts.front();
  CHECK(c.a == "A1");
  CHECK(c.b == "A2");
  const double t = analyticContact(offset);
  INFO("analytic contact at " << t << " s, Bullet from " << c.tStart << " to " << c.tEnd);
  CHECK(std::abs(c.tStart - t) <= 0.01);
  CHECK(c.maxDepth > 1.0);
  CHECK_FALSE(v.collisionFree());
}

TEST_CASE("The same crossing with avoidance on is collision-free", "[physics][contact]") {
  const BulletRun run = validate(crossing(0.5, 5.0));
  CHECK(run.trajectory.failure.empty());
  CHECK(run.validation.collisionFree());
  CHECK(run.validation.bulletMinClearance.value > 0.0);
}

TEST_CASE("A near miss of 0.3 is not a contact, a graze 0.3 deep is", "[physics][contact]") {
  const BulletRun miss = validate(crossing(2.3, 0.0));
  CHECK(miss.validation.collisionFree());
  CHECK(miss.validation.bulletMinClearance.value == Approx(0.3).margin(0.01));
  const BulletRun graze = validate(crossing(1.7, 0.0));
  REQUIRE(graze.validation.contacts.size() == 1);
  CHECK(graze.validation.contacts[0].maxDepth == Approx(0.3).margin(0.01));
}

TEST_CASE("Contacts with an obstacle and with another object's target are detected",
          "[physics][contact]") {
  Scenario sc = test::bareScenario("through", 8.0, 0.01);
  // A1 runs straight through obstacle O1; A2 runs straight through A3's target.
  sc.objects = {object("A1", {0, 0, 0}, {20, 0, 0}, 2.0),
                object("A2", {0, 10, 0}, {20, 10, 0}, 2.0),
                object("A3", {0, -20, 5}, {10, 10.5, 0}, 2.0)};
  sc.obstacles = {ObstacleSpec::sphere("O1", {10, 0.5, 0}, 1.0)};
  const BulletRun run = validate(sc);
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const ContactEvent& c : run.validation.contacts) pairs.emplace_back(c.a, c.b);
  CHECK(std::count(pairs.begin(), pairs.end(), std::pair<std::string, std::string>{"A1", "O1"}) ==
        1);
  CHECK(std::count(pairs.begin(), pairs.end(), std::pair<std::string, std::string>{"A2", "TA3"}) ==
        1);
  // Arriving in its own target is not a contact.
  for (const auto& [a, b] : pairs) CHECK_FALSE((a == "A3" && b == "TA3"));
}

TEST_CASE("The plug-in steers a user's own world, several substeps per stepSimulation",
          "[physics][plugin]") {
  const Scenario sc = loadScenario(test::scenarioPath("example1"));
  // The reference: findpath's own driver, one substep per call.
  const BulletRun ours = validate(sc, 0.005);
  OwnWorld user;
  btDiscreteDynamicsWorld& world = user.world;
  btSphereShape shape(4.0);
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  LiapunovSteering steering(world, {sc.alpha, sc.beta, sc.controller, sc.avoidance, {}});
  for (const ObjectSpec& o : sc.objects) {
    auto b = userBody(world, shape, o);
    const Eigen::Vector3d& c = o.target.center;
    steering.addObject(*b, o.name, btVector3(c(0), c(1), c(2)), o.target.radius,
                       btVector3(o.convergence(0), o.convergence(1), o.convergence(2)));
    bodies.push_back(std::move(b));
  }
  steering.start();
  stepOneSecondAgainst(world, steering, ours);
  for (auto& b : bodies) world.removeRigidBody(b.get());
}

TEST_CASE("With contact response Bullet resolves the contact instead of only observing it",
          "[physics][contact]") {
  const Scenario sc = crossing(0.5, 0.0);
  const Model m(sc);
  BulletOptions observe;
  BulletOptions respond = observe;
  respond.contactResponse = true;
  const BulletRun a = runBullet(m, observe), b = runBullet(m, respond);
  REQUIRE_FALSE(b.validation.contacts.empty());
  // Observing, the spheres pass through each other to 1.5 deep (2 - offset); resolved, pushed apart
  // within a few substeps, so the deepest overlap stays far smaller and the paths differ.
  CHECK(a.validation.contacts.front().maxDepth > 1.4);
  CHECK(b.validation.contacts.front().maxDepth < 0.5 * a.validation.contacts.front().maxDepth);
  CHECK(largestDeviation(a.trajectory, b.trajectory) > 1.0);
}

TEST_CASE("Bullet sees a mesh obstacle's triangles: contact with avoidance off, none with it on",
          "[physics][mesh]") {
  // One object aimed at the solid part of the window's wall, beside the opening.
  Scenario sc = loadScenario(test::scenarioPath("window"));
  sc.objects.resize(1);
  sc.objects[0].position = {20, -30, 30};
  sc.objects[0].target.center = {20, 30, 30};
  sc.alpha = 0.0;
  const BulletRun off = validate(sc);
  REQUIRE_FALSE(off.validation.contacts.empty());
  CHECK(off.validation.contacts.front().a == "A1");
  CHECK(off.validation.contacts.front().b == "wall");
  // The wall's near face is at y = -1: the contact starts as the sphere (radius 2) reaches it.
  const int s = static_cast<int>(std::lround(off.validation.contacts.front().tStart / sc.step));
  CHECK(off.trajectory.position(s)(0, 1) == Approx(-3.0).margin(0.5));
  sc.alpha = 2.0;
  const BulletRun on = validate(sc);
  CHECK(on.validation.collisionFree());
  CHECK(on.validation.bulletMinClearance.b == "wall");
  CHECK(on.validation.bulletMinClearance.value > 0.0);
}

TEST_CASE("The plug-in steers a compiled Model's bodies without compiling it again",
          "[physics][plugin]") {
  const Scenario sc = loadScenario(test::scenarioPath("example2"));
  const Model model(sc);
  const BulletRun ours = validate(sc, 0.005);
  OwnWorld user;
  btDiscreteDynamicsWorld& world = user.world;
  std::vector<std::unique_ptr<btSphereShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<btRigidBody*> raw;
  for (int i = 0; i < model.objectCount(); ++i) {
    shapes.push_back(std::make_unique<btSphereShape>(model.objectRadius()(i)));
    btRigidBody::btRigidBodyConstructionInfo info(model.mass()(i), nullptr, shapes.back().get());
    const auto p = model.initialState().position.row(i);
    const auto v = model.initialState().velocity.row(i);
    info.m_startWorldTransform.setOrigin(btVector3(p(0), p(1), p(2)));
    auto b = std::make_unique<btRigidBody>(info);
    b->setLinearVelocity(btVector3(v(0), v(1), v(2)));
    b->setActivationState(DISABLE_DEACTIVATION);
    b->setCollisionFlags(b->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
    world.addRigidBody(b.get());
    raw.push_back(b.get());
    bodies.push_back(std::move(b));
  }
  ThreadPool pool(2);
  LiapunovSteering steering(world, model, raw, &pool);
  CHECK(&steering.model() == &model);
  stepOneSecondAgainst(world, steering, ours);
  CHECK_THROWS_AS(LiapunovSteering(world, model, {raw[0]}), std::invalid_argument);
  for (auto& b : bodies) world.removeRigidBody(b.get());
}

namespace {

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

}  // namespace

TEST_CASE("A Bullet run gives the same bits for any thread count, and Example 1's is pinned",
          "[physics][determinism]") {
  // 400 objects and 50 obstacles, on pools that split every job whatever its size.
  Scenario sc = latticeScenario(400, 50, 1);
  sc.duration = 0.1;
  const Model m(sc);
  std::string first;
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads, ThreadPool::Split::Always);
    BulletOptions opt;
    opt.pool = &pool;
    opt.clearanceQueries = false;
    const std::string csv = trajectoryCsv(m, runBullet(m, opt).trajectory);
    if (first.empty()) first = csv;
    INFO(threads << " threads");
    CHECK(csv == first);
  }
  // FNV-1a of Example 1's validate trajectory (automatic substep). It changes with the
  // controller's arithmetic, Bullet's build, the compiler or its flags, as the RK4 pin does.
  const BulletRun e1 = validate(loadScenario(test::scenarioPath("example1")));
  const std::string csv =
      trajectoryCsv(Model(loadScenario(test::scenarioPath("example1"))), e1.trajectory);
  CHECK(csv.size() == 2276059u);
  CHECK(fnv1a(csv) == 0xed867091b2470901ULL);
}

namespace {

// Table I's Example 1 with a top speed of 3 and a largest acceleration of 1, for 200 s; its
// objects start in the same directions as the paper's, at 2.5 (below the top speed).
Scenario limitedExample1() {
  Scenario sc = loadScenario(test::scenarioPath("example1"));
  for (ObjectSpec& o : sc.objects) o.velocity = 2.5 * o.velocity.normalized();
  sc.maxSpeed = 3.0;
  sc.maxAcceleration = 1.0;
  sc.duration = 200.0;
  // Solid: the braking clearance keeps Bullet's spheres apart (point avoidance keeps only the
  // centres out of the others' spheres).
  sc.avoidance = AvoidanceKind::Solid;
  return sc;
}

}  // namespace

TEST_CASE("Under limits Bullet's run arrives with both limits held at every sample, L never rising",
          "[physics][limits]") {
  const Model m(limitedExample1());
  const BulletRun run = runBullet(m, {});
  REQUIRE(run.trajectory.failure.empty());
  for (int s = 0; s < run.trajectory.samples(); ++s) {
    CHECK(run.trajectory.velocity(s).rowwise().norm().maxCoeff() < 3.0);
    CHECK(run.trajectory.control(s).rowwise().norm().maxCoeff() <= 1.0);
  }
  const Report rep = analyse(m, run.trajectory);
  CHECK(rep.allArrived);
  CHECK(rep.limits.held);
  CHECK(rep.liapunov.monotone);
  CHECK(run.validation.collisionFree());
  CHECK(run.validation.speedGuardedSubsteps == 0);
}

TEST_CASE("A Bullet sample costs one controller evaluation: each state reached is evaluated once",
          "[physics][evaluations]") {
  // The state at a sample is evaluated to be checked and measured, and the next substep steers
  // with that evaluation rather than evaluating it again; under limits each substep's start is
  // evaluated before its length is chosen, and steers with it too. Judged or not, on a grid of
  // substeps chosen automatically: one evaluation for each state, the start's included.
  const Scenario plain = loadScenario(test::scenarioPath("example1"));
  for (const Scenario& sc : {plain, limitedExample1()}) {
    const Model m(sc);
    for (bool judged : {false, true}) {
      const BulletRun run = runBullet(m, {}, judged);
      REQUIRE(run.trajectory.failure.empty());
      INFO((m.limited() ? "limited" : "unlimited") << (judged ? ", judged" : ""));
      REQUIRE(run.validation.substeps >= stepCount(m));
      CHECK(run.validation.evaluations == run.validation.substeps + 1);
    }
  }
}

TEST_CASE("Objects without a largest acceleration do not shrink Bullet's substep to a sliver",
          "[physics][limits]") {
  // A new user's report: 12 on a ring, three with limits of their own (A1 top speed 1.5, A2
  // acceleration 0.5, A3 top speed 2), the rest none. The control's change of an object with
  // no largest acceleration was measured against its own |u|, ~0 at rest at its target: a
  // substep of 1.7e-12 s, 197 in one sample, where 8 do.
  SwarmSpec spec;
  spec.count = 12;
  Scenario sc = ringSwap(spec);
  sc.duration = 60.0;
  sc.step = 0.01;
  sc.objects[0].maxSpeed = 1.5;
  sc.objects[1].maxAcceleration = 0.5;
  sc.objects[1].maxSpeed = 3.0;  // a largest acceleration needs a top speed
  sc.objects[2].maxSpeed = 2.0;
  const Model m(sc);
  REQUIRE(m.limited());
  const BulletRun run = runBullet(m, {});
  REQUIRE(run.trajectory.failure.empty());
  const StepBound& b = run.validation.bound;
  INFO("shortest substep " << b.physicsStep << " s, " << b.substepsPerSample
                           << " in a sample at most, " << run.validation.substeps << " in all");
  CHECK(b.physicsStep > 1e-3 * m.step());
  // 8 under the construction before braking.hpp; 27 under it (2026-12-24), where the admissible
  // control turns faster near the limit.
  CHECK(b.substepsPerSample <= 40);
}

TEST_CASE("The plug-in takes the limits and holds them in a user's world of fixed substeps",
          "[physics][plugin][limits]") {
  const Scenario sc = limitedExample1();
  OwnWorld user;
  btDiscreteDynamicsWorld& world = user.world;
  btSphereShape shape(4.0);
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  SteeringParams params{sc.alpha, sc.beta, sc.controller, sc.avoidance, {}};
  params.maxSpeed = 3.0;
  params.maxAcceleration = 1.0;
  LiapunovSteering steering(world, params);
  for (size_t i = 0; i < sc.objects.size(); ++i) {
    const ObjectSpec& o = sc.objects[i];
    auto b = userBody(world, shape, o);
    const Eigen::Vector3d& c = o.target.center;
    // A2 brings a top speed of its own, below everyone's.
    steering.addObject(*b, o.name, btVector3(c(0), c(1), c(2)), o.target.radius,
                       btVector3(o.convergence(0), o.convergence(1), o.convergence(2)), "",
                       i == 1 ? 2.8 : 0.0);
    bodies.push_back(std::move(b));
  }
  steering.start();
  CHECK(steering.model().maxSpeed()(0) == 3.0);
  CHECK(steering.model().maxSpeed()(1) == 2.8);
  CHECK(steering.model().maxAcceleration()(2) == 1.0);
  double fastest = 0.0, fastestA2 = 0.0;
  for (int frame = 0; frame < 100 * 60; ++frame) {
    world.stepSimulation(1.0 / 60, 8, 1.0 / 240);
    for (size_t i = 0; i < bodies.size(); ++i) {
      const double v = bodies[i]->getLinearVelocity().length();
      fastest = std::max(fastest, v);
      if (i == 1) fastestA2 = std::max(fastestA2, v);
    }
    CHECK(steering.control().rowwise().norm().maxCoeff() <= 1.0 * (1.0 + 1e-12));
  }
  INFO("fastest " << fastest << ", A2 " << fastestA2 << ", guarded substeps "
                  << steering.guardedSubsteps());
  CHECK(fastest < 3.0);
  CHECK(fastestA2 < 2.8);
  Points x, v;
  steering.readState(x, v);
  for (int i = 0; i < steering.model().objectCount(); ++i) {
    CHECK((x.row(i) - steering.model().targetCenter().row(i)).norm() <=
          steering.model().targetRadius()(i));
  }
  for (auto& b : bodies) world.removeRigidBody(b.get());
}

// Compiling a scenario: names, per-pair overrides and the initial state's domain D(L).
#include <catch2/catch.hpp>

#include "findpath/core/model.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

std::string errorOf(const Scenario& sc) {
  try {
    Model m(sc);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

Scenario example2() {
  return loadScenario(test::scenarioPath("example2"));
}

}  // namespace

TEST_CASE("Fixed antitargets are the other objects' targets, then the obstacles", "[model]") {
  const Model m(example2());
  REQUIRE(m.objectCount() == 3);
  REQUIRE(m.fixedCount() == 5);
  CHECK(m.fixedName(0) == "T1");
  CHECK(m.fixedName(3) == "T4");
  CHECK(m.alpha(0, 0) == 0.0);  // its own target attracts
  CHECK(m.alpha(0, 1) == 6.0);
  CHECK(m.alpha(1, 4) == 6.0);
  CHECK(m.beta(1, 1) == 0.0);
  CHECK(m.beta(1, 2) == 6.0);
  CHECK(m.rowParams(0) == nullptr);
}

TEST_CASE("Per-pair overrides change exactly their pair", "[model]") {
  Scenario sc = example2();
  sc.pairs = {{PairOverride::Parameter::Alpha, "A1", "T4", 0.5},
              {PairOverride::Parameter::Beta, "A2", "A3", 0.0}};
  const Model m(sc);
  CHECK(m.alpha(0, 3) == 0.5);
  CHECK(m.alpha(0, 4) == 6.0);
  CHECK(m.alpha(1, 3) == 6.0);
  CHECK(m.beta(1, 2) == 0.0);
  CHECK(m.beta(2, 1) == 6.0);
  REQUIRE(m.rowParams(2) != nullptr);  // A3 sees beta_23 in its own equation
  CHECK(m.rowParams(2)->betaCol(1) == 0.0);
}

TEST_CASE("Avoided radii follow the avoidance mode", "[model]") {
  Scenario sc = example2();
  sc.objects[1].radius = 3.0;
  const Model point(sc);
  CHECK(point.fixedAvoidRadius(1, 3) == 5.0);
  CHECK(point.movingAvoidRadius(1, 0) == 4.0);
  CHECK(point.movingAvoidRadius(0, 1) == 3.0);
  sc.avoidance = AvoidanceKind::Solid;
  const Model solid(sc);
  CHECK(solid.fixedAvoidRadius(1, 3) == 8.0);
  CHECK(solid.movingAvoidRadius(1, 0) == 7.0);
  CHECK(solid.movingAvoidRadius(0, 1) == 7.0);
}

TEST_CASE("Bad names and starts outside D(L) are clear errors", "[model][errors]") {
  Scenario sc = example2();
  sc.obstacles[1].name = "A2";
  CHECK(errorOf(sc) ==
        "obstacles[1].name: duplicate name \"A2\" (already used by objects[1].name)");

  sc = example2();
  sc.pairs = {{PairOverride::Parameter::Alpha, "A9", "T4", 1.0}};
  CHECK(errorOf(sc) == "pairs[0].object: \"A9\" names no object");
  sc.pairs = {{PairOverride::Parameter::Beta, "A1", "T4", 1.0}};
  CHECK(errorOf(sc) ==
        "pairs[0].avoid: \"T4\" names no object (beta applies to objects, alpha "
        "to targets and obstacles)");
  sc.pairs = {{PairOverride::Parameter::Alpha, "A1", "T1", 1.0}};
  CHECK_THAT(errorOf(sc), Catch::Contains("own target"));

  // 4.5 from T4's centre, inside its radius 5: the message names both and the distances.
  sc = example2();
  sc.objects[0].position = sc.obstacles[0].center + Eigen::Vector3d(4.5, 0, 0);
  CHECK(errorOf(sc) ==
        "objects[0].position: A1 starts inside obstacle T4: its centre is 4.5 from "
        "that centre, and point avoidance needs more than 5 (the initial state "
        "must lie in D(L))");
  // 7 away is outside in the point sense, inside in the solid sense (5 + 4).
  sc.objects[0].position = sc.obstacles[0].center + Eigen::Vector3d(7, 0, 0);
  CHECK(errorOf(sc).empty());
  sc.avoidance = AvoidanceKind::Solid;
  CHECK_THAT(errorOf(sc), Catch::Contains("solid avoidance needs more than 9"));
  // With that pair's alpha off it may start there.
  sc.pairs = {{PairOverride::Parameter::Alpha, "A1", "T4", 0.0}};
  CHECK(errorOf(sc).empty());

  sc = example2();
  sc.objects[2].position = sc.objects[0].target.center + Eigen::Vector3d(0, 1, 0);
  CHECK_THAT(errorOf(sc),
             Catch::StartsWith("objects[2].position: A3 starts inside target T1 of A1"));
  sc = example2();
  sc.objects[2].position = sc.objects[1].position + Eigen::Vector3d(0, 0, 2);
  CHECK_THAT(errorOf(sc), Catch::StartsWith("objects[1].position: A2 starts inside object A3"));
}

TEST_CASE("Names that differ only in how their accents are encoded are refused",
          "[model][errors]") {
  Scenario sc = example2();
  // Letters that differ are names that differ, accented or not.
  sc.objects[0].name = "e1";
  sc.objects[1].name = "\u00e91";
  CHECK(errorOf(sc).empty());
  // U+1EBF is U+00EA and an acute, U+00EA an e and a circumflex.
  sc.objects[0].name = "\u1ebf";
  sc.obstacles[0].name = "e\u0302\u0301";
  CHECK(errorOf(sc) ==
        "obstacles[0].name: \"e\u0302\u0301\" differs from \"\u1ebf\" "
        "(objects[0].name) only in how its accents are encoded (composed or "
        "decomposed Unicode); expected names that differ in their letters");
}

TEST_CASE("Generated lattices start inside D(L) in both senses", "[model][synthetic]") {
  for (int n : {1, 8, 100, 500}) {
    Scenario sc = latticeScenario(n, n / 4, 5);
    sc.avoidance = AvoidanceKind::Solid;
    CHECK(errorOf(sc).empty());
    CHECK(Model(sc).objectCount() == n);
  }
}

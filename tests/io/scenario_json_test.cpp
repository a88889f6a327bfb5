// Scenario files: the committed examples, a round trip, and every bad case with its message.
#include <catch2/catch.hpp>

#include "findpath/core/memory.hpp"
#include "findpath/core/model.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/platform/memory.hpp"
#include "support.hpp"

using namespace findpath;

namespace {

// Two lists of a scenario, item by item, naming the first that differs.
template <class T>
void requireSameList(const std::vector<T>& a, const std::vector<T>& b, const char* list) {
  INFO(list);
  REQUIRE(a.size() == b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    INFO("[" << k << "]");
    REQUIRE(a[k] == b[k]);
  }
}

// Every field of two scenarios (their defaulted ==, not the writer's text against itself). The
// two texts first, only so that a failure shows which field differs.
void requireSameScenario(const Scenario& a, const Scenario& b) {
  CHECK(scenarioToJson(a) == scenarioToJson(b));
  requireSameList(a.objects, b.objects, "objects");
  requireSameList(a.obstacles, b.obstacles, "obstacles");
  requireSameList(a.pairs, b.pairs, "pairs");
  requireSameList(a.views, b.views, "views");
  CHECK(a == b);
}

}  // namespace

TEST_CASE("Example 1 holds Table I", "[io][examples]") {
  const Scenario sc = loadScenario(test::scenarioPath("example1"));
  CHECK(sc.duration == 40.0);
  CHECK(sc.step == 0.01);
  CHECK(sc.alpha == 6.0);
  CHECK(sc.beta == 6.0);
  REQUIRE(sc.objects.size() == 3);
  CHECK(sc.obstacles.empty());
  CHECK(sc.objects[0].position == Eigen::Vector3d(200, 90, 200));
  CHECK(sc.objects[1].velocity == Eigen::Vector3d(4, 4, 2));
  CHECK(sc.objects[2].target.center == Eigen::Vector3d(250, 50, 200));
  CHECK(sc.objects[1].convergence == Eigen::Vector3d::Constant(6.0));
  for (const ObjectSpec& o : sc.objects) {
    CHECK(o.radius == 4.0);
    CHECK(o.target.radius == 5.0);
  }
  CHECK(sc.controller == ControllerKind::Gradient);
  CHECK(sc.avoidance == AvoidanceKind::Point);
}

TEST_CASE("Example 2 holds Table II, with T4 and T5 as obstacles", "[io][examples]") {
  const Scenario sc = loadScenario(test::scenarioPath("example2"));
  REQUIRE(sc.objects.size() == 3);
  REQUIRE(sc.obstacles.size() == 2);
  CHECK(sc.obstacles[0].name == "T4");
  CHECK(sc.obstacles[0].center == Eigen::Vector3d(150, 110, 160));
  CHECK(sc.obstacles[1].center == Eigen::Vector3d(220, 90, 160));
  CHECK(sc.objects[0].position == Eigen::Vector3d(235, 100, 150));
  CHECK(sc.objects[2].velocity == Eigen::Vector3d(4, 1, 6));
  CHECK(sc.objects[0].convergence == Eigen::Vector3d::Constant(7.0));
  CHECK(sc.objects[1].convergence == Eigen::Vector3d::Constant(5.0));
}

TEST_CASE("A scenario with overrides survives a round trip through JSON", "[io]") {
  Scenario sc = loadScenario(test::scenarioPath("example2"));
  sc.controller = ControllerKind::Paper;
  sc.avoidance = AvoidanceKind::Solid;
  sc.objects[1].convergence = Eigen::Vector3d(1, 2, 3);
  sc.objects[2].mass = 2.5;
  sc.pairs = {{PairOverride::Parameter::Alpha, "A1", "T4", 0.5},
              {PairOverride::Parameter::Beta, "A2", "A3", 0.0}};
  const std::string text = scenarioToJson(sc);
  const Scenario back = parseScenario(text, "roundtrip");
  requireSameScenario(sc, back);
  // The comparison sees a field the writer might drop, in an object and in the scenario.
  Scenario other = back;
  other.objects[2].maxSpeed = 9.0;
  CHECK_FALSE(other == sc);
  other = back;
  other.gyroscopic = 0.5;
  CHECK_FALSE(other == sc);
  CHECK(back.objects[1].convergence == Eigen::Vector3d(1, 2, 3));
  CHECK(back.pairs.size() == 2);
  CHECK(back.pairs[1].parameter == PairOverride::Parameter::Beta);
  CHECK(back.controller == ControllerKind::Paper);
}

TEST_CASE("Every committed scenario reads back field by field from what scenarioToJson writes",
          "[io]") {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(test::sourceDir() / "assets" / "scenarios")) {
    if (entry.path().extension() != ".json") continue;
    INFO(entry.path().filename().string());
    const Scenario original = loadScenario(entry.path());
    const Scenario back =
        parseScenario(scenarioToJson(original), "written", entry.path().parent_path());
    requireSameScenario(original, back);
    ++count;
  }
  CHECK(count >= 6);
}

TEST_CASE("Defaults: velocity zero, mass 1, target names T<k>", "[io]") {
  const Scenario sc = parseScenario(R"({"name": "d", "duration": 1, "step": 0.1, "alpha": 0,
    "beta": 0, "objects": [{"name": "X", "position": [0, 0, 0], "radius": 1,
    "target": {"center": [5, 0, 0], "radius": 1}, "convergence": 1}]})",
                                    "inline");
  CHECK(sc.objects[0].velocity == Eigen::Vector3d::Zero());
  CHECK(sc.objects[0].mass == 1.0);
  CHECK(sc.objects[0].target.name == "T1");
}

TEST_CASE("Schema 1 may be written 1.0, and 2 and 1.5 are refused", "[io][errors]") {
  auto with = [](const char* schema) {
    return std::string(R"({"schema": )") + schema +
           R"(, "name": "d", "duration": 1, "step": 0.1, "alpha": 0, "beta": 0,
      "objects": [{"name": "X", "position": [0, 0, 0], "radius": 1,
      "target": {"center": [5, 0, 0], "radius": 1}, "convergence": 1}]})";
  };
  CHECK(parseScenario(with("1.0"), "inline").name == "d");
  CHECK_THROWS_WITH(parseScenario(with("2"), "inline"),
                    Catch::Contains("expected 1 (the only schema version), got 2"));
  CHECK_THROWS_WITH(parseScenario(with("1.5"), "inline"),
                    Catch::Contains("expected 1 (the only schema version), got 1.5"));
}

TEST_CASE("Every bad scenario under tests/io/bad_scenarios gives its own message", "[io][errors]") {
  const auto dir = test::sourceDir() / "tests" / "io";
  std::filesystem::current_path(dir);
  int cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator("bad_scenarios")) {
    if (entry.path().extension() != ".json") continue;
    std::filesystem::path expectFile = entry.path();
    expectFile.replace_extension(".expect");
    std::string expected = test::readText(expectFile);
    REQUIRE(!expected.empty());
    expected.pop_back();  // the newline
    std::string got = "(no error)";
    try {
      // What `findpath simulate` checks before it runs: the file, the model with this machine's
      // memory, the trajectory's memory.
      const Scenario sc = loadScenario(entry.path());
      try {
        const Model model(sc, availableMemory());
        requireTrajectoryMemory(model, 1, 1, availableMemory());
      } catch (const ScenarioError& e) {
        throw e.inFile(entry.path().string());
      } catch (const MemoryError& e) {
        throw e.inFile(entry.path().string());
      }
    } catch (const ScenarioError& e) {
      got = e.what();
    } catch (const MemoryError& e) {
      got = e.what();
    }
    INFO(entry.path().string());
    INFO("expected: " << expected);
    // A '*' in the expected message stands for figures of this machine (its free memory).
    CHECK(test::globMatch(expected, got));
    ++cases;
  }
  CHECK(cases >= 28);
}

TEST_CASE("A missing file and a folder are named as such", "[io][errors]") {
  CHECK_THROWS_WITH(loadScenario("/nonexistent/x.json"),
                    "/nonexistent/x.json: cannot be opened (does it exist?)");
  CHECK_THROWS_WITH(loadScenario(test::sourceDir() / "assets"),
                    Catch::EndsWith("is a folder, expected a scenario file (.json)"));
}

TEST_CASE("The glob of the expected messages matches only what it says", "[io][errors]") {
  CHECK(test::globMatch("a*c", "abbbc"));
  CHECK(test::globMatch("objects[0].x: * left", "objects[0].x: 3 GiB left"));
  CHECK_FALSE(test::globMatch("a*c", "abbbd"));
  CHECK_FALSE(test::globMatch("abc", "abcd"));
  CHECK(test::globMatch("*", ""));
}

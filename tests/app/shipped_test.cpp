// Every scenario findpath ships runs to the verdict the README documents for it (its table
// "What the shipped scenarios do"): the exit code of simulate and of validate, arrival and
// contact in report.json. A scenario added to assets/scenarios/ without a row here fails.
#include <map>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace findpath::test;

namespace {

struct Verdict {
  int simulate;  // exit code: 0 no contact and all home, 1 contact or failure, 3 not all home
  int validate;  // the same under Bullet; -1: not run here (too long for the suite), see why
  const char* why;
  bool swarm = false;  // hundreds of objects or more
};

// Under the sanitizers (CI's second pass) the swarms took 16 minutes of the pass's 17 and run no
// code the small scenarios and the swarm tests do not: there they are left to the plain build.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

bool runHere(const std::string& name, const Verdict& v) {
  if (kSanitized && v.swarm) {
    WARN(name << ": a swarm, left to the plain build under the sanitizers");
    return false;
  }
  return true;
}

const std::map<std::string, Verdict>& table() {
  static const std::map<std::string, Verdict> t = {
      {"cube-swap", {0, 0, ""}},
      {"example1", {0, 0, ""}},
      {"example2", {0, 0, ""}},
      // The paper's admitted failure (section VIII): released head-on, both stall.
      {"head-on", {3, 3, ""}},
      {"lattice1000", {0, -1, "validate takes 30 s; simulate covers its verdict", true}},
      {"sphere-swap-800", {0, 0, "", true}},
      // RVO2-3D's rings under its limits (speed and acceleration 2): see the test below.
      // Bullet's run of it takes about 35 s since its control-change floor (bullet_engine.cpp);
      // it took a quarter of an hour before.
      {"sphere-swap-limited", {0, 0, "", true}},
      {"warehouse", {0, 0, ""}},
      {"window", {0, 0, ""}},
  };
  return t;
}

// Runs `command` on a shipped scenario, checks its exit code and verdict; returns its report.
nlohmann::json check(const std::string& name, const std::string& command, int expected) {
  const auto dir = freshDir(("findpath_shipped_" + command + "_" + name).c_str());
  const Result r = run(command + " assets/scenarios/" + name +
                       ".json -q --no-plots --trajectory none --out " + dir.string());
  INFO(command << " " << name << ": " << r.out << r.err);
  REQUIRE(r.code == expected);
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["all_arrived"] == (expected == 0));
  if (command == "validate") CHECK(report["collision_free"] == (expected != 1));
  return report;
}

}  // namespace

TEST_CASE("Every shipped scenario has a documented verdict", "[cli][shipped]") {
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(sourceDir() / "assets/scenarios")) {
    if (e.path().extension() != ".json") continue;
    ++files;
    INFO(e.path());
    CHECK(table().contains(e.path().stem().string()));
  }
  CHECK(files == static_cast<int>(table().size()));
}

TEST_CASE("Every shipped scenario simulates to its documented verdict", "[cli][shipped]") {
  for (const auto& [name, v] : table()) {
    if (runHere(name, v)) check(name, "simulate", v.simulate);
  }
}

TEST_CASE("Every shipped scenario validates to its documented verdict", "[cli][shipped]") {
  for (const auto& [name, v] : table()) {
    if (v.validate >= 0 && runHere(name, v)) check(name, "validate", v.validate);
  }
}

TEST_CASE("sphere-swap-limited: every vehicle home by 200 s within its limits, L never rising",
          "[cli][shipped][limits]") {
  if (kSanitized) {
    // 9 s here, many minutes under the sanitizers: there its first 40 s run (the crowd at its
    // top speed, braking as the rings close in, none home yet; 0.6 s plain), and braking_test.cpp's
    // crowds cover the rest of its code.
    const auto dir = madeDir("findpath_shipped_limited_short");
    const auto file = shortScenario("sphere-swap-limited", "40", dir);
    const Result r = run("simulate " + file.string() +
                         " -q --no-plots --trajectory none --out " + (dir / "out").string());
    INFO(r.out << r.err);
    REQUIRE(r.code == 3);
    const auto report = nlohmann::json::parse(readText(dir / "out" / "report.json"));
    CHECK(report["limits"]["held"] == true);
    CHECK(report["limits"]["saturated"].is_null());  // no object ever saturated
    CHECK(report["liapunov"]["monotone"] == true);
    CHECK(report["min_clearance"]["solid"]["value"].get<double>() > 0.0);
    return;
  }
  const auto report = check("sphere-swap-limited", "simulate", 0);
  CHECK(report["makespan"].get<double>() <= 200.0);
  CHECK(report["limits"]["held"] == true);
  CHECK(report["limits"]["saturated"].is_null());
  CHECK(report["liapunov"]["monotone"] == true);
  CHECK(report["limits"]["worst_speed"]["value"].get<double>() < 2.0);
  CHECK(report["limits"]["worst_acceleration"]["value"].get<double>() <= 2.0 * (1 + 1e-12));
  for (const auto& o : report["objects"]) {
    CHECK(o["max_speed"].get<double>() < 2.0);
    CHECK(o["max_acceleration"].get<double>() <= 2.0 * (1 + 1e-12));
  }
}

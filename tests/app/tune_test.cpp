// findpath tune, black box: it finds what it is asked for, says so honestly when it cannot, and
// gives the same answer for any --jobs.
#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace findpath::test;

namespace {

int lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// tune of Example 1 with these arguments, without plots, into dir.
Result tuneExample1(const std::string& args, const std::filesystem::path& dir) {
  return run("tune assets/scenarios/example1.json " + args + " --no-plots --out " + dir.string());
}

}  // namespace

TEST_CASE(
    "tune: Example 1's convergence parameters for the fastest arrival with a solid "
    "clearance of 2, the same for any --jobs",
    "[cli][tune]") {
  const auto dir = freshDir("findpath_cli_tune");
  const std::string common =
      "tune assets/scenarios/example1.json --vary convergence:A1=0.5:4 --vary "
      "convergence:A2=0.5:4 --vary convergence:A3=0.5:4 --require 'min_clearance_solid>=2' "
      "--budget 12 --no-plots --out ";
  const Result one = run(common + (dir / "one").string() + " --jobs 1");
  INFO(one.out << one.err);
  REQUIRE(one.code == 0);
  CHECK_THAT(one.out, Catch::Contains("12 evaluations"));
  CHECK_THAT(one.out, Catch::Contains("validate (Bullet) of tuned.json: collision-free"));
  const Result two = run(common + (dir / "two").string() + " --jobs 2");
  REQUIRE(two.code == 0);
  const std::string csv = readText(dir / "one" / "tune.csv");
  CHECK(csv == readText(dir / "two" / "tune.csv"));
  CHECK(lines(csv) == 13);  // the header and every evaluation
  const auto report = nlohmann::json::parse(readText(dir / "one" / "report.json"));
  REQUIRE(report["best"].is_object());
  CHECK(report["best"]["feasible"] == true);
  CHECK(report["evaluations"] == 12);
  // The tuned scenario loads as it is, and keeps what was required of it.
  const Result check = run("simulate " + (dir / "one" / "tuned.json").string() +
                           " -q --no-plots --trajectory none --out " + (dir / "check").string());
  REQUIRE(check.code == 0);
  const auto rep = nlohmann::json::parse(readText(dir / "check" / "report.json"));
  CHECK(rep["min_clearance"]["solid"]["value"].get<double>() >= 2.0);
  double slowest = 0.0;
  for (const auto& o : rep["objects"])
    slowest = std::max(slowest, o["time_to_target"].get<double>());
  CHECK(slowest == Approx(report["best"]["objective"].get<double>()));
}

TEST_CASE("tune: when no point meets the constraints it names the closest and exits 1",
          "[cli][tune]") {
  const auto dir = freshDir("findpath_cli_tune_none");
  const Result r =
      tuneExample1("--vary alpha=1:10 --require 'min_clearance_solid>=1000' --budget 4", dir);
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("no evaluation met the constraints; closest: alpha = "));
  CHECK_THAT(r.out, Catch::Contains("min_clearance_solid>=1000 missed by"));
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["best"].is_null());
  CHECK(report["closest"]["feasible"] == false);
}

TEST_CASE("tune: Ctrl-C keeps what was evaluated, writes the best so far and exits 130",
          "[cli][tune][interrupt]") {
  const auto dir = freshDir("findpath_cli_tune_interrupt");
  int polls = 0;
  const int status = interruptWhen(
      "tune assets/scenarios/example1.json --vary alpha=1:20 --vary beta=1:20 --budget 100000 "
      "--no-plots -q --out " +
          dir.string(),
      [&] { return ++polls > 40; });  // about a second in
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const std::string csv = readText(dir / "tune.csv");
  const int rows = lines(csv) - 1;
  CHECK(rows > 0);
  CHECK(rows < 100000);
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["interrupted"] == true);
  CHECK(report["evaluations"] == rows);
  CHECK(report["best"].is_object());
  CHECK(std::filesystem::exists(dir / "tuned.json"));
}

TEST_CASE("tune: --minimize makespan under a top-speed constraint gives the run's own makespan",
          "[cli][tune]") {
  const auto dir = freshDir("findpath_cli_tune_makespan");
  const Result r = tuneExample1(
      "--vary alpha=1:20 --minimize makespan --require collision_free --require "
      "'max_speed<=28' --budget 8",
      dir);
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const std::string csv = readText(dir / "tune.csv");
  CHECK_THAT(csv, Catch::StartsWith("evaluation,phase,alpha,objective:makespan,"
                                    "violation:collision_free,violation:max_speed<=28,"));
  CHECK_THAT(csv, Catch::Contains(",makespan,flowtime,max_speed,max_acceleration,"
                                  "liapunov_monotone,limits_held,saturated\n"));
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  REQUIRE(report["best"].is_object());
  // The tuned scenario's own run: its makespan is the objective, its top speed the bound's.
  const Result check = run("simulate " + (dir / "tuned.json").string() +
                           " -q --no-plots --trajectory none --out " + (dir / "check").string());
  REQUIRE(check.code == 0);
  const auto rep = nlohmann::json::parse(readText(dir / "check" / "report.json"));
  CHECK(rep["makespan"].get<double>() == Approx(report["best"]["objective"].get<double>()));
  double fastest = 0.0;
  for (const auto& o : rep["objects"]) fastest = std::max(fastest, o["max_speed"].get<double>());
  CHECK(fastest <= 28.0);
}

TEST_CASE("tune: --require certificate refuses a point whose L rose, and limits_held is a column",
          "[cli][tune][limits]") {
  // The printed controller (eq. 4-6) is not the gradient of L: along Example 1, L rises.
  const auto dir = freshDir("findpath_cli_tune_certificate");
  const Result r = tuneExample1(
      "--controller paper --vary alpha=2:12 --require certificate --require limits_held "
      "--budget 3 -q",
      dir);
  INFO(r.out << r.err);
  REQUIRE(r.code == 1);  // no evaluation met the constraints
  const std::vector<std::string> rows = csvRows(dir / "tune.csv");
  REQUIRE(rows.size() == 4);
  const std::vector<std::string> head = fields(rows[0]);
  auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  for (size_t k = 1; k < rows.size(); ++k) {
    const std::vector<std::string> row = fields(rows[k]);
    CHECK(row[column("liapunov_monotone")] == "false");
    CHECK(row[column("violation:certificate")] == "1");
    CHECK(row[column("feasible")] == "false");
    // No limit to break: held, nothing saturated.
    CHECK(row[column("violation:limits_held")] == "0");
    CHECK(row[column("limits_held")] == "true");
    CHECK(row[column("saturated")] == "0");
  }
  // The gradient controller's L never rises: the same constraint is met.
  const auto ok = freshDir("findpath_cli_tune_certificate_ok");
  const Result g = tuneExample1("--vary alpha=2:12 --require certificate --budget 3 -q", ok);
  INFO(g.out << g.err);
  CHECK(g.code == 0);
}

TEST_CASE("sweep and tune vary max_speed, and max_acceleration where there is a top speed",
          "[cli][sweep][limits]") {
  const auto dir = madeDir("findpath_cli_vary_limits");
  auto sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  sc["max_speed"] = 40.0;
  writeText(dir / "limited.json", sc.dump());
  const Result r = run("sweep " + (dir / "limited.json").string() +
                       " --vary max_speed=20,40 --vary max_acceleration=30,60 -q --no-plots --out " +
                       (dir / "sweep").string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const std::vector<std::string> rows = csvRows(dir / "sweep" / "sweep.csv");
  REQUIRE(rows.size() == 5);
  const std::vector<std::string> head = fields(rows[0]);
  const auto at = [&](const std::string& name) {
    return static_cast<size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  REQUIRE(at("limits_held") < head.size());
  // The parameters' columns are told from the outcomes of the same names.
  CHECK(head[1] == "limit:max_speed");
  CHECK(head[2] == "limit:max_acceleration");
  CHECK(std::count(head.begin(), head.end(), "max_speed") == 1);
  for (size_t k = 1; k < rows.size(); ++k) {
    const std::vector<std::string> row = fields(rows[k]);
    // Each run under its own limits: its top speed below the row's max_speed, its |u| within
    // the row's max_acceleration.
    const double top = std::stod(row[1]), most = std::stod(row[2]);
    CHECK(std::stod(row[at("max_speed")]) < top);
    CHECK(std::stod(row[at("max_control")]) <= most * (1 + 1e-12));
    CHECK(row[at("limits_held")] == "true");
  }
}

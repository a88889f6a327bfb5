// findpath simulate, black box: files, summary, failures.
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace findpath::test;

TEST_CASE("simulate writes trajectory.csv and report.json and prints a summary", "[cli]") {
  const auto dir = freshDir("findpath_cli_sim");
  const Result r = run("simulate assets/scenarios/example1.json --out " + dir.string());
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  CHECK_THAT(r.out,
             Catch::Contains("example1: rk4, gradient controller, point avoidance, 4000 steps"));
  CHECK_THAT(r.out, Catch::Contains("never rose"));
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["engine"] == "rk4");
  CHECK(report["objects"].size() == 3);
  const std::string csv = readText(dir / "trajectory.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 4001 * 3);

  const Result paper =
      run("simulate assets/scenarios/example1.json --controller paper -q --out " + dir.string());
  CHECK(paper.code == 0);
  CHECK(paper.out.empty());
  CHECK(nlohmann::json::parse(readText(dir / "report.json"))["controller"] == "paper");
}

TEST_CASE("An output folder that cannot be written exits 2 and names it", "[cli][errors]") {
  const Result r = run("simulate assets/scenarios/example1.json --out /proc/findpath/out");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("/proc/findpath/out: cannot create the output folder"));
}

TEST_CASE("A run that blows up exits 1 and keeps what it computed", "[cli][failure]") {
  const auto dir = freshDir("findpath_cli_fail");
  std::filesystem::create_directories(dir);
  std::string text = readText(scenarioPath("example1"));
  text.replace(text.find("\"step\": 0.01"), 12, "\"step\": 2.0");
  writeText(dir / "big_step.json", text);
  const Result r =
      run("simulate " + (dir / "big_step.json").string() + " --out " + (dir / "out").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("smaller step"));
  const auto report = nlohmann::json::parse(readText(dir / "out" / "report.json"));
  CHECK(report["completed"] == false);
  CHECK(report["failure"].is_string());
}

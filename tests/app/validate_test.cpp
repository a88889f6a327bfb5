// findpath validate, black box: verdicts, exit codes, several scenarios.
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace findpath::test;

TEST_CASE("validate: collision-free exits 0 with a verdict and the Bullet keys",
          "[cli][validate]") {
  const auto dir = freshDir("findpath_cli_validate");
  const Result r = run("validate assets/scenarios/example1.json --out " + dir.string());
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("collision-free: no contact in 40 s, and all 3 objects "
                                      "arrived (the last at t = 20."));
  CHECK_THAT(r.out, Catch::Contains("; closest: A1\u2013A3, 6.11 apart at t = 2.17 s"));
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["engine"] == "bullet");
  CHECK(report["collision_free"] == true);
  CHECK(report["contacts"].empty());
  for (const char* key : {"value", "a", "b", "t"})
    CHECK(report["bullet_min_clearance"].contains(key));
  CHECK(report["deviation_from_rk4"].get<double>() > 0.0);
  CHECK(report["step_bound"]["held"] == true);
  CHECK(report.contains("liapunov"));
  // Each state Bullet reached evaluated once, a sample's included; the reference's RK4 4 a step.
  CHECK(report["bullet_controller_evaluations"] == report["substeps"].get<long long>() + 1);
  CHECK(report["integration"]["controller_evaluations"] ==
        4 * report["integration"]["steps"].get<long long>() + 1);
}

TEST_CASE("validate: a contact exits 1 and says who touched whom", "[cli][validate]") {
  const auto dir = freshDir("findpath_cli_contact");
  const Result r =
      run("validate assets/scenarios/example1.json --controller paper --out " + dir.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::StartsWith("CONTACT: A2 touches A3 from t = "));
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["collision_free"] == false);
  CHECK(report["contacts"][0]["a"] == "A2");
  CHECK(report["contacts"][0]["max_depth"].get<double>() > 1.0);
}

TEST_CASE("validate: several scenarios give a line each and a table", "[cli][validate]") {
  const auto dir = freshDir("findpath_cli_many");
  const Result r =
      run("validate assets/scenarios/example1.json assets/scenarios/example2.json --out " +
          dir.string());
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("example1: collision-free"));
  CHECK_THAT(r.out, Catch::Contains("example2: collision-free"));
  CHECK_THAT(r.out, Catch::Contains("scenario        verdict"));
  CHECK(std::filesystem::exists(dir / "example1" / "report.json"));
  CHECK(std::filesystem::exists(dir / "example2" / "trajectory.csv"));
}

TEST_CASE("validate: the table's verdict is the run's, a stall's not collision-free",
          "[cli][validate]") {
  // A new user's report: head-on stalls (exit 3), and the table called it "collision-free".
  const std::string both = "assets/scenarios/head-on.json assets/scenarios/example1.json";
  const Result r = run("validate " + both + " --no-plots --trajectory none --out " +
                       freshDir("findpath_cli_many_stall").string());
  CHECK(r.code == 3);
  CHECK_THAT(lineWith(r.out, "head-on    "),
             Catch::StartsWith("head-on         NOT ARRIVED     0 "));
  CHECK_THAT(lineWith(r.out, "example1    "),
             Catch::StartsWith("example1        collision-free  0 "));
}

TEST_CASE("validate: every output folder is checked before any scenario runs",
          "[cli][validate][errors]") {
  const auto dir = freshDir("findpath_cli_many_folders");
  std::filesystem::create_directories(dir / "example2" / "report.json");
  CHECK_REFUSED("validate assets/scenarios/example1.json assets/scenarios/example2.json --out " +
                    dir.string(),
                "example2/report.json: is a folder where findpath writes a file");
  CHECK_FALSE(std::filesystem::exists(dir / "example1"));
}

TEST_CASE("validate: bad input exits 2", "[cli][validate][errors]") {
  CHECK_REFUSED(
      "validate assets/scenarios/example1.json --physics-step 0.003 --out "
      "/tmp/findpath_cli_bad_step",
      "--physics-step: expected a divisor of the scenario step");
  CHECK_REFUSED("validate tests/io/bad_scenarios/zero_step.json",
                "zero_step.json: step: expected a positive number, got 0");
  CHECK(run("validate").code == 2);
  CHECK(run("validate assets/scenarios/example1.json --physics-step -1").code == 2);
}

TEST_CASE("validate: two scenarios of one name do not overwrite each other", "[cli][validate]") {
  const auto dir = madeDir("findpath_cli_same_name");
  std::filesystem::copy_file(scenarioPath("example1"), dir / "copy.json");
  const Result r = run("validate assets/scenarios/example1.json '" + (dir / "copy.json").string() +
                       "' --no-plots --out " + (dir / "out").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("copy.json: name: \"example1\" is also the name of "
                                    "assets/scenarios/example1.json, whose outputs it would "
                                    "overwrite; expected distinct names"));
  // Found before anything ran: nothing is written (issue 26: the first ran and wrote first).
  CHECK(r.out.empty());
  CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("validate: every file is loaded and checked before any runs", "[cli][validate][errors]") {
  // Issue 26: good.json ran and wrote D/good/ before the bad second file was reported.
  const auto dir = freshDir("findpath_cli_validate_first");
  const Result r =
      run("validate assets/scenarios/example1.json tests/io/bad_scenarios/"
          "negative_radius.json tests/io/bad_scenarios/zero_step.json --out " +
          dir.string());
  CHECK(r.code == 2);
  CHECK(r.out.empty());
  // Each bad file is named, and nothing ran or was written.
  CHECK_THAT(r.err, Catch::Contains("negative_radius.json: objects[1].radius: expected a positive "
                                    "number, got -4"));
  CHECK_THAT(r.err, Catch::Contains("zero_step.json: step: expected a positive number, got 0"));
  CHECK_FALSE(std::filesystem::exists(dir));
}

TEST_CASE("validate: gyroscopic steering steers the Bullet run too: the head-on pair arrives",
          "[cli][validate][gyroscopic]") {
  const auto dir = freshDir("findpath_cli_gyroscopic");
  auto sc = nlohmann::json::parse(readText(scenarioPath("head-on")));
  const Result stalled =
      run("validate " + scenarioPath("head-on").string() + " -q --out " + (dir / "plain").string());
  CHECK(stalled.code == 3);
  sc["gyroscopic"] = 1.0;
  writeText(dir / "turned.json", sc.dump());
  const Result r =
      run("validate " + (dir / "turned.json").string() + " --out " + (dir / "out").string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out,
             Catch::StartsWith("collision-free: no contact in 40 s, and both objects arrived"));
  const auto report = nlohmann::json::parse(readText(dir / "out" / "report.json"));
  CHECK(report["gyroscopic"] == 1.0);
  CHECK(report["all_arrived"] == true);
}

TEST_CASE("validate: where the RK4 reference fails, the verdict, the table and report.json say so",
          "[cli][validate]") {
  // A new maintainer's report: Example 1 at a step of 0.5 s, where RK4 diverges at t = 12 s;
  // validate said collision-free and a deviation from RK4 of 393, with no word of the failure.
  const auto dir = madeDir("findpath_cli_reference_failed");
  auto sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  sc["step"] = 0.5;
  writeText(dir / "coarse.json", sc.dump());
  const Result r =
      run("validate " + (dir / "coarse.json").string() + " " + scenarioPath("example2").string() +
          " --no-plots --out " + (dir / "out").string());
  INFO(r.out << r.err);
  CHECK(r.code == 0);  // Bullet's run, the reported one, is collision-free and home
  CHECK_THAT(r.out, Catch::Contains("WARNING: the RK4 reference failed at t = 11.5 s (at t = 12 s "
                                    "the integration diverged"));
  CHECK_THAT(r.out, Catch::Contains("the deviation from RK4 covers only its first 11.5 s"));
  CHECK_THAT(r.out, Catch::Contains(" to 11.5 s"));  // the table's column
  const auto report = nlohmann::json::parse(readText(dir / "out" / "example1" / "report.json"));
  CHECK(report["judge"]["engine"] == "rk4");
  CHECK(report["judge"]["completed"] == false);
  CHECK(report["judge"]["reached"] == 11.5);
  CHECK_THAT(report["judge"]["failure"].get<std::string>(),
             Catch::StartsWith("at t = 12 s the integration diverged"));
  CHECK(report["judge"]["failure_kind"] == "diverged");
  CHECK(report["judge"]["failure_objects"].size() == 1);
  CHECK(report["failure_kind"].is_null());  // Bullet's run, reported, did not fail
  const auto fine = nlohmann::json::parse(readText(dir / "out" / "example2" / "report.json"));
  CHECK(fine["judge"]["completed"] == true);
  CHECK(fine["judge"]["failure"].is_null());
  CHECK(fine["judge"]["failure_kind"].is_null());
  CHECK(fine["judge"]["failure_objects"].is_null());
}

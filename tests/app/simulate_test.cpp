// findpath simulate, black box: files, summary, failures.
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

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
  CHECK(paper.code == 1);  // the printed controller lets A2 and A3 overlap
  CHECK(paper.out.empty());
  CHECK(nlohmann::json::parse(readText(dir / "report.json"))["controller"] == "paper");
}

TEST_CASE("An output folder that cannot be written exits 2 and names it", "[cli][errors]") {
  CHECK_REFUSED("simulate assets/scenarios/example1.json --out /proc/findpath/out",
                "/proc/findpath/out: cannot create the output folder");
}

TEST_CASE("A run that blows up exits 1 and keeps what it computed", "[cli][failure]") {
  const auto dir = freshDir("findpath_cli_fail");
  const auto big = scenarioWith("example1", "step", "2.0", dir, "big_step.json");
  const Result r = run("simulate " + big.string() + " --out " + (dir / "out").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("smaller step"));
  const auto report = nlohmann::json::parse(readText(dir / "out" / "report.json"));
  CHECK(report["completed"] == false);
  CHECK(report["failure"].is_string());
}

TEST_CASE("simulate: objects that stall are named, where and since when, and exit 3",
          "[cli][arrival]") {
  const auto dir = freshDir("findpath_cli_stall");
  const Result r = run("simulate assets/scenarios/head-on.json --out " + dir.string());
  CHECK(r.code == 3);
  // One verdict line: each object where it rests, since when and why, then the overlap check.
  CHECK_THAT(
      lineWith(r.out, "STALLED:"),
      Catch::Matches("  STALLED: 2 of 2 objects at rest outside their targets, "
                     "A1 at rest 66\\.1 from its target since t = [0-9.]+ s \\(a saddle of L\\); "
                     "A2 at rest 66\\.1 from its target since t = [0-9.]+ s \\(a saddle of L\\); "
                     "no overlap in 40 s; closest: .*"));
  // No path ratio of objects on their way (below 1) passed off as an average path.
  CHECK_THAT(lineWith(r.out, "vehicles:"),
             Catch::EndsWith("no path to compare with the straight line (no object arrived)"));
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["all_arrived"] == false);
  for (const auto& o : report["objects"]) {
    CHECK(o["arrived"] == false);
    REQUIRE(o["stalled"].is_object());
    CHECK(o["stalled"]["distance_to_target"].get<double>() == Approx(66.1).margin(0.1));
    CHECK(o["stalled"]["critical_point"] == "saddle");
    CHECK(o["stalled"]["t"].get<double>() > 5.0);
  }
  CHECK(report["stall_tolerance"]["time"] == 1.0);
  // Example 1 arrives: exit 0 and every object home.
  const Result home =
      run("simulate assets/scenarios/example1.json -q --no-plots --out " + (dir / "e1").string());
  CHECK(home.code == 0);
  const auto e1 = nlohmann::json::parse(readText(dir / "e1" / "report.json"));
  CHECK(e1["all_arrived"] == true);
  for (const auto& o : e1["objects"]) CHECK(o["stalled"].is_null());
}

TEST_CASE("simulate: an object still on its way at the end is not arrived, exit 3",
          "[cli][arrival]") {
  const auto dir = freshDir("findpath_cli_not_arrived");
  const Result r = run("simulate " + shortScenario("example1", "5", dir).string() +
                       " --no-plots --out " + (dir / "out").string());
  CHECK(r.code == 3);
  CHECK_THAT(r.out, Catch::Contains("not arrived in 5 s: 3 of 3 still moving, "));
  CHECK_THAT(r.out, Catch::Contains("A2: never inside its target; ends 64.2 from the target "
                                    "centre, not arrived"));
}

TEST_CASE(
    "simulate: L rising under the gradient controller says the step is too large, and "
    "the step it suggests holds",
    "[cli][liapunov]") {
  const auto dir = freshDir("findpath_cli_rise");
  const auto coarse = scenarioWith("example1", "step", "0.4", dir, "coarse.json");
  const Result r = run("simulate " + coarse.string() + " --out " + (dir / "out").string());
  CHECK_THAT(r.out, Catch::Contains("WARNING: L ROSE by up to "));
  CHECK_THAT(r.out, Catch::Contains("the step 0.4 s is too large for RK4 here; "));
  const auto report = nlohmann::json::parse(readText(dir / "out" / "report.json"));
  CHECK(report["liapunov"]["monotone"] == false);
  const double suggested = report["liapunov"]["suggested_step"].get<double>();
  CHECK(suggested < 0.4);
  // The page says so in amber.
  CHECK_THAT(readText(dir / "out" / "index.html"), Catch::Contains("class=\"verdict warning\""));
  // At the suggested step L falls throughout.
  const auto fine = scenarioWith("example1", "step", std::to_string(suggested), dir, "fine.json");
  REQUIRE(
      run("simulate " + fine.string() + " -q --no-plots --out " + (dir / "fine").string()).code !=
      2);
  const auto fineReport = nlohmann::json::parse(readText(dir / "fine" / "report.json"));
  INFO("suggested step " << suggested);
  CHECK(fineReport["liapunov"]["monotone"] == true);
}

TEST_CASE("simulate: no metric depends on --sample-every", "[cli][sampling]") {
  const auto dir = freshDir("findpath_cli_sampling");
  auto report = [&](const std::string& every) {
    REQUIRE(run("simulate assets/scenarios/example1.json -q --no-plots --sample-every " + every +
                " --out " + (dir / every).string())
                .code == 0);
    return nlohmann::json::parse(readText(dir / every / "report.json"));
  };
  const auto all = report("1"), seventh = report("7"), none = report("100000");
  for (const auto* r : {&seventh, &none}) {
    CHECK((*r)["min_clearance"] == all["min_clearance"]);
    CHECK((*r)["liapunov"] == all["liapunov"]);
    CHECK((*r)["objects"] == all["objects"]);
    CHECK((*r)["all_arrived"] == all["all_arrived"]);
  }
  CHECK(all["min_clearance"]["solid"]["a"] == "A1");
  CHECK(all["min_clearance"]["solid"]["b"] == "A3");
  CHECK(none["samples"] == 2);
  CHECK(all["samples"] == 4001);
}

TEST_CASE("simulate: one object has no pairs, and says so", "[cli]") {
  const auto dir = madeDir("findpath_cli_alone");
  writeText(dir / "alone.json", R"({"name": "alone", "duration": 20, "step": 0.01, "alpha": 1,
    "beta": 1, "objects": [{"name": "A1", "position": [0, 0, 0], "radius": 1,
    "target": {"center": [10, 0, 0], "radius": 1}, "convergence": 1}]})");
  const Result r =
      run("simulate " + (dir / "alone.json").string() + " --out " + (dir / "out").string());
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("closest (surface to surface): no pairs"));
  CHECK_THAT(r.out, Catch::Contains("closest: no pairs"));
  CHECK_THAT(r.out, !Catch::Contains("inf"));
  const auto report = nlohmann::json::parse(readText(dir / "out" / "report.json"));
  CHECK(report["min_clearance"]["solid"].is_null());
}

namespace {

// The shape an .npy file's header gives, and whether the file holds exactly that much data.
std::vector<long long> npyShape(const std::filesystem::path& file, bool& whole) {
  const std::string bytes = readText(file);
  const size_t open = bytes.find("'shape': (") + 10;
  std::vector<long long> shape;
  std::stringstream dims(bytes.substr(open, bytes.find(')', open) - open));
  std::string d;
  while (std::getline(dims, d, ',')) {
    if (d.find_first_not_of(' ') != std::string::npos) shape.push_back(std::stoll(d));
  }
  long long count = 8;
  for (long long s : shape) count *= s;
  whole = static_cast<long long>(bytes.size()) == 128 + count;
  return shape;
}

}  // namespace

TEST_CASE(
    "simulate and validate: SIGINT or SIGTERM ends the run at the step under way, keeps a "
    "trajectory that loads, says so in report.json and exits 130",
    "[cli][signal]") {
  const auto [command, sig] = GENERATE(table<std::string, int>(
      {{"simulate", SIGINT}, {"simulate", SIGTERM}, {"validate", SIGTERM}}));
  INFO(command << ", signal " << sig);
  const auto dir = freshDir("findpath_cli_run_int");
  // Sent once the run has started writing its samples.
  const int status = interruptWhen(
      command + " assets/scenarios/sphere-swap-800.json --trajectory npy --no-plots -q --out '" +
          dir.string() + "'",
      [&] { return std::filesystem::exists(dir / "trajectory.npy.part"); }, sig);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["interrupted"] == true);
  CHECK(report["completed"] == false);
  CHECK(report["reached"].get<double>() < 60.0);
  bool whole = false, timesWhole = false;
  const std::vector<long long> shape = npyShape(dir / "trajectory.npy", whole);
  const std::vector<long long> times = npyShape(dir / "time.npy", timesWhole);
  CHECK(whole);
  CHECK(timesWhole);
  REQUIRE(shape.size() == 3);
  CHECK(shape[0] == report["samples"].get<long long>());
  CHECK(shape[1] == 800);
  CHECK(times == std::vector<long long>{shape[0]});
  CHECK_FALSE(std::filesystem::exists(dir / "trajectory.npy.part"));
  CHECK_FALSE(std::filesystem::exists(dir / "time.npy.part"));
}

TEST_CASE("simulate --trajectory auto: CSV up to a million rows, .npy beyond",
          "[cli][trajectory]") {
  // Issue 26: exactly 1,000,000 rows went to .npy (the count was an upper bound, 2 too many).
  // Ten objects far apart, 99,999 steps: step 0 and every step, 10 rows each.
  const auto dir = madeDir("findpath_cli_auto_rows");
  std::string objects;
  for (int i = 0; i < 10; ++i) {
    const std::string y = std::to_string(100 * i);
    objects += std::string(i ? "," : "") + "{\"name\": \"A" + std::to_string(i + 1) +
               "\", \"position\": [0, " + y + ", 0], \"radius\": 1, \"target\": {\"center\": [5, " +
               y + ", 0], \"radius\": 2}, \"convergence\": 1}";
  }
  auto scenario = [&](const std::string& duration) {
    const auto file = dir / ("rows-" + duration + ".json");
    writeText(file, "{\"name\": \"rows\", \"duration\": " + duration +
                        ", \"step\": 0.01, \"alpha\": 0, \"beta\": 0, \"objects\": [" + objects +
                        "]}");
    return file.string();
  };
  const Result million =
      run("simulate " + scenario("999.99") + " -q --no-plots --out " + (dir / "million").string());
  REQUIRE(million.code == 0);
  CHECK(std::filesystem::exists(dir / "million" / "trajectory.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "million" / "trajectory.npy"));
  CHECK(csvRows(dir / "million" / "trajectory.csv").size() == 1 + 1'000'000u);
  std::filesystem::remove_all(dir / "million");
  const Result more =
      run("simulate " + scenario("1000") + " -q --no-plots --out " + (dir / "more").string());
  REQUIRE(more.code == 0);
  CHECK(std::filesystem::exists(dir / "more" / "trajectory.npy"));
  CHECK_FALSE(std::filesystem::exists(dir / "more" / "trajectory.csv"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("simulate: a failed run says what happened and what would help", "[cli][failure]") {
  // Issue 26: head-on under the printed controller said "try a smaller step than 0.01 s", where
  // 0.001 s and the adaptive integrator fail at the same t = 0.88 s; and the adaptive message
  // said "try a smaller step" after saying its step fell below 1e-12 s.
  const auto dir = madeDir("findpath_cli_failure_advice");
  nlohmann::json sc = nlohmann::json::parse(readText(scenarioPath("head-on")));
  sc["step"] = 0.001;
  writeText(dir / "fine.json", sc.dump());
  sc["integrator"] = "adaptive";
  writeText(dir / "adaptive.json", sc.dump());
  for (const char* file : {"fine.json", "adaptive.json"}) {
    INFO(file);
    const Result r = run("simulate " + (dir / file).string() +
                         " --controller paper -q --no-plots --out " + (dir / "out").string());
    CHECK(r.code == 1);
    CHECK_THAT(r.err, Catch::Contains("A1 entered the avoided sphere of object A2"));
    CHECK_THAT(r.err, Catch::Contains("try --controller gradient: the printed controller (eq. "
                                      "4-6) is not the gradient of L and can leave D(L) whatever "
                                      "the step"));
    if (std::string(file) == "adaptive.json") CHECK_THAT(r.err, !Catch::Contains("smaller"));
  }
}

TEST_CASE("simulate and validate: a start that cannot brake is refused, naming the pair",
          "[cli][failure][limits]") {
  // The dense rings start under limits 2/2 used to fail at t = 0.74 s, 62 objects saturated: no
  // control within max_acceleration could keep them apart. Now the avoidance counts braking
  // distances and a crowd that can brake stays safe (braking_test.cpp); a start that cannot is
  // refused before anything runs. Here two objects meet head-on at 1.9 units/s with 0.01 units/s^2
  // to brake with: each needs 200.556 to stop.
  const auto dir = madeDir("findpath_cli_unbrakeable");
  nlohmann::json sc = nlohmann::json::parse(readText(scenarioPath("head-on")));
  sc["integrator"] = "adaptive";
  sc["max_speed"] = 2.0;
  sc["max_acceleration"] = 0.01;
  sc["objects"][0]["velocity"] = {1.9, 0.0, 0.0};
  sc["objects"][1]["velocity"] = {-1.9, 0.0, 0.0};
  writeText(dir / "limited.json", sc.dump());
  for (const char* command : {"simulate", "validate"}) {
    INFO(command);
    const Result r = run(std::string(command) + " " + (dir / "limited.json").string() +
                         " --no-plots --out " + (dir / command).string());
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("limited.json: objects[0].velocity: A1 cannot brake clear "
                                      "of object A2: their gap is"));
    CHECK_THAT(r.err, Catch::Contains("A1 stops within 200.556 and A2 within 200.556"));
    CHECK_FALSE(std::filesystem::exists(dir / command / "report.json"));
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("simulate into a used folder leaves nothing of the earlier run beside its own",
          "[cli][errors]") {
  // A new user's report: the second run's report.json said gradient, while index.html and
  // plots/ still showed the first (paper, with an overlap) and its trajectory.csv stayed beside
  // the new trajectory.npy.
  const auto dir = freshDir("findpath_cli_reused");
  REQUIRE(run("simulate assets/scenarios/example1.json --controller paper -q --out " + dir.string())
              .code == 1);
  REQUIRE(std::filesystem::exists(dir / "trajectory.csv"));
  REQUIRE(std::filesystem::exists(dir / "plots" / "controls.png"));  // gnuplot drew them
  REQUIRE(std::filesystem::exists(dir / "replay" / "data.js"));      // the page's replay
  writeText(dir / "notes.txt", "mine\n");                            // not findpath's: kept
  REQUIRE(run("simulate assets/scenarios/example1.json -q --no-plots --trajectory npy --out " +
              dir.string())
              .code == 0);
  CHECK(std::filesystem::exists(dir / "report.json"));
  CHECK(std::filesystem::exists(dir / "trajectory.npy"));
  CHECK_FALSE(std::filesystem::exists(dir / "trajectory.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "index.html"));
  CHECK_FALSE(std::filesystem::exists(dir / "plots"));
  CHECK_FALSE(std::filesystem::exists(dir / "replay"));
  CHECK(readText(dir / "notes.txt") == "mine\n");
  // A page of that name that findpath did not write is the user's: kept (--out . in a site).
  const auto site = madeDir("findpath_cli_reused_site");
  writeText(site / "index.html", "<html><title>my site</title></html>\n");
  REQUIRE(
      run("simulate assets/scenarios/example1.json -q --no-plots --out " + site.string()).code ==
      0);
  CHECK(readText(site / "index.html") == "<html><title>my site</title></html>\n");
}

TEST_CASE("simulate refuses, before it runs, a folder where its report.json would go",
          "[cli][errors]") {
  // A new user's report: the whole run went to trajectory.csv, then report.json could not
  // replace a folder of that name: exit 2 and a half-written output.
  const auto dir = freshDir("findpath_cli_report_folder");
  std::filesystem::create_directories(dir / "report.json");
  CHECK_REFUSED("simulate assets/scenarios/example1.json --no-plots --out " + dir.string(),
                "report.json: is a folder where findpath writes a file; expected it moved "
                "away, or another --out");
  CHECK_FALSE(std::filesystem::exists(dir / "trajectory.csv"));
  // A file where the plots folder goes would skip the plots at the end, after the whole run.
  std::filesystem::remove(dir / "report.json");
  writeText(dir / "plots", "mine\n");
  CHECK_REFUSED("simulate assets/scenarios/example1.json --out " + dir.string(),
                "plots: is a file where findpath writes its plots folder; expected it moved "
                "away, --no-plots, or another --out");
  CHECK(run("simulate assets/scenarios/example1.json -q --no-plots --out " + dir.string()).code ==
        0);
  CHECK(readText(dir / "plots") == "mine\n");
}

namespace {

// `sc` written as dir/NAME.json and simulated into dir/NAME.
Result simulateAs(const std::filesystem::path& dir, const std::string& name,
                  const nlohmann::json& sc) {
  writeText(dir / (name + ".json"), sc.dump());
  return run("simulate " + (dir / (name + ".json")).string() + " --no-plots --out " +
             (dir / name).string());
}

}  // namespace

TEST_CASE("simulate: an object that starts at its target centre has no path ratio",
          "[cli][arrival]") {
  const auto dir = madeDir("findpath_cli_home");
  auto sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  auto startHome = [&](int i) {
    sc["objects"][i]["position"] = sc["objects"][i]["target"]["center"];
    sc["objects"][i]["velocity"] = {0, 0, 0};
  };
  // A1 at home: its straight line is 0 long, so no ratio, and the average is of A2 and A3.
  startHome(0);
  const Result one = simulateAs(dir, "one", sc);
  REQUIRE(one.code == 0);
  CHECK_THAT(lineWith(one.out, "vehicles:"),
             Catch::Matches(".*, paths 1\\.[0-9]+ times the straight line on average \\(of the 3 "
                            "that arrived, leaving out 1 that started at its target centre\\);.*"));
  const auto report = nlohmann::json::parse(readText(dir / "one" / "report.json"));
  CHECK(report["objects"][0]["path_ratio"].is_null());
  CHECK(report["objects"][0]["path_length"].get<double>() > 0.0);
  for (int i : {1, 2}) CHECK(report["objects"][i]["path_ratio"].get<double>() >= 1.0);
  // Every object at home: no average at all, rather than 0.
  startHome(1), startHome(2);
  const Result all = simulateAs(dir, "all", sc);
  REQUIRE(all.code == 0);
  CHECK_THAT(lineWith(all.out, "vehicles:"),
             Catch::Contains("no path to compare with the straight line (every object that "
                             "arrived started at its target centre)"));
  const auto allReport = nlohmann::json::parse(readText(dir / "all" / "report.json"));
  for (const auto& o : allReport["objects"]) CHECK(o["path_ratio"].is_null());
}

TEST_CASE("simulate: the verdict counts one object as one, and two as both", "[cli][arrival]") {
  const auto dir = madeDir("findpath_cli_counts");
  auto sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  sc["objects"].erase(2);
  const Result two = simulateAs(dir, "two", sc);
  REQUIRE(two.code == 0);
  CHECK_THAT(two.out,
             Catch::Contains("no overlap in 40 s, and both objects arrived (the last at "));
  sc["objects"].erase(1);
  const Result one = simulateAs(dir, "one", sc);
  REQUIRE(one.code == 0);
  CHECK_THAT(one.out, Catch::Contains("no overlap in 40 s, and the object arrived (at t = "));
}

TEST_CASE("simulate: report.json gives times on the step grid as the grid reads", "[cli]") {
  // A1 arrives at step 2024 of 0.01 s, which as a double product is 20.240000000000002.
  const auto dir = freshDir("findpath_cli_grid_times");
  REQUIRE(run("simulate assets/scenarios/example1.json -q --no-plots --out " + dir.string()).code ==
          0);
  const std::string text = readText(dir / "report.json");
  CHECK_THAT(text, Catch::Contains("\"time_to_target\": 20.24,"));
  CHECK_THAT(text, Catch::Contains("\"makespan\": 20.24,"));
  CHECK_THAT(text, Catch::Contains("\"flowtime\": 59.77,"));
  // No time in it has the tail of a rounding error.
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (!Catch::Matches(" *\"(t|time_to_target|makespan|flowtime|reached)\": .*").match(line))
      continue;
    INFO(line);
    CHECK(line.find("0000000") == std::string::npos);
    CHECK(line.find("9999999") == std::string::npos);
  }
}

TEST_CASE("simulate: limits that held up to a failure do not read as held by the run",
          "[cli][limits]") {
  // Example 1 under a top speed of 10 at a step of 0.05 s: RK4 carries A3 past it at 0.15 s.
  const auto dir = madeDir("findpath_cli_held_until");
  auto sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  sc["max_speed"] = 10.0;
  sc["step"] = 0.05;
  const Result r = simulateAs(dir, "fast", sc);
  REQUIRE(r.code == 1);
  CHECK_THAT(r.out, Catch::Contains("RUN FAILED: at t = 0.15 s the speed of A3 reached"));
  CHECK_THAT(lineWith(r.out, "limits:"),
             Catch::Contains("limits: max_speed 10: held up to t = 0.1 s, where the run failed"));
  // The failure, whole, in report.json: its kind and the object it concerns.
  const auto report = nlohmann::json::parse(readText(dir / "fast" / "report.json"));
  CHECK(report["failure_kind"] == "left_domain");
  CHECK(report["failure_objects"] == nlohmann::json::array({"A3"}));
  CHECK_THAT(report["failure"].get<std::string>(), Catch::StartsWith("at t = 0.15 s the speed"));
}

TEST_CASE("simulate: a certificate residual far above 1 is a warning, with where it is",
          "[cli][limits]") {
  // A new user's report: a start just under the top speed gave a residual of 2.4e3 and no word.
  // Example 1 under a top speed of 3, its objects released at 2.99: at a step of 0.01 s L's
  // differences over the samples miss the barrier's rate; at 0.001 s they follow it.
  const auto dir = madeDir("findpath_cli_residual");
  auto sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  sc["max_speed"] = 3.0;
  sc["duration"] = 2.0;
  for (auto& o : sc["objects"]) {
    const double x = o["velocity"][0], y = o["velocity"][1], z = o["velocity"][2];
    const double norm = std::sqrt(x * x + y * y + z * z);
    o["velocity"] = {2.99 * x / norm, 2.99 * y / norm, 2.99 * z / norm};
  }
  const Result coarse = simulateAs(dir, "coarse", sc);
  INFO(coarse.out << coarse.err);
  const auto report = nlohmann::json::parse(readText(dir / "coarse" / "report.json"));
  const double residual = report["liapunov"]["certificate_residual"];
  REQUIRE(residual > 1.0);
  CHECK(report["liapunov"]["certificate_residual_at"] == 0.01);
  CHECK_THAT(lineWith(coarse.out, "warning: certificate residual"),
             Catch::Contains("at t = 0.01 s: L's rate over the samples there is not the "
                             "dissipation the controller gives"));
  sc["step"] = 0.001;
  const Result fine = simulateAs(dir, "fine", sc);
  INFO(fine.out << fine.err);
  const auto fineReport = nlohmann::json::parse(readText(dir / "fine" / "report.json"));
  CHECK(fineReport["liapunov"]["certificate_residual"].get<double>() < 1.0);
  CHECK_THAT(fine.out, !Catch::Contains("warning: certificate residual"));
}

TEST_CASE(
    "simulate writes the page's 3D replay from its trajectory, and says why where it wrote none",
    "[cli][page]") {
  const auto dir = freshDir("findpath_cli_replay");
  REQUIRE(run("simulate assets/scenarios/example1.json -q --out " + (dir / "csv").string()).code ==
          0);
  for (const char* f : {"three.min.js", "OrbitControls.js", "replay.js", "data.js"})
    CHECK(std::filesystem::file_size(dir / "csv" / "replay" / f) > 0);
  CHECK_THAT(readText(dir / "csv" / "index.html"),
             Catch::Contains("4001 samples; positions quantized to steps of"));
  REQUIRE(run("simulate assets/scenarios/example1.json -q --trajectory none --out " +
              (dir / "none").string())
              .code == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "none" / "replay"));
  CHECK_THAT(readText(dir / "none" / "index.html"),
             Catch::Contains("No 3D replay: the run wrote no trajectory (--trajectory none)."));
  std::filesystem::remove_all(dir);
}

TEST_CASE("simulate: the page says what the run asked of the vehicles, and whether limits held",
          "[cli][page][limits]") {
  // Issue 38: the page, the poster and render's console showed no limits, makespan or flowtime.
  const auto dir = madeDir("findpath_cli_page_vehicles");
  auto sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  sc["max_speed"] = 40.0;
  writeText(dir / "limited.json", sc.dump());
  const Result r = run("simulate " + (dir / "limited.json").string() + " -q --out " +
                       (dir / "out").string());
  REQUIRE(r.code == 0);
  const std::string page = readText(dir / "out" / "index.html");
  CHECK_THAT(page, Catch::Contains("<dt>vehicles</dt><dd>top speed "));
  CHECK_THAT(page, Catch::Contains("; makespan 20.24 s, flowtime "));
  CHECK_THAT(page, Catch::Contains("<dt>limits</dt><dd>max_speed 40: held</dd>"));
  // Without limits the page has no limits line, and still the vehicles'.
  REQUIRE(run("simulate assets/scenarios/example1.json -q --out " + (dir / "free").string()).code ==
          0);
  const std::string free = readText(dir / "free" / "index.html");
  CHECK_THAT(free, Catch::Contains("<dt>vehicles</dt>"));
  CHECK_THAT(free, !Catch::Contains("<dt>limits</dt>"));
}

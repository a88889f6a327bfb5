// Results out: the CSV layout, the report's keys, and atomic writes.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

using namespace findpath;

TEST_CASE("trajectory.csv has a header and one row per sample and object", "[io][results]") {
  const Model m(loadScenario(test::scenarioPath("example1")));
  const Trajectory tr = runRk4(m, {100});
  const std::string csv = trajectoryCsv(m, tr);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  CHECK(line == "t,object,x,y,z,vx,vy,vz,ux,uy,uz");
  int rows = 0;
  std::string first;
  while (std::getline(in, line)) {
    if (rows == 0) first = line;
    ++rows;
  }
  CHECK(rows == tr.samples() * 3);
  CHECK(tr.samples() == 41);
  CHECK_THAT(first, Catch::StartsWith("0,A1,200,90,200,5,5,2,"));
  // Numbers read back to the same doubles.
  const std::string lastX = csv.substr(csv.rfind("\n40,A3,") + 7);
  CHECK(std::stod(lastX.substr(0, lastX.find(','))) == tr.position(tr.samples() - 1)(2, 0));
}

TEST_CASE("report.json holds the keys of simulate", "[io][results]") {
  const Model m(loadScenario(test::scenarioPath("example2")));
  const Trajectory tr = runRk4(m, {10});
  const Report rep = analyse(m, tr);
  RunInfo info;
  info.scenario = "example2";
  info.engine = "rk4";
  info.end = 40.0;
  const auto doc = nlohmann::json::parse(reportJson(m, rep, info));
  CHECK(doc["scenario"] == "example2");
  CHECK(doc["engine"] == "rk4");
  CHECK(doc["controller"] == "gradient");
  CHECK(doc["avoidance"] == "point");
  CHECK(doc["duration"] == 40.0);
  CHECK(doc["step"] == 0.01);
  REQUIRE(doc["objects"].size() == 3);
  CHECK(doc["objects"][1]["name"] == "A2");
  CHECK(doc["objects"][1]["final_position"].size() == 3);
  CHECK(doc["objects"][1]["time_to_target"].is_number());
  for (const char* sense : {"point", "solid"}) {
    for (const char* key : {"value", "a", "b", "t"})
      CHECK(doc["min_clearance"][sense].contains(key));
  }
  for (const char* key : {"initial", "final", "monotone", "max_increase", "certificate_residual"}) {
    CHECK(doc["liapunov"].contains(key));
  }
  CHECK(doc["liapunov"]["monotone"] == true);
  CHECK(doc["objects"][1]["limits"]["max_speed"].is_null());
  CHECK(doc["objects"][1]["limits"]["max_acceleration"].is_null());
}

TEST_CASE("report.json gives each object the limits it was given beside what it reached",
          "[io][results][limits]") {
  // A new user's report: with per-object limits, report.json said "per object" and no value.
  Scenario sc = loadScenario(test::scenarioPath("example2"));
  for (ObjectSpec& o : sc.objects) o.velocity = Eigen::Vector3d::Zero();
  // (An acceleration limit needs a top speed: A2 has neither.)
  sc.objects[0].maxSpeed = 1.5;
  sc.objects[0].maxAcceleration = 20.0;
  sc.objects[2].maxSpeed = 8.0;
  sc.objects[2].maxAcceleration = 5.0;
  const Model m(sc);
  const Trajectory tr = runRk4(m, {10});
  RunInfo info;
  info.scenario = "example2";
  info.engine = "rk4";
  const auto doc = nlohmann::json::parse(reportJson(m, analyse(m, tr), info));
  CHECK(doc["limits"]["max_speed"] == "per object");
  const auto& objects = doc["objects"];
  CHECK(objects[0]["limits"]["max_speed"] == 1.5);
  CHECK(objects[0]["limits"]["max_acceleration"] == 20.0);
  CHECK(objects[1]["limits"]["max_speed"].is_null());
  CHECK(objects[2]["limits"]["max_acceleration"] == 5.0);
  CHECK(objects[0]["max_speed"].get<double>() < 1.5);  // what it reached, below its limit
}

TEST_CASE("Files are written whole, through a temporary that does not stay", "[io][results]") {
  const auto dir = std::filesystem::temp_directory_path() / "findpath_results_test";
  std::filesystem::remove_all(dir);
  prepareOutputDir(dir / "a" / "b");
  writeFileAtomic(dir / "a" / "b" / "x.txt", "hello\n");
  CHECK(test::readText(dir / "a" / "b" / "x.txt") == "hello\n");
  writeFileAtomic(dir / "a" / "b" / "x.txt", "again\n");
  CHECK(test::readText(dir / "a" / "b" / "x.txt") == "again\n");
  CHECK_FALSE(std::filesystem::exists(dir / "a" / "b" / "x.txt.part"));
  // A folder where the file should go cannot be replaced: an OutputError naming it.
  std::filesystem::create_directories(dir / "taken");
  CHECK_THROWS_AS(writeFileAtomic(dir / "taken", "x"), OutputError);
  CHECK_THROWS_AS(prepareOutputDir("/proc/findpath"), OutputError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("Example 1's trajectory.csv is pinned by its hash", "[io][determinism]") {
  const Model m(loadScenario(test::scenarioPath("example1")));
  ThreadPool two(2);
  const std::string csv = trajectoryCsv(m, runRk4(m, {1, &two}));
  // FNV-1a, 64 bits, of the whole file. It changes with the controller's arithmetic (order of the
  // sums, vector width: FINDPATH_ARCH), the compiler or its flags (-ffp-contract), RK4, and the
  // CSV's number format; not with the thread count or the run. Update it only for such a change,
  // and say which in the commit.
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : csv) h = (h ^ c) * 0x100000001b3ULL;
  CHECK(csv.size() == 2275478u);
  CHECK(h == 0x3aa00a943f3544e5ULL);
}

// findpath sweep, black box: the study of section VII, determinism, resume, interruption.
#include <charconv>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <map>

#include "cli_support.hpp"

using namespace findpath::test;

TEST_CASE("sweep: larger convergence parameters slow an object down, as section VII says",
          "[cli][sweep]") {
  const auto dir = freshDir("findpath_cli_sweep_conv");
  const Result r =
      run("sweep assets/scenarios/example1.json --vary convergence:A2=4,5,6,7,8,10 -q --out " +
          dir.string());
  REQUIRE(r.code == 0);
  const auto rows = csvRows(dir / "sweep.csv");
  REQUIRE(rows.size() == 7);
  const auto head = fields(rows[0]);
  REQUIRE(head[1] == "convergence:A2");
  REQUIRE(head[3] == "time_to_target:A2");
  double previous = 0;
  for (size_t k = 1; k < rows.size(); ++k) {
    const double t = std::stod(fields(rows[k])[3]);
    INFO("convergence " << fields(rows[k])[1] << ": A2 reaches its target at " << t << " s");
    CHECK(t > previous);
    previous = t;
  }
  for (const char* plot :
       {"max_time_to_target_vs_convergence_A2.png", "time_to_target_vs_convergence_A2.png",
        "min_clearance_solid_vs_convergence_A2.png"}) {
    CHECK(std::filesystem::file_size(dir / "plots" / plot) > 5000);
  }
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["interrupted"] == false);
  CHECK(report["runs"] == 6);
  CHECK(report["rows"] == 6);
  CHECK(report["vary"][0]["name"] == "convergence:A2");
}

TEST_CASE("sweep: a row is exactly the single run with its parameters", "[cli][sweep]") {
  const auto dir = freshDir("findpath_cli_sweep_rows");
  REQUIRE(run("sweep assets/scenarios/example1.json --vary beta=3,6 -q --no-plots --out " +
              dir.string())
              .code == 0);
  const auto row = fields(csvRows(dir / "sweep.csv")[2]);  // beta = 6: Example 1 itself
  REQUIRE(row[1] == "6");
  REQUIRE(run("simulate assets/scenarios/example1.json -q --no-plots --out " +
              (dir / "single").string())
              .code == 0);
  const auto rep = nlohmann::json::parse(readText(dir / "single" / "report.json"));
  auto shortest = [](double v) {
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
  };
  for (int i = 0; i < 3; ++i)
    CHECK(row[2 + i] == shortest(rep["objects"][i]["time_to_target"].get<double>()));
  CHECK(row[6] == shortest(rep["min_clearance"]["point"]["value"].get<double>()));
  CHECK(row[7] == shortest(rep["min_clearance"]["solid"]["value"].get<double>()));
  CHECK(row[8] == "true");
  CHECK(row[11] == "true");
}

TEST_CASE("sweep: one job or two give the same CSV, and a cut-short sweep resumes",
          "[cli][sweep]") {
  const auto one = freshDir("findpath_cli_sweep_j1"), two = freshDir("findpath_cli_sweep_j2");
  const std::string vary = " --vary alpha=3,6 --vary convergence:A1=4,5,6 -q --no-plots --out ";
  REQUIRE(run("sweep assets/scenarios/example2.json --jobs 1" + vary + one.string()).code == 0);
  REQUIRE(run("sweep assets/scenarios/example2.json --jobs 2" + vary + two.string()).code == 0);
  const std::string full = readText(one / "sweep.csv");
  CHECK(csvRows(one / "sweep.csv").size() == 7);
  CHECK(readText(two / "sweep.csv") == full);
  // Keep the header and two rows, as an interrupted sweep leaves them; the rerun adds the rest.
  const auto rows = csvRows(one / "sweep.csv");
  writeText(one / "sweep.csv", rows[0] + "\n" + rows[1] + "\n" + rows[4] + "\n");
  const Result again =
      run("sweep assets/scenarios/example2.json --jobs 2" +
          std::string(" --vary alpha=3,6 --vary convergence:A1=4,5,6 --no-plots --out ") +
          one.string());
  CHECK(again.code == 0);
  CHECK_THAT(again.out, Catch::Contains("4 runs in"));
  CHECK_THAT(again.out, Catch::Contains("(2 kept from before)"));
  CHECK(readText(one / "sweep.csv") == full);
  // Another sweep's CSV is not mixed in.
  CHECK_REFUSED("sweep assets/scenarios/example2.json --vary beta=1,2 -q --out " + one.string(),
                "holds a sweep of another set-up (--vary was alpha=3,6 "
                "convergence:A1=4,5,6 and is beta=1,2 now)");
}

TEST_CASE("sweep: SIGINT or SIGTERM keeps the finished runs' rows and exits 130",
          "[cli][sweep][signal]") {
  const Stop stop = GENERATE(from_range(everyStop()));
  INFO(stop);
  const auto dir = madeDir("findpath_cli_sweep_int");
  // Interrupted once some rows are in.
  const int status = interruptWhen(
      "sweep assets/scenarios/example1.json --jobs 1 --no-plots -q --vary beta=1,2,3,4,5,6,7,8 "
      "--vary convergence:A3=2,3,4,5,6,7,8,9,10,11 --out '" +
          dir.string() + "'",
      [&] {
        return std::filesystem::exists(dir / "sweep.csv") && csvRows(dir / "sweep.csv").size() >= 4;
      },
      stop);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const size_t kept = csvRows(dir / "sweep.csv").size() - 1;
  INFO(kept << " of 80 rows kept");
  CHECK(kept >= 3);
  CHECK(kept < 80);
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["interrupted"] == true);
  CHECK(report["runs"] == 80);
  CHECK(report["rows"] == kept);
}

TEST_CASE("sweep and tune: a signal stops the run under way, however long, and exits 130",
          "[cli][sweep][tune][signal]") {
  // A new user's report: a sweep or tune of long runs ignored Ctrl-C until the runs under way
  // ended, minutes later. Example 1 over 8000 s runs for about a minute here, RK4 and Bullet.
  const Stop stop = GENERATE(from_range(everyStop()));
  const bool sweep = GENERATE(true, false);
  INFO(stop << (sweep ? ", sweep" : ", tune"));
  const auto dir = freshDir("findpath_cli_study_long");
  const auto scenario = shortScenario("example1", "8000", dir);
  const auto out = dir / "out";
  const std::string args = (sweep ? "sweep '" + scenario.string() + "' --vary beta=1,2"
                                  : "tune '" + scenario.string() + "' --vary beta=1:6 --budget 2") +
                           " --jobs 1 --no-plots -q --out '" + out.string() + "'";
  const auto start = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point signalled;
  const int status = interruptWhen(
      args,
      [&] {
        signalled = std::chrono::steady_clock::now();
        return signalled - start > std::chrono::milliseconds(1000);
      },
      stop);
  const double after =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  INFO("exited " << after << " s after the signal");
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(after < 5.0);
  const auto report = nlohmann::json::parse(readText(out / "report.json"));
  CHECK(report["interrupted"] == true);
  if (sweep) {
    CHECK(report["rows"] == 0);  // the run stopped gives no row
    CHECK(csvRows(out / "sweep.csv").size() == 1u);
  } else {
    CHECK(report["evaluations"] == 0);
    CHECK(report["best"].is_null());
    CHECK_FALSE(std::filesystem::exists(out / "best"));
  }
}

TEST_CASE("sweep: a finished run's row is on disk within a second, even if findpath is killed",
          "[cli][sweep][signal]") {
  // Issue 26: rows were written only when a later row came, so SIGKILL after three fast runs,
  // during a long fourth, kept the header alone. Here the first three runs fail at their first
  // step (a gyroscopic gain that sends the state to infinity), the fourth takes seconds.
  const auto dir = freshDir("findpath_cli_sweep_kill");
  const auto scenario = shortScenario("example1", "8000", dir);
  const auto start = std::chrono::steady_clock::now();
  const int status = interruptWhen(
      "sweep '" + scenario.string() +
          "' --jobs 1 --no-plots -q --vary gyroscopic=1e40,2e40,3e40,0 --out '" +
          (dir / "out").string() + "'",
      [&] { return std::chrono::steady_clock::now() - start > std::chrono::milliseconds(1500); },
      SIGKILL);
  REQUIRE(WIFSIGNALED(status));
  const std::vector<std::string> rows = csvRows(dir / "out" / "sweep.csv");
  REQUIRE(rows.size() == 4u);  // the header and the three finished runs
  for (int k = 0; k < 3; ++k) CHECK(rows[k + 1].rfind(std::to_string(k) + ",", 0) == 0);
}

TEST_CASE("sweep --vary takes ranges, START..STOP and START..STOP..STEP, mixed with values",
          "[cli][sweep]") {
  // Issue 26: the README's own --vary alpha=1..25 was refused.
  const auto dir = freshDir("findpath_cli_sweep_range");
  const auto file = shortScenario("example1", "1", dir);
  REQUIRE(run("sweep " + file.string() +
              " --vary alpha=1..3,10 --vary beta=0..1..0.25 -q --no-plots --out " +
              (dir / "out").string())
              .code == 0);
  std::vector<std::pair<std::string, std::string>> values;
  for (const std::string& row : csvRows(dir / "out" / "sweep.csv")) {
    const std::vector<std::string> cells = fields(row);
    values.emplace_back(cells[1], cells[2]);
  }
  REQUIRE(values.size() == 1 + 4 * 5u);
  CHECK(values[1] == std::pair<std::string, std::string>("1", "0"));
  CHECK(values[2].second == "0.25");
  CHECK(values[5] == std::pair<std::string, std::string>("1", "1"));
  CHECK(values[10].first == "2");
  CHECK(values[20] == std::pair<std::string, std::string>("10", "1"));
  // Steps that do not land on a decimal exactly are said as written: 0.3, not 0.30000000000000004.
  REQUIRE(run("sweep " + file.string() + " --vary alpha=0..0.5..0.1 -q --no-plots --out " +
              (dir / "tenths").string())
              .code == 0);
  std::string column;
  for (const std::string& row : csvRows(dir / "tenths" / "sweep.csv"))
    column += fields(row)[1] + " ";
  CHECK(column == "alpha 0 0.1 0.2 0.3 0.4 0.5 ");
  CHECK_REFUSED("sweep " + file.string() + " --vary alpha=1..1e12",
                "\"1..1e12\" has 1e+12 values; expected at most");
}

TEST_CASE("sweep: bad --vary exits 2 and says what was expected", "[cli][sweep][errors]") {
  CHECK_REFUSED("sweep assets/scenarios/example1.json --vary gamma=1,2",
                "expected alpha, beta, gyroscopic, convergence:OBJECT");
  CHECK_REFUSED("sweep assets/scenarios/example1.json --vary convergence:A9=1,2",
                "\"A9\" names no object");
  CHECK_REFUSED("sweep assets/scenarios/example1.json --vary alpha=1,x",
                "expected numbers separated by commas, or a range "
                "START..STOP[..STEP], got \"x\"");
  CHECK(run("sweep assets/scenarios/example1.json --vary convergence:A1=0,1").code == 2);
}

TEST_CASE("sweep: a resume refuses rows of another set-up and says what changed", "[cli][sweep]") {
  const auto dir = madeDir("findpath_cli_sweep_identity");
  std::filesystem::copy_file(scenarioPath("example2"), dir / "e2.json");
  const std::string sweep = "sweep '" + (dir / "e2.json").string() +
                            "' --vary beta=4,6 --no-plots --out '" + (dir / "out").string() + "'";
  REQUIRE(run(sweep + " -q").code == 0);
  const std::string rows = readText(dir / "out" / "sweep.csv");
  // Another engine.
  const Result engine = run(sweep + " --engine bullet");
  CHECK(engine.code == 2);
  CHECK_THAT(engine.err, Catch::Contains("--engine was rk4 and is bullet now"));
  CHECK_THAT(engine.err, Catch::Contains("run with --restart to start afresh"));
  // Another controller.
  CHECK_REFUSED(sweep + " --controller paper", "the controller was gradient and is paper now");
  // The scenario edited: its alpha changed.
  std::string text = readText(dir / "e2.json");
  text.replace(text.find("\"alpha\": 6"), 10, "\"alpha\": 5");
  writeText(dir / "e2.json", text);
  CHECK_REFUSED(sweep, "the scenario's content changed");
  CHECK(readText(dir / "out" / "sweep.csv") == rows);  // nothing was overwritten
  // --restart starts afresh, with the new content.
  const Result again = run(sweep + " --restart");
  CHECK(again.code == 0);
  CHECK_THAT(again.out, Catch::Contains("2 runs in"));
  CHECK(readText(dir / "out" / "sweep.csv") != rows);
  // The same parameter twice is refused.
  CHECK_REFUSED("sweep assets/scenarios/example1.json --vary beta=1,2 --vary beta=3",
                "--vary beta: the parameter is varied twice");
}

TEST_CASE("sweep: rows say whether everyone arrived and how many stalled", "[cli][sweep]") {
  const auto dir = freshDir("findpath_cli_sweep_arrival");
  REQUIRE(
      run("sweep assets/scenarios/head-on.json --vary beta=0,6 -q --out " + dir.string()).code ==
      0);
  const auto rows = csvRows(dir / "sweep.csv");
  REQUIRE(rows.size() == 3);
  const auto head = fields(rows[0]);
  const auto at = [&](const std::string& column) {
    return std::find(head.begin(), head.end(), column) - head.begin();
  };
  REQUIRE(at("stalled") < static_cast<long>(head.size()));
  // beta = 0: they pass through each other (a contact) and arrive; beta = 6: both stall.
  CHECK(fields(rows[1])[at("all_arrived")] == "true");
  CHECK(fields(rows[1])[at("collision_free")] == "false");
  CHECK(fields(rows[2])[at("all_arrived")] == "false");
  CHECK(fields(rows[2])[at("stalled")] == "2");
  CHECK(std::filesystem::file_size(dir / "plots" / "stalled_vs_beta.png") > 5000);
  CHECK_THAT(readText(dir / "index.html"), Catch::Contains("2 runs: 1 collision-free (Bullet), 1 "
                                                           "with every object home"));
}

namespace {

// Every file under `dir`, relative path -> content.
std::map<std::string, std::string> tree(const std::filesystem::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.is_regular_file())
      files[std::filesystem::relative(e.path(), dir).string()] = readText(e.path());
  }
  return files;
}

const char* kGrid = "sweep assets/scenarios/example1.json --vary alpha=2,4,6,8 --vary beta=3,9 ";

// The grid's shards I/3 for each I of `shards` into `parts`, quietly (flags: more of sweep's).
void sweepShards(const std::filesystem::path& parts, std::initializer_list<int> shards,
                 const std::string& flags = "") {
  for (int i : shards)
    REQUIRE(run(std::string(kGrid) + "-q " + flags + "--shard " + std::to_string(i) + "/3 --out " +
                parts.string())
                .code == 0);
}

}  // namespace

TEST_CASE("sweep --shard and merge give the files of one sweep, byte for byte",
          "[cli][sweep][shard]") {
  const auto dir = freshDir("findpath_cli_shards");
  REQUIRE(run(std::string(kGrid) + "-q --out " + (dir / "whole").string()).code == 0);
  for (int i = 0; i < 3; ++i) {
    const Result r = run(std::string(kGrid) + "--shard " + std::to_string(i) + "/3 --out " +
                         (dir / "parts").string());
    REQUIRE(r.code == 0);
    // Run k goes to shard k mod 3, with its global number: 8 runs are 3, 3 and 2.
    const std::string csv =
        readText(dir / "parts" / ("shard-" + std::to_string(i) + "-of-3") / "sweep.csv");
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + (i < 2 ? 3 : 2));
    CHECK_THAT(csv, Catch::Contains("\n" + std::to_string(i) + ","));
  }
  // A finished shard run again is a no-op.
  const Result again = run(std::string(kGrid) + "--shard 1/3 --out " + (dir / "parts").string());
  CHECK_THAT(again.out, Catch::StartsWith("example1: 0 runs in"));
  const Result m = run("merge " + (dir / "parts").string() + " --out " + (dir / "merged").string());
  INFO(m.out << m.err);
  REQUIRE(m.code == 0);
  const auto whole = tree(dir / "whole"), merged = tree(dir / "merged");
  CHECK(whole.size() == merged.size());
  for (const auto& [name, content] : whole) {
    INFO(name);
    REQUIRE(merged.count(name));
    CHECK(merged.at(name) == content);
  }
  CHECK(whole.count("plots/max_time_to_target_vs_alpha.png"));
}

TEST_CASE(
    "merge names a missing shard, a repeated one and one of another sweep, and writes "
    "nothing",
    "[cli][sweep][shard][errors]") {
  const auto dir = freshDir("findpath_cli_merge_errors");
  sweepShards(dir / "parts", {0, 2});
  CHECK_REFUSED("merge " + (dir / "parts").string() + " --out " + (dir / "m1").string(),
                "shard 1/3 of example1's sweep missing");
  CHECK_REFUSED("merge " + (dir / "parts").string() + " " +
                    (dir / "parts" / "shard-0-of-3").string() + " --out " + (dir / "m2").string(),
                "is shard 0/3, as");
  REQUIRE(run("sweep assets/scenarios/example1.json --vary alpha=2,4 -q --shard 1/3 --out " +
              (dir / "other").string())
              .code == 0);
  CHECK_REFUSED("merge " + (dir / "parts").string() + " " + (dir / "other").string() + " --out " +
                    (dir / "m3").string(),
                "is a shard of another sweep");
  for (const char* m : {"m1", "m2", "m3"}) CHECK_FALSE(std::filesystem::exists(dir / m));
}

TEST_CASE("merge refuses a shard whose rows were cut or lost, naming the shard and the row",
          "[cli][sweep][shard][errors]") {
  // Issue 26: a last row cut to 11 of its 17 cells merged with exit 0, and so did a shard with a
  // row deleted ("merged 3 shards, 5 runs", the merged report.json then "interrupted").
  const auto dir = freshDir("findpath_cli_merge_rows");
  sweepShards(dir / "parts", {0, 1, 2}, "--no-plots ");
  const auto one = dir / "parts" / "shard-1-of-3" / "sweep.csv";
  const std::string whole = readText(one);
  auto merge = [&](const std::string& out) {
    return run("merge " + (dir / "parts").string() + " --no-plots --out " + (dir / out).string());
  };
  // The last row cut short, at a cell and within one.
  std::vector<std::string> lines = csvRows(one);
  const std::vector<std::string> cells = fields(lines.back());
  std::string cut;
  for (size_t k = 0; k < 11; ++k) cut += (k ? "," : "") + cells[k];
  writeText(one, whole.substr(0, whole.rfind('\n', whole.size() - 2) + 1) + cut + "\n");
  Result r = merge("m1");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("shard-1-of-3: sweep.csv's line 4 is not a row findpath "
                                    "writes (expected 23 cells, got 11)"));
  writeText(one, whole.substr(0, whole.size() - 2));
  r = merge("m2");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("shard-1-of-3: sweep.csv's line 4 is cut short"));
  // A row deleted (run 4, the second): the shard's report.json still says 3 rows.
  writeText(one,
            whole.substr(0, whole.find('\n', whole.find('\n') + 1) + 1) +
                whole.substr(whole.find('\n', whole.find('\n', whole.find('\n') + 1) + 1) + 1));
  REQUIRE(csvRows(one).size() == 3u);
  r = merge("m3");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("shard-1-of-3: sweep.csv has no row for run 4 (2 rows of the "
                                    "shard's 3 runs, though its report.json says 3)"));
  for (const char* m : {"m1", "m2", "m3"}) CHECK_FALSE(std::filesystem::exists(dir / m));
  // A folder that does not exist is named as such, not as holding no shard.
  r = run("merge " + (dir / "nope").string() + " --out " + (dir / "m4").string());
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("nope: does not exist"));
}

TEST_CASE("merge --out never overwrites another sweep's folder without --restart",
          "[cli][sweep][shard][errors]") {
  // Issue 26: merge wrote over another sweep's folder silently (sweep refuses).
  const auto dir = freshDir("findpath_cli_merge_out");
  sweepShards(dir / "parts", {0, 1, 2}, "--no-plots ");
  REQUIRE(run("sweep assets/scenarios/example1.json --vary beta=1,2 -q --no-plots --out " +
              (dir / "other").string())
              .code == 0);
  const std::string before = readText(dir / "other" / "sweep.csv");
  const std::string merge = "merge " + (dir / "parts").string() + " --no-plots -q --out ";
  CHECK_REFUSED(merge + (dir / "other").string(),
                "--out: " + (dir / "other").string() +
                    " holds another sweep (--vary was beta=1,2 and is "
                    "alpha=2,4,6,8 beta=3,9 now); expected a folder of its own, "
                    "or --restart to replace it");
  CHECK(readText(dir / "other" / "sweep.csv") == before);
  // The same merge again may write over its own files; --restart replaces another's.
  REQUIRE(run(merge + (dir / "merged").string()).code == 0);
  CHECK(run(merge + (dir / "merged").string()).code == 0);
  CHECK(run(merge + (dir / "other").string() + " --restart").code == 0);
  CHECK(readText(dir / "other" / "sweep.csv") == readText(dir / "merged" / "sweep.csv"));
}

TEST_CASE("sweep --shard slurm takes a stepped array's tasks in order, and merge makes one sweep",
          "[cli][sweep][shard]") {
  // Issue 26: --array=0-4:2 was refused, SLURM_ARRAY_TASK_STEP ignored.
  const auto dir = freshDir("findpath_cli_shard_slurm_step");
  REQUIRE(run(std::string(kGrid) + "-q --no-plots --out " + (dir / "whole").string()).code == 0);
  for (int id : {0, 2, 4}) {
    const std::string env = "SLURM_ARRAY_TASK_ID=" + std::to_string(id) +
                            " SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_MAX=4 "
                            "SLURM_ARRAY_TASK_STEP=2 SLURM_ARRAY_TASK_COUNT=3 ";
    REQUIRE(
        run(std::string(kGrid) + "-q --no-plots --shard slurm --out " + (dir / "parts").string(),
            env)
            .code == 0);
    CHECK(std::filesystem::exists(dir / "parts" / ("shard-" + std::to_string(id / 2) + "-of-3")));
  }
  REQUIRE(
      run("merge " + (dir / "parts").string() + " -q --no-plots --out " + (dir / "merged").string())
          .code == 0);
  CHECK(readText(dir / "merged" / "sweep.csv") == readText(dir / "whole" / "sweep.csv"));
}

TEST_CASE("sweep --shard slurm reads the array task's variables, and resumes a cut shard",
          "[cli][sweep][shard]") {
  const auto dir = freshDir("findpath_cli_shard_slurm");
  const std::string env =
      "SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_MAX=8 "
      "SLURM_ARRAY_TASK_COUNT=4 ";
  const Result r = run(std::string(kGrid) + "--shard slurm --out " + dir.string(), env);
  REQUIRE(r.code == 0);
  const auto shard = dir / "shard-2-of-4";
  const std::string csv = readText(shard / "sweep.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);  // runs 2 and 6
  // Cut short: one row lost, the report says so; the same command resumes it.
  const std::string cut = csv.substr(0, csv.rfind('\n', csv.size() - 2) + 1);
  writeText(shard / "sweep.csv", cut);
  const Result resumed = run(std::string(kGrid) + "--shard slurm --out " + dir.string(), env);
  CHECK_THAT(resumed.out, Catch::Contains("1 runs in"));
  CHECK_THAT(resumed.out, Catch::Contains("(1 kept from before)"));
  CHECK(readText(shard / "sweep.csv") == csv);
}

TEST_CASE("sweep and a run never take over each other's folder silently, and --restart restarts",
          "[cli][sweep][folders]") {
  // Issue 38: simulate overwrote a sweep's report.json without a word, and then sweep --restart
  // exited 2 with nlohmann's "[json.exception.out_of_range.403] key 'fingerprint' not found".
  const auto dir = freshDir("findpath_cli_sweep_folder");
  const std::string sweep =
      "sweep assets/scenarios/example1.json --vary alpha=3,6 -q --no-plots --out ";
  REQUIRE(run(sweep + (dir / "s").string()).code == 0);
  const std::string before = readText(dir / "s" / "report.json");
  const Result into = run("simulate assets/scenarios/example1.json -q --no-plots --out " +
                          (dir / "s").string());
  CHECK(into.code == 2);
  CHECK_THAT(into.err, Catch::Contains("holds a sweep's files (sweep.csv, report.json)"));
  CHECK(readText(dir / "s" / "report.json") == before);  // nothing written
  // A run's folder: sweep refuses it without --restart, naming what is there, and replaces the
  // run's files with --restart.
  REQUIRE(run("simulate assets/scenarios/example1.json -q --out " + (dir / "r").string()).code ==
          0);
  const Result taken = run(sweep + (dir / "r").string());
  CHECK(taken.code == 2);
  CHECK_THAT(taken.err, Catch::Contains("holds a report.json that is not a sweep's"));
  CHECK_THAT(taken.err, !Catch::Contains("json.exception"));
  const Result restarted = run(sweep + (dir / "r").string() + " --restart");
  INFO(restarted.err);
  CHECK(restarted.code == 0);
  CHECK(csvRows(dir / "r" / "sweep.csv").size() == 3);
  CHECK_FALSE(std::filesystem::exists(dir / "r" / "trajectory.csv"));
  CHECK_FALSE(std::filesystem::exists(dir / "r" / "replay"));
  CHECK(nlohmann::json::parse(readText(dir / "r" / "report.json")).contains("fingerprint"));
}

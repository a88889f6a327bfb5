// Black-box tests of the findpath executable as a whole: help, usage errors, bad input of every
// command, and determinism.

#include "cli_support.hpp"
#include "findpath/core/synthetic.hpp"
#include "findpath/io/csv.hpp"
#include "findpath/io/scenario_json.hpp"

using namespace findpath::test;

TEST_CASE("--help explains the commands and options and exits 0", "[cli]") {
  const Result top = run("--help");
  CHECK(top.code == 0);
  CHECK_THAT(top.out, Catch::Contains("simulate"));
  const Result sim = run("simulate --help");
  CHECK(sim.code == 0);
  for (const char* opt :
       {"--controller", "--avoidance", "--out", "gradient", "paper", "point", "solid"}) {
    CHECK_THAT(sim.out, Catch::Contains(opt));
  }
}

TEST_CASE("Every command's --help lists the exit codes it gives", "[cli]") {
  // Issue 26: render's and the top level's omitted 3, simulate's listed none.
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"", {"0", "1", "2", "3", "130"}},
      {"simulate", {"0", "1", "2", "3", "130"}},
      {"validate", {"0", "1", "2", "3", "130"}},
      {"render", {"0", "1", "2", "3", "130"}},
      {"sweep", {"0", "1", "2", "130"}},
      {"tune", {"0", "1", "2", "130"}},
      {"merge", {"0", "2"}},
      {"generate", {"0", "2"}},
      {"view", {"0", "1", "2"}}};
  for (const auto& [command, codes] : commands) {
    const Result help = run(command + " --help");
    if (command == "view" && help.code == 2) continue;  // built without the viewer
    INFO("findpath " << command << " --help");
    REQUIRE(help.code == 0);
    const size_t at = help.out.find("Exit codes: ");
    REQUIRE(at != std::string::npos);
    const std::string text = help.out.substr(at);
    for (const std::string& c : codes) {
      INFO("code " << c);
      CHECK((text.find(" " + c + " ") != std::string::npos));
    }
  }
}

TEST_CASE("Usage errors exit 2", "[cli][errors]") {
  CHECK(run("").code == 2);
  CHECK(run("frobnicate").code == 2);
  CHECK(run("simulate").code == 2);
  CHECK_REFUSED("simulate assets/scenarios/example1.json --controller best", "--controller");
  CHECK(run("simulate assets/scenarios/example1.json --sample-every 0").code == 2);
  CHECK(run("simulate assets/scenarios/example1.json --bogus").code == 2);
}

TEST_CASE("A bad scenario exits 2 with the file, the field and what was expected",
          "[cli][errors]") {
  const Result r =
      run("simulate tests/io/bad_scenarios/negative_radius.json --out /tmp/findpath_never");
  CHECK(r.code == 2);
  CHECK(r.err ==
        "findpath: tests/io/bad_scenarios/negative_radius.json: objects[1].radius: "
        "expected a positive number, got -4\n");
  CHECK(r.out.empty());
  CHECK_FALSE(std::filesystem::exists("/tmp/findpath_never"));
  CHECK_REFUSED("simulate nowhere.json", "nowhere.json: cannot be opened");
}

TEST_CASE("A start that --avoidance solid puts outside D(L) is refused", "[cli][errors]") {
  // Two objects of radius 1 start 1.5 apart: fine as points (1.5 > 1), not as solids (1.5 < 2).
  const auto dir = madeDir("findpath_cli_solid");
  const std::string text = R"({"name": "close", "duration": 1, "step": 0.1, "alpha": 1, "beta": 1,
    "objects": [
      {"name": "A1", "position": [0, 0, 0], "radius": 1, "target": {"center": [9, 0, 0], "radius": 1}, "convergence": 1},
      {"name": "A2", "position": [0, 1.5, 0], "radius": 1, "target": {"center": [-9, 0, 0], "radius": 1}, "convergence": 1}]})";
  writeText(dir / "close.json", text);
  // As points it runs (the spheres overlap from the start, which the verdict says: exit 1).
  const Result point =
      run("simulate " + (dir / "close.json").string() + " --out " + (dir / "out").string());
  CHECK(point.code == 1);
  CHECK_THAT(point.out, Catch::Contains("OVERLAP: A1 and A2 overlap by 0.5 at t = 0 s"));
  const Result solid = run("simulate " + (dir / "close.json").string() +
                           " --avoidance solid --out " + (dir / "out2").string());
  CHECK(solid.code == 2);
  CHECK_THAT(solid.err, Catch::Contains("A1 starts inside object A2"));
  CHECK_THAT(solid.err, Catch::Contains("solid avoidance"));
}

TEST_CASE(
    "Every bad command under tests/app/bad_commands exits 2 with its message and writes "
    "nothing",
    "[cli][errors]") {
  // NAME.cmd: the arguments of findpath, after any VAR=VALUE for its environment; {out} is a
  // fresh folder that must not exist afterwards. NAME.expect: standard error, '*' for any text.
  const auto dir = sourceDir() / "tests" / "app" / "bad_commands";
  int cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".cmd") continue;
    std::string args = readText(entry.path());
    while (!args.empty() && args.back() == '\n') args.pop_back();
    std::string env;
    for (size_t space; (space = args.find(' ')) != std::string::npos &&
                       args.substr(0, space).find('=') != std::string::npos && args[0] != '-';) {
      env += args.substr(0, space + 1);
      args.erase(0, space + 1);
    }
    const auto out = freshDir(("findpath_bad_cmd_" + entry.path().stem().string()).c_str());
    for (size_t at; (at = args.find("{out}")) != std::string::npos;)
      args.replace(at, 5, "'" + out.string() + "'");
    std::filesystem::path expectFile = entry.path();
    expectFile.replace_extension(".expect");
    std::string expected = readText(expectFile);
    REQUIRE(!expected.empty());
    while (!expected.empty() && expected.back() == '\n') expected.pop_back();
    const Result r = run(args, env);
    std::string err = r.err;
    while (!err.empty() && err.back() == '\n') err.pop_back();
    INFO(entry.path().filename().string() << ": findpath " << args);
    INFO("expected: " << expected);
    CHECK(r.code == 2);
    CHECK(globMatch(expected, err));
    CHECK_FALSE(std::filesystem::exists(out));
    ++cases;
  }
  CHECK(cases >= 14);
}

TEST_CASE("trajectory.csv is bit-identical run after run and for any --threads",
          "[cli][determinism]") {
  const auto dir = madeDir("findpath_cli_threads");
  // 400 objects and 50 obstacles: 339 000 pair terms a call, enough for the controller to split
  // its rows across threads.
  findpath::Scenario sc = findpath::latticeScenario(400, 50, 1);
  sc.duration = 0.5;
  writeText(dir / "lattice400.json", findpath::scenarioToJson(sc));
  std::string first;
  for (const char* threads : {"1", "2", "2", "3"}) {
    const auto out = dir / ("out" + std::string(threads));
    const Result r = run("simulate '" + (dir / "lattice400.json").string() + "' --threads " +
                         threads + " --no-plots -q --out '" + out.string() + "'");
    // Half a second is too short to arrive (exit 3), and passing other targets as points lets
    // spheres overlap them (exit 1): what matters here is the bits.
    REQUIRE((r.code == 1 || r.code == 3));
    const std::string csv = readText(out / "trajectory.csv");
    REQUIRE(csv.size() > 400u * 51 * 60);
    if (first.empty()) first = csv;
    INFO("--threads " << threads);
    CHECK(csv == first);
  }
}

TEST_CASE("A scenario name is a word: no name lets a run write outside its output folder",
          "[cli][errors][security]") {
  // Without --out the outputs go to renders/<name>/: "../../escaped" would land two folders up.
  for (const char* name : {"name_escaped", "name_dot", "name_slash"}) {
    const Result r = run("simulate tests/io/bad_scenarios/" + std::string(name) + ".json -q");
    INFO(name);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains("name: expected a word of at most 100 ASCII letters"));
  }
  CHECK_FALSE(std::filesystem::exists(sourceDir() / ".." / "escaped"));
  CHECK_FALSE(std::filesystem::exists(sourceDir() / "renders" / "a"));
}

TEST_CASE(
    "Any name stays one CSV cell (RFC 4180) and --vary addresses it, ':', '/', '=' and quotes "
    "included",
    "[cli][names]") {
  // Issue 26: "A,1" and "A\"2" broke trajectory.csv (12-cell rows) and sweep.csv's header, and
  // "A=3:x/y" could not be addressed by --vary.
  const auto dir = madeDir("findpath_cli_names");
  nlohmann::json sc = nlohmann::json::parse(readText(scenarioPath("example1")));
  sc["duration"] = 2;
  const std::vector<std::string> names = {"A,1", "A\"2", "A=3:x/y"};
  for (size_t i = 0; i < names.size(); ++i) sc["objects"][i]["name"] = names[i];
  sc["objects"][0]["target"]["name"] = "T/1";
  writeText(dir / "names.json", sc.dump());
  const std::string file = (dir / "names.json").string();
  // 2 s is too short to arrive (exit 3): what matters here is the file.
  REQUIRE(run("simulate " + file + " -q --no-plots --out " + (dir / "sim").string()).code == 3);
  const std::vector<std::string> rows = csvRows(dir / "sim" / "trajectory.csv");
  REQUIRE(rows.size() == 1 + 201 * 3u);
  for (size_t r = 1; r < rows.size(); ++r) {
    const std::vector<std::string> cells = findpath::csvCells(rows[r]);
    REQUIRE(cells.size() == 11u);
    CHECK(cells[1] == names[(r - 1) % 3]);
  }
  // A sweep over every kind of name, written, read back on resume, and its header's cells.
  const std::string sweep = "sweep " + file +
                            " --vary 'convergence:A=3:x/y=4,6' --vary 'beta:A,1/A\"2=3,6' "
                            "--vary 'alpha:A\"2/T/1=2,4' -q --no-plots --out " +
                            (dir / "sweep").string();
  REQUIRE(run(sweep).code == 0);
  const std::vector<std::string> lines = csvRows(dir / "sweep" / "sweep.csv");
  REQUIRE(lines.size() == 1 + 8u);
  const std::vector<std::string> header = findpath::csvCells(lines[0]);
  CHECK(header[1] == "convergence:A=3:x/y");
  CHECK(header[2] == "beta:A,1/A\"2");
  CHECK(header[3] == "alpha:A\"2/T/1");
  CHECK(header[4] == "time_to_target:A,1");
  CHECK(header[5] == "time_to_target:A\"2");
  for (size_t r = 1; r < lines.size(); ++r)
    CHECK(findpath::csvCells(lines[r]).size() == header.size());
  const Result again = run(sweep);
  CHECK(again.code == 0);  // resumed: the rows read back
  CHECK(csvRows(dir / "sweep" / "sweep.csv") == lines);
  // tune.csv too.
  REQUIRE(run("tune " + file + " --vary 'convergence:A,1=4:6' --budget 2 -q --no-plots --out " +
              (dir / "tune").string())
              .code == 0);
  CHECK(findpath::csvCells(csvRows(dir / "tune" / "tune.csv")[0])[2] == "convergence:A,1");
}

TEST_CASE("sweep --vary names a pair whose names hold '/' unambiguously, or asks for quotes",
          "[cli][names]") {
  const auto dir = madeDir("findpath_cli_names_slash");
  nlohmann::json sc = nlohmann::json::parse(readText(scenarioPath("example2")));
  sc["duration"] = 1;
  // "a/b" avoiding "c", or "a" avoiding "b/c": both pairs exist.
  sc["objects"][0]["name"] = "a";
  sc["objects"][1]["name"] = "a/b";
  sc["obstacles"][0]["name"] = "b/c";
  sc["obstacles"][1]["name"] = "c";
  writeText(dir / "slash.json", sc.dump());
  const std::string sweep = "sweep " + (dir / "slash.json").string() + " -q --no-plots --vary ";
  CHECK_REFUSED(sweep + "alpha:a/b/c=1,2 --out " + (dir / "x").string(),
                "names \"a\" avoiding \"b/c\" or \"a/b\" avoiding \"c\"; "
                "expected alpha:OBJECT/AVOID with the names in double "
                "quotes where a name holds '/'");
  CHECK(run(sweep + "'alpha:\"a/b\"/c=1,2' --out " + (dir / "one").string()).code == 0);
  CHECK(run(sweep + "'alpha:a/\"b/c\"=1,2' --out " + (dir / "two").string()).code == 0);
  CHECK(findpath::csvCells(csvRows(dir / "one" / "sweep.csv")[0])[1] == "alpha:\"a/b\"/c");
}

TEST_CASE("sweep --vary names the kind a pair takes: no pairs[0] of a file that has none",
          "[cli][names][errors]") {
  // Issue 26: beta:A1/T1 cited "pairs[0].avoid" in Example 1, which has no pairs.
  const std::string e1 =
      "sweep assets/scenarios/example1.json -q --out /tmp/findpath_never --vary ";
  const Result beta = run(e1 + "beta:A1/T1=1");
  CHECK(beta.code == 2);
  CHECK(beta.err ==
        "findpath: --vary beta:A1/T1=1: \"T1\" is a target: beta:OBJECT/OBJECT takes two objects "
        "(alpha:A1/T1 for a target or an obstacle)\n");
  CHECK_REFUSED(e1 + "alpha:A1/A2=1",
                "\"A2\" is an object: alpha:OBJECT/AVOID takes a target "
                "or an obstacle (beta:A1/A2 for an object)");
  CHECK_THAT(run(e1 + "alpha:A1/T1=1").err, Catch::Contains("\"T1\" is A1's own target"));
  CHECK_THAT(run(e1 + "beta:A1/A1=1").err, Catch::Contains("an object cannot avoid itself"));
  CHECK_THAT(run(e1 + "beta:A9/A1=1").err, Catch::Contains("\"A9\" names no object"));
  CHECK_FALSE(std::filesystem::exists("/tmp/findpath_never"));
}

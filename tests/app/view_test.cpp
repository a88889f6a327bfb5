// findpath view under Xvfb, black box: a real window, keys, reload, no display.
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace findpath::test;

namespace {

// The viewer as it is started here: with no display of its own.
Result runViewer(const std::string& args) {
  return run("view " + args + " -q");
}

std::string xvfb() {
  return "xvfb-run -a -s '-screen 0 1400x900x24' ";
}

// The viewer under a virtual X server, so that it has a real window.
Result runUnderX(const std::string& args) {
  return run("view " + args + " -q", xvfb());
}

// The viewer under X with `args` and --report dir/name; the report it wrote.
nlohmann::json viewerReport(const std::string& args, const std::filesystem::path& dir,
                            const std::string& name) {
  const Result r = runUnderX(args + " --report '" + (dir / name).string() + "'");
  REQUIRE(r.code == 0);
  return nlohmann::json::parse(readText(dir / name));
}

}  // namespace

TEST_CASE("view: a scripted window shows the objects where the camera projects them",
          "[cli][view]") {
  const auto dir = freshDir("findpath_cli_view");
  std::filesystem::create_directories(dir);
  const Result r =
      runUnderX("assets/scenarios/example1.json --frames 60 --screenshot '" +
                (dir / "shot.png").string() + "' --report '" + (dir / "state.json").string() + "'");
  REQUIRE(r.code == 0);
  const auto state = nlohmann::json::parse(readText(dir / "state.json"));
  CHECK(state["frames"] == 60);
  CHECK(state["error"] == "");
  CHECK(state["sim_time"].get<double>() == Approx(1.0).epsilon(1e-9));
  // The screenshot is the window: PNG, its size, and the objects' colours at their pixels
  // (A1 blue, A2 orange, A3 green in the palette).
  const std::string png = readText(dir / "shot.png");
  REQUIRE(png.size() > 10000);
  CHECK(png.substr(1, 3) == "PNG");
  const char* dominant[3] = {"blue", "red", "green"};
  // Decode through ffmpeg's PNG reader into raw RGB, so this test needs no image library.
  const std::string raw = (dir / "shot.rgb").string();
  REQUIRE(std::system(("ffmpeg -v error -y -i '" + (dir / "shot.png").string() +
                       "' -f rawvideo -pix_fmt rgb24 '" + raw + "'")
                          .c_str()) == 0);
  const std::string pixels = readText(raw);
  const int w = state["width"], h = state["height"];
  REQUIRE(pixels.size() == static_cast<size_t>(w) * h * 3);
  for (int i = 0; i < 3; ++i) {
    const int x = static_cast<int>(state["objects"][i]["pixel"][0].get<double>());
    const int y = static_cast<int>(state["objects"][i]["pixel"][1].get<double>());
    REQUIRE(state["objects"][i]["visible"] == true);
    const auto* p = reinterpret_cast<const unsigned char*>(pixels.data()) + 3 * (y * w + x);
    const int d = p[0] > p[1] && p[0] > p[2] ? 0 : (p[1] > p[2] ? 1 : 2);
    INFO(state["objects"][i]["name"].get<std::string>()
         << " at " << x << "," << y << ": " << int(p[0]) << " " << int(p[1]) << " " << int(p[2]));
    CHECK(std::string(dominant[i]) == std::string(d == 0 ? "red" : d == 1 ? "green" : "blue"));
  }
}

TEST_CASE("view: keys pause and restart the run", "[cli][view]") {
  const auto dir = freshDir("findpath_cli_view_keys");
  std::filesystem::create_directories(dir);
  const auto paused =
      viewerReport("assets/scenarios/example1.json --frames 40 --keys space@10", dir, "pause.json");
  CHECK(paused["paused"] == true);
  // Ten frames of 1/60 s ran before the pause, none after.
  CHECK(paused["sim_time"].get<double>() == Approx(10.0 / 60).epsilon(1e-9));
  const auto restarted = viewerReport("assets/scenarios/example1.json --frames 40 --keys R@30,+@30",
                                      dir, "restart.json");
  CHECK(restarted["restarts"] == 1);
  CHECK(restarted["speed"] == 2.0);
  // Ten frames after the restart, at twice the speed.
  CHECK(restarted["sim_time"].get<double>() == Approx(20.0 / 60).epsilon(1e-9));
}

TEST_CASE("view: unscripted, physics keeps up with the wall clock where it costs little",
          "[cli][view]") {
  // No --frames: physics steps to the wall clock within each frame's budget (Esc ends it).
  const auto dir = freshDir("findpath_cli_view_clock");
  std::filesystem::create_directories(dir);
  const auto state =
      viewerReport("assets/scenarios/example1.json --keys Esc@45", dir, "state.json");
  const double sim = state["sim_time"], wall = state["seconds"];
  INFO("simulated " << sim << " s in " << wall << " s of wall time");
  // Example 1's physics costs well under a millisecond a frame: the run follows the wall clock
  // (0.93 of it measured; frames slower than 0.1 s would lose time, hence the margin).
  CHECK(sim > 0.25 * wall);
}

TEST_CASE("view: without a display it says so and points to render, and bad input exits 2",
          "[cli][view][errors]") {
  const Result none = run("view assets/scenarios/example1.json --frames 1 -q");
  // CI and this test have no DISPLAY of their own (only xvfb-run sets one).
  if (std::getenv("DISPLAY") == nullptr) {
    CHECK(none.code == 1);
    CHECK_THAT(none.err, Catch::Contains("no display"));
    CHECK_THAT(none.err, Catch::Contains("findpath render"));
  }
  const Result bad = runViewer("tests/io/bad_scenarios/negative_radius.json --frames 1");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Contains("objects[1].radius: expected a positive number"));
  const Result keys = runUnderX("assets/scenarios/example1.json --frames 2 --keys jump@1");
  CHECK(keys.code == 2);
  CHECK_THAT(keys.err, Catch::Contains("--keys: expected KEY@FRAME"));
}

TEST_CASE("view: a file changed on disk is reloaded, and a bad one shows its error in the window",
          "[cli][view]") {
  const auto dir = freshDir("findpath_cli_view_reload");
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(scenarioPath("example1"), dir / "live.json");
  // Half-way through, the file is replaced by one with a negative radius.
  const std::string swap = "(sleep 1; cp '" +
                           (sourceDir() / "tests/io/bad_scenarios/negative_radius.json").string() +
                           "' '" + (dir / "live.json").string() + "') & ";
  const std::string cmd = swap + xvfb() + "'" FINDPATH_EXE "' view '" +
                          (dir / "live.json").string() + "' --frames 600 -q --report '" +
                          (dir / "state.json").string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto state = nlohmann::json::parse(readText(dir / "state.json"));
  CHECK_THAT(state["error"].get<std::string>(),
             Catch::Contains("objects[1].radius: expected a positive number"));
  // The run it had goes on: the window did not die.
  CHECK(state["frames"] == 600);
  CHECK(state["sim_time"].get<double>() > 1.0);
}

TEST_CASE("view: a script that would not do what it says is warned about", "[cli][view]") {
  const auto dir = freshDir("findpath_cli_view_warn");
  std::filesystem::create_directories(dir);
  const Result r = runUnderX(
      "assets/scenarios/example1.json --frames 20 --keys R@30,Esc@10 "
      "--screenshot '" +
      (dir / "shot.png").string() + "' --report '" + (dir / "state.json").string() + "'");
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("--keys: a key at frame 30 lies past the last frame (19)"));
  CHECK_THAT(r.err, Catch::Contains("--keys: Esc at frame 10 ends the run before frame 20"));
  // The shot is the frame Esc ended on.
  CHECK(std::filesystem::file_size(dir / "shot.png") > 10000);
  const auto state = nlohmann::json::parse(readText(dir / "state.json"));
  CHECK(state["frames"] == 11);
}

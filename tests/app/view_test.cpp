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

// The window's screenshot as raw RGB (through ffmpeg's PNG reader: no image library here).
std::string screenshotPixels(const std::filesystem::path& png) {
  const std::string raw = png.string() + ".rgb";
  REQUIRE(std::system(("ffmpeg -v error -y -i '" + png.string() + "' -f rawvideo -pix_fmt rgb24 '" +
                       raw + "'")
                          .c_str()) == 0);
  return readText(raw);
}

}  // namespace

TEST_CASE("view: a scripted window shows the objects where the camera projects them",
          "[cli][view]") {
  const auto dir = madeDir("findpath_cli_view");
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
  const std::string pixels = screenshotPixels(dir / "shot.png");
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
  const auto dir = madeDir("findpath_cli_view_keys");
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
  const auto dir = madeDir("findpath_cli_view_clock");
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
  const auto dir = madeDir("findpath_cli_view_reload");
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
  const auto dir = madeDir("findpath_cli_view_warn");
  const Result r = runUnderX(
      "assets/scenarios/example1.json --frames 20 --keys R@30,Esc@10 --clicks 5:5@25 "
      "--screenshot '" +
      (dir / "shot.png").string() + "' --report '" + (dir / "state.json").string() + "'");
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Contains("--keys: a key at frame 30 lies past the last frame (19)"));
  CHECK_THAT(r.err, Catch::Contains("--keys: Esc at frame 10 ends the run before frame 20"));
  CHECK_THAT(r.err, Catch::Contains("--clicks: a click at frame 25 lies past the last frame (19)"));
  // The shot is the frame Esc ended on.
  CHECK(std::filesystem::file_size(dir / "shot.png") > 10000);
  const auto state = nlohmann::json::parse(readText(dir / "state.json"));
  CHECK(state["frames"] == 11);
}

namespace {

// The visible object nearest the eye in a report: nothing stands in front of it.
const nlohmann::json& frontObject(const nlohmann::json& state) {
  const nlohmann::json* best = nullptr;
  for (const auto& o : state["objects"]) {
    if (o["visible"] == true && (!best || o["depth"] < (*best)["depth"])) best = &o;
  }
  REQUIRE(best != nullptr);
  return *best;
}

std::string clickAt(double x, double y, int frame) {
  return std::to_string(static_cast<int>(x)) + ":" + std::to_string(static_cast<int>(y)) + "@" +
         std::to_string(frame);
}

// A swap of 100 objects (a crowd) in a fresh folder: the folder, the scenario quoted for the
// shell, and the viewer's report after `frames` frames.
struct Crowd {
  std::filesystem::path dir;
  std::string file;
  nlohmann::json before;
};

Crowd crowdAfter(const char* folder, int frames) {
  const auto dir = madeDir(folder);
  const auto scenario = dir / "swap100.json";
  REQUIRE(run("generate sphere-swap --count 100 -q --out '" + scenario.string() + "'").code == 0);
  const std::string file = "'" + scenario.string() + "'";
  return {dir, file,
          viewerReport(file + " --frames " + std::to_string(frames), dir, "before.json")};
}

// The labels of the panel's controls, top to bottom.
std::vector<std::string> controlLabels(const nlohmann::json& report) {
  std::vector<std::string> labels;
  for (const auto& c : report["controls"]) labels.push_back(c["label"]);
  return labels;
}

}  // namespace

TEST_CASE(
    "view: in a crowd a click picks the object under the mouse, shows it and draws it in its "
    "own colour, and a click on nothing lets it go",
    "[cli][view][crowd]") {
  // Scripted runs are the same run: where the first shows an object after 30 frames, the
  // second clicks at frame 30, before it steps.
  const auto [dir, file, before] = crowdAfter("findpath_cli_view_pick", 30);
  CHECK(before["picked"].is_null());
  const auto& front = frontObject(before);
  const std::string name = front["name"];
  const auto shot = dir / "picked.png";
  const auto picked = viewerReport(file + " --frames 31 --clicks " +
                                       clickAt(front["pixel"][0], front["pixel"][1], 30) +
                                       " --screenshot '" + shot.string() + "'",
                                   dir, "picked.json");
  REQUIRE(picked["picked"].is_object());
  CHECK(picked["picked"]["name"] == name);
  CHECK(picked["picked"]["speed"].get<double>() > 0);
  CHECK(picked["picked"]["distance_to_target"].get<double>() > 3.0);
  CHECK(picked["picked"]["convergence"] == 6.0);
  CHECK(picked["picked"]["radius"] == 1.5);
  CHECK(picked["picked"]["target_radius"] == 3.0);
  // The pick is drawn in the first highlight colour, red, where the crowd is purple.
  const std::string pixels = screenshotPixels(shot);
  const int w = picked["width"];
  for (const auto& o : picked["objects"]) {
    if (o["name"] != name) continue;
    const int x = static_cast<int>(o["pixel"][0].get<double>());
    const int y = static_cast<int>(o["pixel"][1].get<double>());
    const auto* p = reinterpret_cast<const unsigned char*>(pixels.data()) + 3 * (y * w + x);
    INFO(name << " at " << x << "," << y << ": " << int(p[0]) << " " << int(p[1]) << " "
              << int(p[2]));
    CHECK(p[0] > p[1] + 40);
    CHECK(p[0] > p[2] + 40);
  }
  // The panel names it and offers its own convergence.
  bool own = false;
  for (const auto& c : picked["controls"]) own |= c["label"] == "convergence of " + name;
  CHECK(own);
  // A click on the empty corner lets it go.
  const auto gone = viewerReport(file + " --frames 40 --clicks " +
                                     clickAt(front["pixel"][0], front["pixel"][1], 30) + "," +
                                     clickAt(5, 400, 35),
                                 dir, "gone.json");
  CHECK(gone["picked"].is_null());
}

TEST_CASE(
    "view: a crowd's panel has one convergence control for all its objects, and its + sets "
    "every one",
    "[cli][view][crowd]") {
  const auto [dir, file, before] = crowdAfter("findpath_cli_view_all", 5);
  CHECK(controlLabels(before) == std::vector<std::string>{"alpha", "beta", "convergence, all 100"});
  // InputDouble's + is the square button at the right end of its frame.
  const auto& rect = before["controls"][2]["rect"];
  const double x1 = rect[2], y0 = rect[1], y1 = rect[3];
  const auto after = viewerReport(
      file + " --frames 20 --clicks " + clickAt(x1 - 0.5 * (y1 - y0), 0.5 * (y0 + y1), 5), dir,
      "after.json");
  CHECK(after["restarts"] == 1);
  for (const auto& o : after["objects"]) CHECK(o["convergence"] == 6.5);
}

TEST_CASE("view: a small scene keeps a row per object, and a click picks there too",
          "[cli][view]") {
  const auto dir = madeDir("findpath_cli_view_small");
  const auto before = viewerReport("assets/scenarios/example1.json --frames 10", dir, "a.json");
  CHECK(controlLabels(before) == std::vector<std::string>{"alpha", "beta", "convergence A1",
                                                          "convergence A2", "convergence A3"});
  const auto& a2 = before["objects"][1];
  const auto picked = viewerReport("assets/scenarios/example1.json --frames 11 --clicks " +
                                       clickAt(a2["pixel"][0], a2["pixel"][1], 10),
                                   dir, "b.json");
  REQUIRE(picked["picked"].is_object());
  CHECK(picked["picked"]["name"] == "A2");
}

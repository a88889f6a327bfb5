// findpath render, black box: frames, video, poster, interruption (needs OSMesa and ffmpeg).
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace findpath::test;

TEST_CASE("render: frames, a video that ffprobe reads, and the poster", "[cli][render]") {
  const auto dir = freshDir("findpath_cli_render");
  // Example 1 cut to 2 s, small, so that the test is quick (nobody arrives in 2 s: exit 3, as
  // validate's).
  const Result r = run("render " + shortScenario("example1", "2", dir).string() +
                       " --width 320 --height 180 --fps 15 --out " + (dir / "out").string());
  REQUIRE(r.code == 3);
  CHECK_THAT(r.out, Catch::Contains("example1: 30 frames at 320x180"));
  CHECK_THAT(r.out, Catch::Contains("collision-free"));
  int frames = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "out" / "frames")) {
    frames += e.path().extension() == ".png";
  }
  CHECK(frames == 30);
  CHECK(std::filesystem::exists(dir / "out" / "example1.png"));
  // ffprobe reads the video back: codec, pixel format, frames and duration.
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,nb_read_frames -of csv=p=0 '" +
      (dir / "out" / "example1.mp4").string() + "'";
  FILE* p = popen(probe.c_str(), "r");
  char buf[256] = {0};
  REQUIRE(std::fgets(buf, sizeof buf, p) != nullptr);
  pclose(p);
  CHECK(std::string(buf) == "h264,yuv420p,30\n");
}

TEST_CASE("render exits with validate's verdict: 1 on a contact, 3 on a stall", "[cli][render]") {
  // Issue 26: render exited 0 on a Bullet contact (Example 1 under the printed controller) and
  // on a stall (head-on), where validate exits 1 and 3.
  const auto dir = freshDir("findpath_cli_render_verdict");
  const std::string small = " --width 64 --height 64 --fps 1 --no-frames --no-video --no-plots ";
  const Result contact = run("render assets/scenarios/example1.json --controller paper" + small +
                             "--out " + (dir / "contact").string());
  CHECK(contact.code == 1);
  CHECK_THAT(contact.out, Catch::Contains("CONTACT"));
  const Result stall =
      run("render assets/scenarios/head-on.json" + small + "--out " + (dir / "stall").string());
  CHECK(stall.code == 3);
  CHECK_THAT(stall.out, Catch::Contains("STALLED"));
  for (const char* scenario : {"example1.json --controller paper", "head-on.json"}) {
    INFO(scenario);
    CHECK(run("validate assets/scenarios/" + std::string(scenario) + " -q --no-plots --out " +
              (dir / "validate").string())
              .code == (std::string(scenario) == "head-on.json" ? 3 : 1));
  }
}

TEST_CASE("render: bad options exit 2 and say what was expected", "[cli][render][errors]") {
  const Result cam =
      run("render assets/scenarios/example1.json --camera fisheye --out /tmp/findpath_cli_cam");
  CHECK(cam.code == 2);
  CHECK_THAT(cam.err,
             Catch::Contains("--camera: unknown camera \"fisheye\" (expected one of: iso, top"));
  CHECK_REFUSED("render assets/scenarios/example1.json --width 321 --out /tmp/findpath_cli_odd",
                "--width: expected an even number of pixels");
  CHECK(run("render assets/scenarios/example1.json --engine euler").code == 2);
  CHECK(run("render assets/scenarios/example1.json --fps 0").code == 2);
}

TEST_CASE("render: SIGINT or SIGTERM closes a playable video, keeps the frames and exits 130",
          "[cli][render][signal]") {
  // Ctrl-C at a terminal signals the whole process group, ffmpeg included: the video must
  // survive that too.
  const Stop stop = GENERATE(from_range(everyStop()));
  INFO(stop);
  const auto dir = madeDir("findpath_cli_render_int");
  auto frames = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir / "frames", ec)) {
      n += e.path().extension() == ".png";
    }
    return n;
  };
  // Interrupted once 20 frames are out.
  const int status = interruptWhen(
      "render assets/scenarios/example1.json --engine rk4 --width 320 --height 180 --no-plots -q "
      "--out '" +
          dir.string() + "'",
      [&] { return frames() >= 20; }, stop);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto report = nlohmann::json::parse(readText(dir / "report.json"));
  CHECK(report["interrupted"] == true);
  CHECK(report["completed"] == false);
  // The video plays and holds exactly the frames written.
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      (dir / "example1.mp4").string() + "'";
  FILE* p = popen(probe.c_str(), "r");
  char buf[64] = {0};
  REQUIRE(std::fgets(buf, sizeof buf, p) != nullptr);
  pclose(p);
  const int inVideo = std::atoi(buf);
  INFO(inVideo << " frames in the video, " << frames() << " PNG frames");
  CHECK(inVideo >= 20);
  CHECK(inVideo < 1200);
  CHECK(inVideo == frames());
  CHECK_FALSE(std::filesystem::exists(dir / "example1.mp4.part"));
}

TEST_CASE("render: every size the help allows works, tall, wide and large", "[cli][render]") {
  const auto dir = freshDir("findpath_cli_render_sizes");
  const auto file = shortScenario("example1", "0.5", dir);
  // 4096 x 4096 failed after the run with "font atlas too small"; the glyphs now grow their
  // atlas as they come. One frame each, and the poster.
  for (const char* size : {"--width 4096 --height 4096", "--width 7680 --height 4320",
                           "--width 100 --height 4000", "--width 16 --height 16"}) {
    INFO(size);
    const Result r = run("render " + file.string() + " " + size + " --fps 2 --no-plots -q --out " +
                         (dir / "out").string());
    CHECK(r.code == 3);  // half a second: nobody arrives
    CHECK(r.err.empty());
  }
  CHECK(std::filesystem::exists(dir / "out" / "example1.mp4"));
}

TEST_CASE("render: names the font cannot draw are drawn by their fields, said once",
          "[cli][render][text]") {
  const auto dir = madeDir("findpath_cli_render_names");
  std::string text = readText(scenarioPath("example1"));
  text.replace(text.find("\"duration\": 40"), 14, "\"duration\": 0.5");
  std::string greek = text;
  greek.replace(greek.find("\"name\": \"A1\""), 12, "\"name\": \"\u03a91-\u00e9t\u00e9\"");
  writeText(dir / "greek.json", greek);
  const Result ok =
      run("render " + (dir / "greek.json").string() +
          " --width 320 --height 180 --fps 10 --no-plots --out " + (dir / "g").string());
  CHECK(ok.code == 3);  // drawn; half a second: nobody arrives
  CHECK(ok.err.empty());
  // CJK and emoji (DejaVu Sans has neither): refused before, even with --labels none.
  std::string cjk = text;
  cjk.replace(cjk.find("\"name\": \"A1\""), 12, "\"name\": \"\u63a2\u6d4b1\"");
  cjk.replace(cjk.find("\"name\": \"A2\""), 12, "\"name\": \"\U0001f680\"");
  writeText(dir / "cjk.json", cjk);
  for (const char* labels : {"auto", "none"}) {
    INFO("--labels " << labels);
    const auto out = dir / (std::string("c-") + labels);
    const Result drawn = run("render " + (dir / "cjk.json").string() +
                             " --width 320 --height 180 --fps 10 --no-plots --labels " + labels +
                             " --out " + out.string());
    CHECK(drawn.code == 3);
    CHECK(std::filesystem::exists(out / "example1.png"));
    CHECK_THAT(drawn.err,
               Catch::Contains("the font (") && Catch::Contains("has no letters for 2 names"));
    CHECK_THAT(drawn.err, Catch::Contains("\"\u63a2\u6d4b1\" (objects[0].name) as objects[0], "
                                          "\"\U0001f680\" (objects[1].name) as objects[1]"));
    // Once, however many frames.
    CHECK(drawn.err.find("has no letters") == drawn.err.rfind("has no letters"));
    // The report keeps the names whole.
    const auto report = nlohmann::json::parse(readText(out / "report.json"));
    CHECK(report["objects"][0]["name"] == "\u63a2\u6d4b1");
  }
}

TEST_CASE("render --no-frames --no-video draws the poster alone", "[cli][render]") {
  // Issue 38: it drew every frame (7.5 s for one poster) and then threw them away.
  const auto dir = freshDir("findpath_cli_render_poster_alone");
  const Result r = run("render assets/scenarios/example1.json --width 160 --height 96 --fps 30 "
                       "--no-frames --no-video --no-plots --out " + dir.string());
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("example1: the poster alone at 160x96 (no frames, no video)"));
  CHECK_THAT(r.out, !Catch::Contains(" frames at "));
  // What the run asked of the vehicles, as simulate says it (issue 38: render said nothing).
  CHECK_THAT(r.out, Catch::Contains("\n  vehicles: top speed "));
  CHECK(std::filesystem::is_regular_file(dir / "example1.png"));
  CHECK_FALSE(std::filesystem::exists(dir / "frames"));
  CHECK_FALSE(std::filesystem::exists(dir / "example1.mp4"));
}

TEST_CASE("A reused folder keeps nothing of an earlier render: no video, frames or poster",
          "[cli][render][folders]") {
  // Issue 38: after a render at 160x96, a render --no-video --no-frames at 320x180 into the same
  // folder left the old .mp4 and frames beside the new poster, and a later validate left them
  // all.
  const auto dir = freshDir("findpath_cli_render_reused");
  const std::string e1 = "assets/scenarios/example1.json";
  REQUIRE(run("render " + e1 + " --width 160 --height 96 --fps 2 -q --out " + dir.string()).code ==
          0);
  REQUIRE(std::filesystem::exists(dir / "example1.mp4"));
  REQUIRE(std::filesystem::exists(dir / "frames" / "frame_00000.png"));
  REQUIRE(run("render " + e1 + " --width 320 --height 180 --no-video --no-frames -q --out " +
              dir.string())
              .code == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "example1.mp4"));
  CHECK_FALSE(std::filesystem::exists(dir / "frames"));
  REQUIRE(std::filesystem::exists(dir / "example1.png"));
  REQUIRE(run("validate " + e1 + " -q --out " + dir.string()).code == 0);
  CHECK_FALSE(std::filesystem::exists(dir / "example1.png"));
  CHECK(std::filesystem::exists(dir / "report.json"));
  // A file findpath did not write stays.
  writeText(dir / "notes.png", "mine");
  REQUIRE(run("validate " + e1 + " -q --out " + dir.string()).code == 0);
  CHECK(readText(dir / "notes.png") == "mine");
}

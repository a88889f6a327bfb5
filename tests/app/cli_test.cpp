// Black-box tests of the findpath executable: exit codes, messages and files, failures included.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <sstream>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "findpath/core/synthetic.hpp"
#include "findpath/io/scenario_json.hpp"
#include "support.hpp"

namespace {

struct Result {
  int code;
  std::string out, err;
};

// Runs findpath with `args` (shell words) from the source folder, after `prefix` (a wrapper such
// as xvfb-run).
Result run(const std::string& args, const std::string& prefix = "") {
  // ctest runs test cases in parallel processes: one stderr file each.
  const auto errFile = std::filesystem::temp_directory_path() /
                       ("findpath_cli_stderr_" + std::to_string(getpid()) + ".txt");
  const std::string cmd = "cd '" + findpath::test::sourceDir().string() + "' && " + prefix +
                          "'" FINDPATH_EXE "' " + args + " 2>'" + errFile.string() + "'";
  Result r{-1, "", ""};
  FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, got);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = findpath::test::readText(errFile);
  return r;
}

void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

// Starts findpath with `args` from the source folder, waits until `ready()` holds (or 10 s), sends
// `sig`, and returns the exit status as waitpid gives it.
template <class Ready>
int interruptWhen(const std::string& args, Ready ready, int sig = SIGINT) {
  const std::string cmd =
      "cd '" + findpath::test::sourceDir().string() + "' && exec '" FINDPATH_EXE "' " + args;
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int k = 0; k < 400 && !ready(); ++k) usleep(25000);
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

std::filesystem::path freshDir(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  // Each test case uses its own folder name, so parallel cases never share one.
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace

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

TEST_CASE("Usage errors exit 2", "[cli][errors]") {
  CHECK(run("").code == 2);
  CHECK(run("frobnicate").code == 2);
  CHECK(run("simulate").code == 2);
  const Result bad = run("simulate assets/scenarios/example1.json --controller best");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--controller"));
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
  const Result missing = run("simulate nowhere.json");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Catch::Contains("nowhere.json: cannot be opened"));
}

TEST_CASE("A start that --avoidance solid puts outside D(L) is refused", "[cli][errors]") {
  // Two objects of radius 1 start 1.5 apart: fine as points (1.5 > 1), not as solids (1.5 < 2).
  const auto dir = freshDir("findpath_cli_solid");
  std::filesystem::create_directories(dir);
  const std::string text = R"({"name": "close", "duration": 1, "step": 0.1, "alpha": 1, "beta": 1,
    "objects": [
      {"name": "A1", "position": [0, 0, 0], "radius": 1, "target": {"center": [9, 0, 0], "radius": 1}, "convergence": 1},
      {"name": "A2", "position": [0, 1.5, 0], "radius": 1, "target": {"center": [-9, 0, 0], "radius": 1}, "convergence": 1}]})";
  writeText(dir / "close.json", text);
  CHECK(run("simulate " + (dir / "close.json").string() + " -q --out " + (dir / "out").string())
            .code == 0);
  const Result solid = run("simulate " + (dir / "close.json").string() +
                           " --avoidance solid --out " + (dir / "out2").string());
  CHECK(solid.code == 2);
  CHECK_THAT(solid.err, Catch::Contains("A1 starts inside object A2"));
  CHECK_THAT(solid.err, Catch::Contains("solid avoidance"));
}

TEST_CASE("simulate writes trajectory.csv and report.json and prints a summary", "[cli]") {
  const auto dir = freshDir("findpath_cli_sim");
  const Result r = run("simulate assets/scenarios/example1.json --out " + dir.string());
  REQUIRE(r.code == 0);
  CHECK(r.err.empty());
  CHECK_THAT(r.out,
             Catch::Contains("example1: rk4, gradient controller, point avoidance, 4000 steps"));
  CHECK_THAT(r.out, Catch::Contains("never rose"));
  const auto report = nlohmann::json::parse(findpath::test::readText(dir / "report.json"));
  CHECK(report["engine"] == "rk4");
  CHECK(report["objects"].size() == 3);
  const std::string csv = findpath::test::readText(dir / "trajectory.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 4001 * 3);

  const Result paper =
      run("simulate assets/scenarios/example1.json --controller paper -q --out " + dir.string());
  CHECK(paper.code == 0);
  CHECK(paper.out.empty());
  CHECK(nlohmann::json::parse(findpath::test::readText(dir / "report.json"))["controller"] ==
        "paper");
}

TEST_CASE("An output folder that cannot be written exits 2 and names it", "[cli][errors]") {
  const Result r = run("simulate assets/scenarios/example1.json --out /proc/findpath/out");
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("/proc/findpath/out: cannot create the output folder"));
}

TEST_CASE("A run that blows up exits 1 and keeps what it computed", "[cli][failure]") {
  const auto dir = freshDir("findpath_cli_fail");
  std::filesystem::create_directories(dir);
  std::string text = findpath::test::readText(findpath::test::scenarioPath("example1"));
  text.replace(text.find("\"step\": 0.01"), 12, "\"step\": 2.0");
  writeText(dir / "big_step.json", text);
  const Result r =
      run("simulate " + (dir / "big_step.json").string() + " --out " + (dir / "out").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.err, Catch::Contains("smaller step"));
  const auto report = nlohmann::json::parse(findpath::test::readText(dir / "out" / "report.json"));
  CHECK(report["completed"] == false);
  CHECK(report["failure"].is_string());
}

TEST_CASE("validate: collision-free exits 0 with a verdict and the Bullet keys",
          "[cli][validate]") {
  const auto dir = freshDir("findpath_cli_validate");
  const Result r = run("validate assets/scenarios/example1.json --out " + dir.string());
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("collision-free: no contact in 40 s; closest: A1\u2013A3, "));
  const auto report = nlohmann::json::parse(findpath::test::readText(dir / "report.json"));
  CHECK(report["engine"] == "bullet");
  CHECK(report["collision_free"] == true);
  CHECK(report["contacts"].empty());
  for (const char* key : {"value", "a", "b", "t"})
    CHECK(report["bullet_min_clearance"].contains(key));
  CHECK(report["deviation_from_rk4"].get<double>() > 0.0);
  CHECK(report["step_bound"]["held"] == true);
  CHECK(report.contains("liapunov"));
}

TEST_CASE("validate: a contact exits 1 and says who touched whom", "[cli][validate]") {
  const auto dir = freshDir("findpath_cli_contact");
  const Result r =
      run("validate assets/scenarios/example1.json --controller paper --out " + dir.string());
  CHECK(r.code == 1);
  CHECK_THAT(r.out, Catch::StartsWith("CONTACT: A2 touches A3 from t = "));
  const auto report = nlohmann::json::parse(findpath::test::readText(dir / "report.json"));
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

TEST_CASE("validate: bad input exits 2", "[cli][validate][errors]") {
  const Result step =
      run("validate assets/scenarios/example1.json --physics-step 0.003 --out "
          "/tmp/findpath_cli_bad_step");
  CHECK(step.code == 2);
  CHECK_THAT(step.err, Catch::Contains("--physics-step: expected a divisor of the scenario step"));
  const Result bad = run("validate tests/io/bad_scenarios/zero_step.json");
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Contains("zero_step.json: step: expected a positive number, got 0"));
  CHECK(run("validate").code == 2);
  CHECK(run("validate assets/scenarios/example1.json --physics-step -1").code == 2);
}

TEST_CASE("render: frames, a video that ffprobe reads, and the poster", "[cli][render]") {
  const auto dir = freshDir("findpath_cli_render");
  std::filesystem::create_directories(dir);
  // Example 1 cut to 2 s, small, so that the test is quick.
  std::string text = findpath::test::readText(findpath::test::scenarioPath("example1"));
  text.replace(text.find("\"duration\": 40"), 14, "\"duration\": 2");
  writeText(dir / "short.json", text);
  const Result r = run("render " + (dir / "short.json").string() +
                       " --width 320 --height 180 --fps 15 --out " + (dir / "out").string());
  REQUIRE(r.code == 0);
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

TEST_CASE("render: bad options exit 2 and say what was expected", "[cli][render][errors]") {
  const Result cam =
      run("render assets/scenarios/example1.json --camera fisheye --out /tmp/findpath_cli_cam");
  CHECK(cam.code == 2);
  CHECK_THAT(cam.err,
             Catch::Contains("--camera: unknown camera \"fisheye\" (expected one of: iso, top"));
  const Result odd =
      run("render assets/scenarios/example1.json --width 321 --out /tmp/findpath_cli_odd");
  CHECK(odd.code == 2);
  CHECK_THAT(odd.err, Catch::Contains("--width: expected an even number of pixels"));
  CHECK(run("render assets/scenarios/example1.json --engine euler").code == 2);
  CHECK(run("render assets/scenarios/example1.json --fps 0").code == 2);
}

namespace {

// What the page's own check found in headless Chromium ("images 4/4; video none").
std::string pageMedia(const std::filesystem::path& page) {
  const auto profile =
      std::filesystem::temp_directory_path() / ("findpath_chromium_" + std::to_string(getpid()));
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--user-data-dir='" +
      profile.string() + "' --virtual-time-budget=5000 --dump-dom 'file://" + page.string() +
      "' 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string dom;
  char buf[4096];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, p)) > 0) dom.append(buf, got);
  pclose(p);
  std::filesystem::remove_all(profile);
  const size_t at = dom.find("data-media=\"");
  if (at == std::string::npos) return "no check ran";
  return dom.substr(at + 12, dom.find('"', at + 12) - at - 12);
}

}  // namespace

TEST_CASE("The report page loads in Chromium with its plots, poster and video", "[cli][page]") {
  const auto dir = freshDir("findpath_cli_page");
  std::filesystem::create_directories(dir);
  REQUIRE(run("validate assets/scenarios/example2.json -q --out " + (dir / "v").string()).code ==
          0);
  CHECK(pageMedia(dir / "v" / "index.html") == "images 4/4; video none");
  std::string text = findpath::test::readText(findpath::test::scenarioPath("example1"));
  text.replace(text.find("\"duration\": 40"), 14, "\"duration\": 2");
  writeText(dir / "short.json", text);
  REQUIRE(run("render " + (dir / "short.json").string() +
              " -q --width 320 --height 180 --fps 10 --out " + (dir / "r").string())
              .code == 0);
  CHECK(pageMedia(dir / "r" / "index.html") == "images 5/5; video ok");
  // A page whose video went missing says so.
  std::filesystem::remove(dir / "r" / "example1.mp4");
  CHECK(pageMedia(dir / "r" / "index.html") == "images 5/5; video error");
}

namespace {

std::vector<std::string> csvRows(const std::filesystem::path& file) {
  std::vector<std::string> rows;
  std::istringstream in(findpath::test::readText(file));
  std::string line;
  while (std::getline(in, line)) rows.push_back(line);
  return rows;
}

std::vector<std::string> fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) f.push_back(cell);
  return f;
}

}  // namespace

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
  const auto report = nlohmann::json::parse(findpath::test::readText(dir / "report.json"));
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
  const auto rep = nlohmann::json::parse(findpath::test::readText(dir / "single" / "report.json"));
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
  const std::string full = findpath::test::readText(one / "sweep.csv");
  CHECK(csvRows(one / "sweep.csv").size() == 7);
  CHECK(findpath::test::readText(two / "sweep.csv") == full);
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
  CHECK(findpath::test::readText(one / "sweep.csv") == full);
  // Another sweep's CSV is not mixed in.
  const Result other =
      run("sweep assets/scenarios/example2.json --vary beta=1,2 -q --out " + one.string());
  CHECK(other.code == 2);
  CHECK_THAT(other.err, Catch::Contains("holds another sweep"));
}

TEST_CASE("sweep: SIGINT or SIGTERM finishes the runs under way, keeps the rows and exits 130",
          "[cli][sweep][signal]") {
  const int sig = GENERATE(SIGINT, SIGTERM);
  INFO("signal " << sig);
  const auto dir = freshDir("findpath_cli_sweep_int");
  std::filesystem::create_directories(dir);
  // Interrupted once some rows are in.
  const int status = interruptWhen(
      "sweep assets/scenarios/example1.json --jobs 1 --no-plots -q --vary beta=1,2,3,4,5,6,7,8 "
      "--vary convergence:A3=2,3,4,5,6,7,8,9,10,11 --out '" +
          dir.string() + "'",
      [&] {
        return std::filesystem::exists(dir / "sweep.csv") && csvRows(dir / "sweep.csv").size() >= 4;
      },
      sig);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const size_t kept = csvRows(dir / "sweep.csv").size() - 1;
  INFO(kept << " of 80 rows kept");
  CHECK(kept >= 3);
  CHECK(kept < 80);
  const auto report = nlohmann::json::parse(findpath::test::readText(dir / "report.json"));
  CHECK(report["interrupted"] == true);
  CHECK(report["runs"] == 80);
  CHECK(report["rows"] == kept);
}

TEST_CASE("sweep: bad --vary exits 2 and says what was expected", "[cli][sweep][errors]") {
  const Result name = run("sweep assets/scenarios/example1.json --vary gamma=1,2");
  CHECK(name.code == 2);
  CHECK_THAT(name.err, Catch::Contains("expected alpha, beta, convergence:OBJECT"));
  const Result obj = run("sweep assets/scenarios/example1.json --vary convergence:A9=1,2");
  CHECK(obj.code == 2);
  CHECK_THAT(obj.err, Catch::Contains("\"A9\" names no object"));
  const Result val = run("sweep assets/scenarios/example1.json --vary alpha=1,x");
  CHECK(val.code == 2);
  CHECK_THAT(val.err, Catch::Contains("expected numbers separated by commas, got \"x\""));
  CHECK(run("sweep assets/scenarios/example1.json --vary convergence:A1=0,1").code == 2);
}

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

}  // namespace

TEST_CASE("view: a scripted window shows the objects where the camera projects them",
          "[cli][view]") {
  const auto dir = freshDir("findpath_cli_view");
  std::filesystem::create_directories(dir);
  const Result r =
      runUnderX("assets/scenarios/example1.json --frames 60 --screenshot '" +
                (dir / "shot.png").string() + "' --report '" + (dir / "state.json").string() + "'");
  REQUIRE(r.code == 0);
  const auto state = nlohmann::json::parse(findpath::test::readText(dir / "state.json"));
  CHECK(state["frames"] == 60);
  CHECK(state["error"] == "");
  CHECK(state["sim_time"].get<double>() == Approx(1.0).epsilon(1e-9));
  // The screenshot is the window: PNG, its size, and the objects' colours at their pixels
  // (A1 blue, A2 orange, A3 green in the palette).
  const std::string png = findpath::test::readText(dir / "shot.png");
  REQUIRE(png.size() > 10000);
  CHECK(png.substr(1, 3) == "PNG");
  const char* dominant[3] = {"blue", "red", "green"};
  // Decode through ffmpeg's PNG reader into raw RGB, so this test needs no image library.
  const std::string raw = (dir / "shot.rgb").string();
  REQUIRE(std::system(("ffmpeg -v error -y -i '" + (dir / "shot.png").string() +
                       "' -f rawvideo -pix_fmt rgb24 '" + raw + "'")
                          .c_str()) == 0);
  const std::string pixels = findpath::test::readText(raw);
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
  REQUIRE(runUnderX("assets/scenarios/example1.json --frames 40 --keys space@10 --report '" +
                    (dir / "pause.json").string() + "'")
              .code == 0);
  const auto paused = nlohmann::json::parse(findpath::test::readText(dir / "pause.json"));
  CHECK(paused["paused"] == true);
  // Ten frames of 1/60 s ran before the pause, none after.
  CHECK(paused["sim_time"].get<double>() == Approx(10.0 / 60).epsilon(1e-9));
  REQUIRE(runUnderX("assets/scenarios/example1.json --frames 40 --keys R@30,+@30 --report '" +
                    (dir / "restart.json").string() + "'")
              .code == 0);
  const auto restarted = nlohmann::json::parse(findpath::test::readText(dir / "restart.json"));
  CHECK(restarted["restarts"] == 1);
  CHECK(restarted["speed"] == 2.0);
  // Ten frames after the restart, at twice the speed.
  CHECK(restarted["sim_time"].get<double>() == Approx(20.0 / 60).epsilon(1e-9));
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
  std::filesystem::copy_file(findpath::test::scenarioPath("example1"), dir / "live.json");
  // Half-way through, the file is replaced by one with a negative radius.
  const std::string swap =
      "(sleep 1; cp '" +
      (findpath::test::sourceDir() / "tests/io/bad_scenarios/negative_radius.json").string() +
      "' '" + (dir / "live.json").string() + "') & ";
  const std::string cmd = swap + xvfb() + "'" FINDPATH_EXE "' view '" +
                          (dir / "live.json").string() + "' --frames 600 -q --report '" +
                          (dir / "state.json").string() + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto state = nlohmann::json::parse(findpath::test::readText(dir / "state.json"));
  CHECK_THAT(state["error"].get<std::string>(),
             Catch::Contains("objects[1].radius: expected a positive number"));
  // The run it had goes on: the window did not die.
  CHECK(state["frames"] == 600);
  CHECK(state["sim_time"].get<double>() > 1.0);
}

TEST_CASE("render: SIGINT or SIGTERM closes a playable video, keeps the frames and exits 130",
          "[cli][render][signal]") {
  const int sig = GENERATE(SIGINT, SIGTERM);
  INFO("signal " << sig);
  const auto dir = freshDir("findpath_cli_render_int");
  std::filesystem::create_directories(dir);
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
      [&] { return frames() >= 20; }, sig);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  const auto report = nlohmann::json::parse(findpath::test::readText(dir / "report.json"));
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

TEST_CASE(
    "Every bad command under tests/app/bad_commands exits 2 with its message and writes "
    "nothing",
    "[cli][errors]") {
  // NAME.cmd: the arguments of findpath, after any VAR=VALUE for its environment; {out} is a
  // fresh folder that must not exist afterwards. NAME.expect: standard error, '*' for any text.
  const auto dir = findpath::test::sourceDir() / "tests" / "app" / "bad_commands";
  int cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".cmd") continue;
    std::string args = findpath::test::readText(entry.path());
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
    std::string expected = findpath::test::readText(expectFile);
    REQUIRE(!expected.empty());
    while (!expected.empty() && expected.back() == '\n') expected.pop_back();
    const Result r = run(args, env);
    std::string err = r.err;
    while (!err.empty() && err.back() == '\n') err.pop_back();
    INFO(entry.path().filename().string() << ": findpath " << args);
    INFO("expected: " << expected);
    CHECK(r.code == 2);
    CHECK(findpath::test::globMatch(expected, err));
    CHECK_FALSE(std::filesystem::exists(out));
    ++cases;
  }
  CHECK(cases >= 14);
}

TEST_CASE("trajectory.csv is bit-identical run after run and for any --threads",
          "[cli][determinism]") {
  const auto dir = freshDir("findpath_cli_threads");
  std::filesystem::create_directories(dir);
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
    REQUIRE(r.code == 0);
    const std::string csv = findpath::test::readText(out / "trajectory.csv");
    REQUIRE(csv.size() > 400u * 51 * 60);
    if (first.empty()) first = csv;
    INFO("--threads " << threads);
    CHECK(csv == first);
  }
}

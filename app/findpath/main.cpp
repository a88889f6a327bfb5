// findpath: the command-line tool.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <functional>
#include <iomanip>
#include <iostream>
#include <thread>

#include "findpath/core/memory.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/frame_pipeline.hpp"
#include "findpath/media/report_page.hpp"
#include "findpath/media/run_plots.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/platform/context.hpp"
#include "findpath/render/renderer.hpp"
#include "findpath/render/scene_builder.hpp"
#include "sweep.hpp"
#ifdef FINDPATH_WITH_VIEWER
#include "view.hpp"
#endif

namespace fp = findpath;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

// What every command that runs a scenario shares.
struct RunArgs {
  std::string scenario;
  std::string controller;
  std::string avoidance;
  std::string out;
  int sampleEvery = 1;
  int threads = 0;
  bool quiet = false;
  bool noPlots = false;
};

std::string num(double v, int precision = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

// Runs f; a ScenarioError it throws (from the core, which knows no file names) is attributed to
// the scenario file `label`.
template <class F>
auto inScenario(const std::string& label, F&& f) {
  try {
    return f();
  } catch (const fp::ScenarioError& e) {
    throw e.inFile(label);
  }
}

// A number option's bounds, said the way findpath says everything else: what was expected and
// what came. NaN and infinity are outside every bound (CLI11's Range lets NaN through, and its
// PositiveNumber prints the largest double in full).
CLI::Validator bounded(const std::string& want, std::function<bool(double)> ok) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || !ok(v)) {
          return "expected a number " + want + ", got " + text;
        }
        return {};
      },
      "NUMBER " + want);
}
CLI::Validator atLeast(double lo, bool strict = false) {
  return bounded(std::string(strict ? "> " : ">= ") + num(lo, 6),
                 [=](double v) { return strict ? v > lo : v >= lo; });
}
CLI::Validator within(double lo, double hi) {
  return bounded("in [" + num(lo, 6) + ", " + num(hi, 6) + "]",
                 [=](double v) { return v >= lo && v <= hi; });
}

void addRunOptions(CLI::App* cmd, RunArgs& a) {
  cmd->add_option("scenario", a.scenario, "Scenario file (JSON, schema 1; see README)")->required();
  cmd->add_option("--controller", a.controller,
                  "gradient: u = -dL/dx - K r, so L falls as proved (default);\n"
                  "paper: eq. (4)-(6) as printed. Overrides the scenario's choice.")
      ->check(CLI::IsMember({"gradient", "paper"}));
  cmd->add_option("--avoidance", a.avoidance,
                  "point: keep each object's centre out of what it avoids (the paper);\n"
                  "solid: keep the spheres apart. Overrides the scenario's choice.")
      ->check(CLI::IsMember({"point", "solid"}));
  cmd->add_option("--out", a.out, "Output folder (default: renders/<scenario name>/)");
  cmd->add_option("--threads", a.threads,
                  "Controller threads for large scenes (default 0: all cores); results are "
                  "bit-identical for any value")
      ->check(atLeast(0.0));
  cmd->add_flag("-q,--quiet", a.quiet, "Print nothing but errors");
  cmd->add_flag("--no-plots", a.noPlots, "Skip plots/ and index.html (they need gnuplot)");
}

fp::Scenario loadWithOverrides(const RunArgs& a) {
  fp::Scenario sc = fp::loadScenario(a.scenario);
  if (a.controller == "gradient") sc.controller = fp::ControllerKind::Gradient;
  if (a.controller == "paper") sc.controller = fp::ControllerKind::Paper;
  if (a.avoidance == "point") sc.avoidance = fp::AvoidanceKind::Point;
  if (a.avoidance == "solid") sc.avoidance = fp::AvoidanceKind::Solid;
  return sc;
}

void printSummary(const fp::Model& m, const fp::Trajectory& tr, const fp::Report& rep,
                  double seconds) {
  std::cout << m.name() << ": rk4, " << fp::toString(m.controller()) << " controller, "
            << fp::toString(m.avoidance()) << " avoidance, " << fp::stepCount(m) << " steps of "
            << num(m.step()) << " s over " << num(m.duration()) << " s (" << num(seconds * 1e3, 3)
            << " ms)\n";
  for (const fp::ObjectResult& o : rep.objects) {
    std::cout << "  " << o.name << ": ";
    if (o.timeToTarget) {
      std::cout << "inside its target from t = " << num(*o.timeToTarget) << " s";
    } else {
      std::cout << "never inside its target";
    }
    std::cout << "; ends " << num(o.finalDistanceToTarget, 3) << " from the target centre\n";
  }
  auto clearance = [](const char* sense, const fp::Clearance& c) {
    std::cout << "  closest (" << sense << "): " << c.a << " to " << c.b << ", " << num(c.value)
              << " at t = " << num(c.t) << " s" << (c.value < 0 ? "  OVERLAP" : "") << "\n";
  };
  clearance("centre to surface", rep.pointClearance);
  clearance("surface to surface", rep.solidClearance);
  const fp::LiapunovSummary& l = rep.liapunov;
  std::cout << "  L: " << num(l.initial, 6) << " -> " << num(l.final, 3) << ", "
            << (l.monotone ? "never rose" : "ROSE by up to " + num(l.maxIncrease, 3))
            << "; certificate residual " << num(l.certificateResidual, 2) << "\n";
  if (!tr.failure.empty()) std::cout << "  FAILED: " << tr.failure << "\n";
}

// plots/ and index.html of a run; poster and video are shown when they exist.
void writeRunPage(const std::filesystem::path& dir, const fp::Model& m, const fp::Trajectory& tr,
                  const fp::Report& rep, const fp::Validation* val, const std::string& engine,
                  const std::string& verdict, bool good) {
  const auto plots = fp::writeRunPlots(dir / "plots", m, tr, rep, val);
  fp::PageContent page;
  page.title = m.name();
  page.verdict = verdict;
  page.good = good;
  page.facts = {
      {"engine", engine},
      {"controller", fp::toString(m.controller())},
      {"avoidance", fp::toString(m.avoidance())},
      {"duration", num(m.duration()) + " s, step " + num(m.step()) + " s"},
      {"L", num(rep.liapunov.initial, 6) + " -> " + num(rep.liapunov.final, 3) +
                (rep.liapunov.monotone ? ", never rose"
                                       : ", rose by up to " + num(rep.liapunov.maxIncrease, 3))},
      {"closest, surface to surface", rep.solidClearance.a + "-" + rep.solidClearance.b + " " +
                                          num(rep.solidClearance.value) +
                                          " at t = " + num(rep.solidClearance.t) + " s"}};
  if (val) {
    page.facts.push_back({"deviation from RK4", num(val->deviationFromRk4, 3)});
    page.facts.push_back({"physics substep", num(val->bound.physicsStep, 3) + " s"});
  }
  page.header = {"object", "time to target (s)", "final distance to target", "path length",
                 "largest |u|"};
  for (const fp::ObjectResult& o : rep.objects) {
    page.rows.push_back({o.name, o.timeToTarget ? num(*o.timeToTarget) : "never",
                         num(o.finalDistanceToTarget, 3), num(o.pathLength, 5),
                         num(o.maxControl, 4)});
  }
  const auto poster = dir / (m.name() + ".png");
  const auto video = dir / (m.name() + ".mp4");
  if (std::filesystem::exists(poster)) page.poster = poster;
  if (std::filesystem::exists(video)) page.video = video;
  page.plots = plots;
  fp::writeReportPage(dir / "index.html", page);
}

std::string rk4Verdict(const fp::Trajectory& tr, const fp::Report& rep) {
  if (!tr.failure.empty()) return "RUN FAILED: " + tr.failure;
  int arrived = 0;
  for (const fp::ObjectResult& o : rep.objects) arrived += o.timeToTarget.has_value();
  return std::to_string(arrived) + " of " + std::to_string(rep.objects.size()) +
         " objects reached their targets; closest, surface to surface: " + rep.solidClearance.a +
         "\u2013" + rep.solidClearance.b + " " + num(rep.solidClearance.value, 3) +
         " at t = " + num(rep.solidClearance.t) + " s";
}

int simulate(const RunArgs& a) {
  const fp::Scenario sc = loadWithOverrides(a);
  const fp::Model model = fp::buildModel(sc, a.scenario);
  // Refused before anything is allocated or written: a run whose samples would not fit.
  inScenario(a.scenario, [&] {
    fp::requireTrajectoryMemory(model, a.sampleEvery, 1, fp::availableMemory(),
                                fp::MemoryRemedy::SampleEvery);
  });
  const std::filesystem::path dir = a.out.empty() ? "renders/" + sc.name : a.out;
  fp::prepareOutputDir(dir);
  const auto start = std::chrono::steady_clock::now();
  const fp::Trajectory tr = fp::runRk4(model, {a.sampleEvery, a.threads});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const fp::Report rep = fp::analyse(model, tr);
  fp::writeFileAtomic(dir / "trajectory.csv", fp::trajectoryCsv(model, tr));
  fp::writeFileAtomic(dir / "report.json", fp::reportJson(model, tr, rep, {sc.name, "rk4"}));
  if (!a.noPlots) {
    writeRunPage(dir, model, tr, rep, nullptr, "rk4", rk4Verdict(tr, rep), tr.failure.empty());
  }
  if (!a.quiet) {
    printSummary(model, tr, rep, seconds);
    std::cout << "wrote " << (dir / "trajectory.csv").string() << ", "
              << (dir / "report.json").string() << (a.noPlots ? "" : ", plots/ and index.html")
              << "\n";
  }
  if (!tr.failure.empty()) {
    std::cerr << "findpath: " << a.scenario << ": the run failed: " << tr.failure << "\n";
    return kExitFailed;
  }
  return kExitOk;
}

struct ValidateArgs {
  std::vector<std::string> scenarios;
  std::string controller, avoidance, out;
  double physicsStep = 0.0;
  bool contactResponse = false;
  int threads = 0;
  bool quiet = false;
  bool noPlots = false;
};

// One validated scenario, for the summary table.
struct Verdict {
  std::string scenario, line;
  int code = kExitOk;
  fp::Validation validation;
};

std::string verdictLine(const fp::Trajectory& tr, const fp::Validation& v) {
  std::string line;
  if (v.collisionFree()) {
    const fp::Clearance& c = v.bulletMinClearance;
    line = "collision-free: no contact in " + num(tr.time.back()) + " s; closest: " + c.a +
           "\u2013" + c.b + ", " + num(c.value, 3) + " apart at t = " + num(c.t) + " s";
  } else {
    const fp::ContactEvent& c = v.contacts.front();
    line = "CONTACT: " + c.a + " touches " + c.b + " from t = " + num(c.tStart) + " to " +
           num(c.tEnd) + " s, up to " + num(c.maxDepth, 3) + " deep";
    if (v.contacts.size() > 1) {
      line += " (and " + std::to_string(v.contacts.size() - 1) + " more contact" +
              (v.contacts.size() > 2 ? "s" : "") + ")";
    }
  }
  if (!tr.failure.empty()) line += "; RUN FAILED: " + tr.failure;
  if (!v.bound.held) {
    line += "; WARNING: a body moved " + num(v.bound.maxMove, 3) + " in one substep (limit " +
            num(v.bound.limit, 3) + "): contacts may slip between substeps";
  }
  return line;
}

Verdict validateOne(const ValidateArgs& a, const std::string& file, bool many) {
  RunArgs run{file, a.controller, a.avoidance, a.out, 1, a.threads, a.quiet};
  const fp::Scenario sc = loadWithOverrides(run);
  const fp::Model model = fp::buildModel(sc, file);
  inScenario(file, [&] {
    fp::requireTrajectoryMemory(model, 1, 2, fp::availableMemory(), fp::MemoryRemedy::None);
    if (a.physicsStep > 0.0) fp::requireSubstepDivides(model, a.physicsStep);
  });
  std::filesystem::path dir = a.out.empty() ? "renders/" + sc.name : a.out;
  if (many && !a.out.empty()) dir /= sc.name;
  fp::prepareOutputDir(dir);
  const fp::Trajectory reference = fp::runRk4(model, {1, a.threads});
  fp::BulletOptions opt;
  opt.physicsStep = a.physicsStep;
  opt.reference = &reference;
  opt.contactResponse = a.contactResponse;
  fp::BulletRun bullet = inScenario(file, [&] { return fp::runBullet(sc, opt); });
  bullet.validation.deviationFromRk4 = fp::largestDeviation(bullet.trajectory, reference);
  const fp::Report rep = fp::analyse(model, bullet.trajectory);
  fp::writeFileAtomic(dir / "trajectory.csv", fp::trajectoryCsv(model, bullet.trajectory));
  fp::writeFileAtomic(dir / "report.json", fp::reportJson(model, bullet.trajectory, rep,
                                                          {sc.name, "bullet"}, &bullet.validation));
  Verdict v{sc.name, verdictLine(bullet.trajectory, bullet.validation), kExitOk, bullet.validation};
  if (!bullet.validation.collisionFree() || !bullet.trajectory.failure.empty()) {
    v.code = kExitFailed;
  }
  if (!a.noPlots) {
    writeRunPage(dir, model, bullet.trajectory, rep, &bullet.validation, "bullet", v.line,
                 v.code == kExitOk);
  }
  return v;
}

int validate(const ValidateArgs& a) {
  const bool many = a.scenarios.size() > 1;
  std::vector<Verdict> verdicts;
  int code = kExitOk;
  for (const std::string& file : a.scenarios) {
    try {
      verdicts.push_back(validateOne(a, file, many));
      code = std::max(code, verdicts.back().code);
      if (!a.quiet) {
        std::cout << (many ? verdicts.back().scenario + ": " : "") << verdicts.back().line << "\n";
      }
    } catch (const fp::ScenarioError& e) {
      std::cerr << "findpath: " << e.what() << "\n";
      code = kExitBadInput;
    }
  }
  if (many && !a.quiet && !verdicts.empty()) {
    std::cout << "\n"
              << std::left << std::setw(16) << "scenario" << std::setw(16) << "verdict"
              << std::setw(10) << "contacts" << std::setw(24) << "closest (Bullet)" << std::setw(12)
              << "clearance" << std::setw(14) << "vs RK4"
              << "substep\n";
    for (const Verdict& v : verdicts) {
      const fp::Validation& x = v.validation;
      std::cout << std::setw(16) << v.scenario << std::setw(16)
                << (x.collisionFree() ? "collision-free" : "CONTACT") << std::setw(10)
                << x.contacts.size() << std::setw(24)
                << (x.bulletMinClearance.a + "-" + x.bulletMinClearance.b + " at " +
                    num(x.bulletMinClearance.t) + " s")
                << std::setw(12) << num(x.bulletMinClearance.value, 4) << std::setw(14)
                << num(x.deviationFromRk4, 3) << num(x.bound.physicsStep, 3) << " s\n";
    }
  }
  return code;
}

// Set by SIGINT and SIGTERM during a sweep: the one piece of global state, as a signal handler
// can reach nothing else.
std::atomic<bool> gStop{false};
extern "C" void onStopSignal(int) {
  gStop = true;
}

struct SweepArgs {
  RunArgs run;
  std::vector<std::string> vary;
  std::string engine = "rk4";
  int jobs = 0;
};

int sweep(const SweepArgs& a) {
  const fp::Scenario sc = loadWithOverrides(a.run);
  fp::SweepOptions opt;
  inScenario(a.run.scenario, [&] {
    for (const std::string& v : a.vary) opt.vars.push_back(fp::parseVary(v, sc));
    const fp::Model model = fp::buildModel(sc, a.run.scenario);
    const int jobs = a.jobs > 0 ? a.jobs : std::max(1u, std::thread::hardware_concurrency());
    // Each run keeps its RK4 reference and its Bullet trajectory (collision_free is Bullet's).
    fp::requireTrajectoryMemory(model, 1, 2 * jobs, fp::availableMemory(), fp::MemoryRemedy::Jobs);
  });
  opt.bulletEngine = a.engine == "bullet";
  opt.jobs = a.jobs;
  opt.out = a.run.out.empty() ? "renders/" + sc.name + "-sweep" : a.run.out;
  opt.quiet = a.run.quiet;
  opt.plots = !a.run.noPlots;
  opt.stop = &gStop;
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  fp::SweepResult r;
  try {
    r = fp::runSweep(sc, opt);
  } catch (const fp::ScenarioError& e) {
    throw e.file().empty() ? e.inFile(a.run.scenario) : e;
  }
  if (!a.run.quiet) {
    std::cout << sc.name << ": " << r.done << " runs in " << num(r.seconds, 3) << " s"
              << (r.resumed ? " (" + std::to_string(r.resumed) + " kept from before)"
                            : std::string())
              << ", " << r.runs << " in all; wrote " << (opt.out / "sweep.csv").string()
              << (opt.plots && !r.interrupted ? " and " + (opt.out / "plots").string() + "/"
                                              : std::string())
              << "\n";
  }
  if (r.interrupted) {
    std::cerr << "findpath: sweep interrupted: " << (r.resumed + r.done) << " of " << r.runs
              << " runs are in sweep.csv; run the same command again to resume\n";
    return 130;
  }
  return kExitOk;
}

struct RenderArgs {
  RunArgs run;
  std::string engine = "bullet", camera = "iso", gl = "osmesa";
  int width = 1280, height = 720;
  double fps = 30.0, physicsStep = 0.0;
  bool noFrames = false, noVideo = false, ghost = false;
};

// A one-line progress bar on a terminal; nothing otherwise.
class Progress {
 public:
  Progress(int total, bool quiet) : total_(total), on_(!quiet && isatty(STDERR_FILENO)) {}
  void update(int done) {
    if (!on_) return;
    const double s = seconds();
    const int width = 30, filled = total_ > 0 ? width * done / total_ : width;
    std::fprintf(stderr, "\rrender [%s%s] %d/%d frames, %.0f frames/s, %.0f s left ",
                 std::string(filled, '#').c_str(), std::string(width - filled, ' ').c_str(), done,
                 total_, done / std::max(s, 1e-9), done > 0 ? s * (total_ - done) / done : 0.0);
  }
  void done() {
    if (on_) std::fprintf(stderr, "\r%*s\r", 90, "");
  }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  int total_;
  bool on_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

int render(const RenderArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  const fp::Scenario sc = loadWithOverrides(a.run);
  const std::string label = a.run.scenario;
  const fp::Model model = fp::buildModel(sc, label);
  inScenario(label, [&] {
    fp::requireTrajectoryMemory(model, 1, 2, fp::availableMemory(), fp::MemoryRemedy::None);
    if (a.engine == "bullet" && a.physicsStep > 0.0) {
      fp::requireSubstepDivides(model, a.physicsStep);
    }
  });
  if (a.width % 2 || a.height % 2) {
    throw fp::ScenarioError("", a.width % 2 ? "--width" : "--height",
                            "expected an even number of pixels (H.264 video in yuv420p needs it)");
  }
  const std::filesystem::path dir = a.run.out.empty() ? "renders/" + sc.name : a.run.out;
  fp::Trajectory tr;
  fp::Validation validation;
  const fp::Trajectory reference = fp::runRk4(model, {1, a.run.threads});
  if (a.engine == "bullet") {
    fp::BulletOptions opt;
    opt.physicsStep = a.physicsStep;
    opt.reference = &reference;
    fp::BulletRun run = inScenario(label, [&] { return fp::runBullet(sc, opt); });
    tr = std::move(run.trajectory);
    validation = std::move(run.validation);
    validation.deviationFromRk4 = fp::largestDeviation(tr, reference);
  } else {
    tr = reference;
  }
  const fp::Report rep = fp::analyse(model, tr);
  fp::SceneStyle style;
  style.ghost = a.ghost;
  style.engine = a.engine == "bullet" ? "Bullet" : "RK4";
  const fp::SceneBuilder scene(
      model, tr, rep, a.engine == "bullet" ? &validation.contacts : nullptr, sc.views, style);
  try {
    scene.camera(a.camera);
  } catch (const std::invalid_argument& e) {
    throw fp::ScenarioError("", "--camera", e.what());
  }

  fp::prepareOutputDir(dir);
  const std::filesystem::path frames = dir / "frames";
  if (!a.noFrames) {
    fp::prepareOutputDir(frames);
    // Frames of an earlier, longer render would otherwise linger past the new last one.
    for (const auto& e : std::filesystem::directory_iterator(frames)) {
      if (e.path().extension() == ".png" && e.path().filename().string().rfind("frame_", 0) == 0) {
        std::filesystem::remove(e.path());
      }
    }
  }
  fp::writeFileAtomic(dir / "trajectory.csv", fp::trajectoryCsv(model, tr));
  fp::writeFileAtomic(
      dir / "report.json",
      fp::reportJson(model, tr, rep, {sc.name, a.engine == "bullet" ? "bullet" : "rk4"},
                     a.engine == "bullet" ? &validation : nullptr));

  const auto context = fp::makeHeadlessContext(a.gl);
  fp::Renderer renderer([&](const char* name) { return context->proc(name); }, a.width, a.height);
  const int count = std::max(1, static_cast<int>(std::lround(tr.time.back() * a.fps)));
  const double aspect = static_cast<double>(a.width) / a.height;
  fp::PipelineOptions po;
  po.framesDir = a.noFrames ? std::filesystem::path() : frames;
  po.video = a.noVideo ? std::filesystem::path() : dir / (sc.name + ".mp4");
  po.width = a.width;
  po.height = a.height;
  po.fps = a.fps;
  po.pngThreads = 1;
  Progress progress(count, a.run.quiet);
  double drawSeconds = 0.0;
  // Ctrl-C or SIGTERM: finish the frame under way, close the video so that it plays, say so.
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
  int drawn = 0;
  {
    fp::FramePipeline pipeline(po);
    for (int k = 0; k < count && !gStop; ++k, ++drawn) {
      const double t = k / a.fps;
      const auto t0 = std::chrono::steady_clock::now();
      renderer.draw(scene.frame(t, scene.camera(a.camera, t, aspect)));
      const fp::Image& img = renderer.readBack();
      drawSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!a.noFrames || !a.noVideo) pipeline.push(img, k);
      if (k % 10 == 0) progress.update(k);
    }
    pipeline.finish();
  }
  progress.done();
  if (gStop) {
    fp::writeFileAtomic(
        dir / "report.json",
        fp::reportJson(model, tr, rep, {sc.name, a.engine == "bullet" ? "bullet" : "rk4", true},
                       a.engine == "bullet" ? &validation : nullptr));
    std::cerr << "findpath: render interrupted after " << drawn << " of " << count
              << " frames; the video and the frames hold those\n";
    return 130;
  }
  renderer.draw(scene.poster(scene.camera(a.camera == "orbit" ? "iso" : a.camera, 0.0, aspect)));
  fp::writePng(dir / (sc.name + ".png"), renderer.readBack());
  const bool bullet = a.engine == "bullet";
  const std::string verdict = bullet ? verdictLine(tr, validation) : rk4Verdict(tr, rep);
  if (!a.run.noPlots) {
    writeRunPage(dir, model, tr, rep, bullet ? &validation : nullptr, a.engine, verdict,
                 tr.failure.empty() && (!bullet || validation.collisionFree()));
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!a.run.quiet) {
    std::cout << sc.name << ": " << count << " frames at " << a.width << "x" << a.height << ", "
              << num(a.fps) << " frames/s of simulated time, camera " << a.camera << ", engine "
              << a.engine << " (" << context->kind() << ", " << renderer.glRenderer() << ")\n"
              << "  drawing and read-back: " << num(count / drawSeconds, 3)
              << " frames/s; whole job " << num(total, 3) << " s\n";
    std::cout << "  " << verdict << "\n";
    std::cout << "wrote " << (dir / (sc.name + ".png")).string();
    if (!a.noVideo) std::cout << ", " << po.video.string();
    if (!a.noFrames) std::cout << ", " << frames.string() << "/frame_*.png";
    std::cout << "\n";
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "findpath: n objects steered to their targets in 3D by Liapunov feedback controllers\n"
      "(Solving the Three-Dimensional Findpath Problem via Liapunov's Method).\n"
      "Exit codes: 0 success, 1 the run failed, 2 bad input or usage."};
  app.require_subcommand(1);
  // A dead ffmpeg must be an error from write(), not a silent death by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  RunArgs run;
  CLI::App* sim =
      app.add_subcommand("simulate",
                         "Integrate a scenario with RK4 (the paper's method); write trajectory.csv "
                         "and report.json");
  addRunOptions(sim, run);
  sim->add_option("--sample-every", run.sampleEvery,
                  "Keep every K-th step in the trajectory (default 1: every step)")
      ->check(atLeast(1.0));
  ValidateArgs val;
  CLI::App* vc = app.add_subcommand(
      "validate",
      "Run scenarios in Bullet Physics beside the RK4 reference: Bullet's own contact detection "
      "judges whether any two solids touched. Exit 0 collision-free, 1 contact, 2 bad input.");
  vc->add_option("scenarios", val.scenarios,
                 "Scenario files (several give one line each and a table)")
      ->required();
  vc->add_option("--controller", val.controller,
                 "gradient (default) or paper; overrides the scenario")
      ->check(CLI::IsMember({"gradient", "paper"}));
  vc->add_option("--avoidance", val.avoidance, "point (default) or solid; overrides the scenario")
      ->check(CLI::IsMember({"point", "solid"}));
  vc->add_option(
        "--physics-step", val.physicsStep,
        "Bullet substep H in seconds, a divisor of the scenario step (default: the largest "
        "for which no body moves more than 10% of the smallest radius per substep)")
      ->check(atLeast(0.0, true));
  vc->add_flag("--contact-response", val.contactResponse,
               "Let Bullet resolve contacts physically (default: it only observes)");
  vc->add_option("--out", val.out,
                 "Output folder (default renders/<scenario name>/; with several scenarios, "
                 "DIR/<scenario name>/)");
  vc->add_option("--threads", val.threads, "Controller threads (default 0: all cores)")
      ->check(atLeast(0.0));
  vc->add_flag("-q,--quiet", val.quiet, "Print nothing but errors");
  vc->add_flag("--no-plots", val.noPlots, "Skip plots/ and index.html (they need gnuplot)");
  RenderArgs ren;
  CLI::App* rc = app.add_subcommand(
      "render",
      "Render a run off-screen (OSMesa, no display): PNG frames, an H.264 video and a poster of "
      "the whole paths");
  addRunOptions(rc, ren.run);
  rc->add_option("--engine", ren.engine, "bullet (default: contacts drawn as they happen) or rk4")
      ->check(CLI::IsMember({"rk4", "bullet"}));
  rc->add_option("--width", ren.width, "Image width in pixels, even (default 1280)")
      ->check(within(16, 8192));
  rc->add_option("--height", ren.height, "Image height in pixels, even (default 720)")
      ->check(within(16, 8192));
  rc->add_option("--fps", ren.fps, "Frames per second of simulated time (default 30)")
      ->check(within(1.0, 240.0));
  rc->add_option("--camera", ren.camera,
                 "iso (default), top, front, side, orbit, or a view the scenario defines");
  rc->add_option("--physics-step", ren.physicsStep, "Bullet substep (see validate)")
      ->check(atLeast(0.0, true));
  rc->add_option("--gl", ren.gl, "osmesa (default) or egl (surfaceless)")
      ->check(CLI::IsMember({"osmesa", "egl"}));
  rc->add_flag("--no-frames", ren.noFrames, "Skip the PNG frames");
  rc->add_flag("--no-video", ren.noVideo, "Skip the video");
  rc->add_flag("--ghost", ren.ghost, "Draw each whole path faintly from the start");
  SweepArgs sw;
  CLI::App* swc = app.add_subcommand(
      "sweep",
      "The parameter study of section VII: run every combination of the varied parameters, in "
      "parallel, and write sweep.csv and plots of each outcome against each parameter");
  addRunOptions(swc, sw.run);
  swc->add_option(
         "--vary", sw.vary,
         "NAME=V1,V2,... with NAME alpha, beta, convergence:OBJECT (rho = gamma = upsilon), "
         "alpha:OBJECT/AVOID or beta:OBJECT/OBJECT; repeat for a grid (the first varies slowest)")
      ->required();
  swc->add_option("--engine", sw.engine,
                  "rk4 (default) or bullet for the metrics; collision_free is always Bullet's")
      ->check(CLI::IsMember({"rk4", "bullet"}));
  swc->add_option("--jobs", sw.jobs,
                  "Runs in parallel (default 0: all cores); the CSV is the same for any value")
      ->check(atLeast(0.0));
#ifdef FINDPATH_WITH_VIEWER
  fp::ViewOptions vw;
  CLI::App* vwc = app.add_subcommand(
      "view",
      "Watch a scenario live in a window: Bullet steps in real time with the Liapunov plug-in "
      "(F1 in the window lists the keys)");
  vwc->add_option("scenario", vw.scenario, "Scenario file (reloaded when it changes)")->required();
  vwc->add_option("--controller", vw.controller, "gradient or paper")
      ->check(CLI::IsMember({"gradient", "paper"}));
  vwc->add_option("--avoidance", vw.avoidance, "point or solid")
      ->check(CLI::IsMember({"point", "solid"}));
  vwc->add_option("--camera", vw.camera,
                  "The first view (iso, top, front, side, orbit or the scenario's)");
  vwc->add_option("--width", vw.width, "Window width (default 1280)")->check(within(64, 8192));
  vwc->add_option("--height", vw.height, "Window height (default 720)")->check(within(64, 8192));
  vwc->add_option("--frames", vw.frames,
                  "Run N frames (1/60 s each) and exit: for scripts and tests")
      ->check(atLeast(1.0));
  vwc->add_option("--screenshot", vw.screenshot, "Write the last frame to this PNG");
  vwc->add_option("--keys", vw.keys,
                  "Press keys at frames: KEY@FRAME,... (space right R + - T L C A V P F1 Esc)");
  vwc->add_option("--report", vw.report, "Write the end state as JSON");
  vwc->add_flag("-q,--quiet", vw.quiet, "Print nothing but errors");
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (sim->parsed()) return simulate(run);
    if (vc->parsed()) return validate(val);
    if (rc->parsed()) return render(ren);
    if (swc->parsed()) return sweep(sw);
#ifdef FINDPATH_WITH_VIEWER
    if (vwc->parsed()) return fp::runViewer(vw);
#endif
  } catch (const fp::ScenarioError& e) {
    std::cerr << "findpath: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const fp::OutputError& e) {
    std::cerr << "findpath: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const fp::ContextError& e) {
    std::cerr << "findpath: no off-screen OpenGL: " << e.what() << "\n";
    return kExitFailed;
  } catch (const fp::RenderError& e) {
    std::cerr << "findpath: rendering failed: " << e.what() << "\n";
    return kExitFailed;
  } catch (const fp::MediaError& e) {
    std::cerr << "findpath: " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::bad_alloc&) {
    // The estimates refuse what is known to be too large up front; this is what they missed.
    std::cerr << "findpath: out of memory (try a shorter run, a larger step or fewer --jobs)\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "findpath: unexpected error: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitBadInput;
}

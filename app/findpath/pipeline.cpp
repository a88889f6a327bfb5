#include "pipeline.hpp"

#include "verdict.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "findpath/core/format.hpp"
#include "findpath/core/integrator.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/core/validation.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/io/trajectory_reader.hpp"
#include "findpath/media/png.hpp"
#include "findpath/media/report_page.hpp"
#include "findpath/media/run_plots.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/platform/memory.hpp"
#include "findpath/render/renderer.hpp"
#include "findpath/render/scene_builder.hpp"
#include "verdict.hpp"

namespace findpath {

void applyOverrides(Scenario& sc, const std::string& controller, const std::string& avoidance) {
  if (controller == "gradient") sc.controller = ControllerKind::Gradient;
  if (controller == "paper") sc.controller = ControllerKind::Paper;
  if (avoidance == "point") sc.avoidance = AvoidanceKind::Point;
  if (avoidance == "solid") sc.avoidance = AvoidanceKind::Solid;
}

Scenario loadScenarioWith(const RunOptions& options) {
  Scenario sc = loadScenario(options.scenario);
  applyOverrides(sc, options.controller, options.avoidance);
  return sc;
}

Model compileModel(const Scenario& scenario, const std::string& file) {
  // A scenario made in code (tuned, varied, generated) meets the bounds a file does.
  checkScenarioRanges(scenario, file);
  try {
    return Model(scenario, availableMemory());
  } catch (const ScenarioError& e) {
    throw e.inFile(file);
  } catch (const MemoryError& e) {
    throw e.inFile(file);
  }
}

void noteReplacedNames(const std::string& command, const std::string& file,
                       const std::vector<std::string>& replaced) {
  if (replaced.empty()) return;
  constexpr size_t kNamed = 3;
  std::cerr << "findpath: " << command << ": " << file << ": the font (" << defaultFontFile()
            << ") has no letters for "
            << countOf(static_cast<long long>(replaced.size()), "name", "names")
            << "; the pictures draw ";
  for (size_t k = 0; k < replaced.size() && k < kNamed; ++k)
    std::cerr << (k ? ", " : "") << replaced[k];
  if (replaced.size() > kNamed)
    std::cerr << " and " << replaced.size() - kNamed << " more by their fields";
  std::cerr << " (report.json and the files keep the names whole)\n";
}

const char* toString(EngineKind engine) {
  return engine == EngineKind::Bullet ? "bullet" : "rk4";
}

void checkRun(const Model& model, const EngineOptions& options, const std::string& file,
              MemoryRemedy remedy, int parallelRuns) {
  if (options.bullet() && options.physicsStep > 0.0) {
    const std::string problem = physicsStepProblem(model, options.physicsStep);
    if (!problem.empty()) throw UsageError("--physics-step", problem);
  }
  // Only what is kept in memory counts: the files are streamed.
  if (options.keepEvery <= 0) return;
  const double available = availableMemory();
  try {
    requireTrajectoryMemory(model, options.keepEvery, parallelRuns, available);
  } catch (const MemoryError& e) {
    std::string expected = e.expected();
    if (remedy == MemoryRemedy::Jobs) {
      const double runs = std::floor(kMemoryShare * available / (e.need() / parallelRuns));
      if (runs >= 1.0) expected += ", or fewer runs at once with --jobs " + formatNumber(runs, 12);
    }
    throw e.withExpected(expected).inFile(file);
  }
}

RunResult runEngines(const Model& model, const EngineOptions& options, ThreadPool* pool,
                     std::vector<StepObserver*> sinks) {
  RunResult run;
  run.engine = options.engine;
  const auto start = std::chrono::steady_clock::now();
  // Metrics on every step of the reported engine; the samples only thin what is stored.
  RunMonitor monitor(model, stepCount(model), pool);
  Recorder kept(run.trajectory, options.keepEvery);
  if (options.keepEvery > 0) {
    run.trajectory.reserve(stepCount(model) / options.keepEvery + 2, model.objectCount());
    sinks.push_back(&kept);
  }
  sinks.push_back(&monitor);
  Observers observers(std::move(sinks));
  // findpath's own integration always runs: the reported run, or the judge's reference.
  Integrator integrator(model, pool);
  std::unique_ptr<BulletSession> session;
  if (options.bullet()) {
    BulletOptions bo;
    bo.physicsStep = options.physicsStep;
    bo.contactResponse = options.contactResponse;
    bo.clearanceQueries = options.clearanceQueries;
    bo.pool = pool;
    session = std::make_unique<BulletSession>(model, bo);
  }
  const bool reportBullet = options.engine == EngineKind::Bullet;
  Engine& reported = reportBullet ? static_cast<Engine&>(*session) : integrator;
  Engine* judge = reportBullet ? static_cast<Engine*>(&integrator) : session.get();
  LoopOptions lo = options.loop;
  if (options.progress) {
    lo.progress = [&](const Data& d) { options.progress->sample(d, reported.currentStep()); };
    lo.tick = [&](double t) { options.progress->tick(t); };
  }
  const LoopResult loop = runSamples(model, reported, judge, observers, lo);
  if (options.progress) options.progress->finish();
  kept.finish();
  run.failure = loop.failure;
  run.failed = loop.failed;
  run.trajectory.failure = run.failure;
  if (judge) {
    run.judgeFailure = loop.judgeFailure;
    run.judgeFailed = loop.judgeFailed;
    run.judgeEnd = loop.judgeEnd;
  }
  run.end = loop.end;
  run.interrupted = loop.interrupted;
  run.integration = integrator.stats();
  if (session) {
    Validation val = session->validation();
    val.deviationFromRk4 = loop.deviation;
    run.validation = std::move(val);
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.report = monitor.finish();
  return run;
}

std::filesystem::path outputDir(const std::string& out, const std::string& scenarioName,
                                const std::string& suffix) {
  return out.empty() ? std::filesystem::path("renders") / (scenarioName + suffix)
                     : std::filesystem::path(out);
}

TrajectoryFormat trajectoryFormat(const std::string& choice, const Model& model, int sampleEvery,
                                  const std::filesystem::path& dir) {
  const double samples = trajectorySamples(model, sampleEvery);
  // The rows a whole run writes: step 0, every K-th step, and the last step.
  const int steps = stepCount(model), every = std::max(1, sampleEvery);
  const double rows =
      (steps / every + 1.0 + (steps % every != 0 ? 1.0 : 0.0)) * model.objectCount();
  TrajectoryFormat f = choice == "csv"    ? TrajectoryFormat::Csv
                       : choice == "npy"  ? TrajectoryFormat::Npy
                       : choice == "none" ? TrajectoryFormat::None
                       : rows <= 1e6      ? TrajectoryFormat::Csv
                                          : TrajectoryFormat::Npy;
  const double need = trajectoryFileBytes(f, model, samples);
  const double free = availableDisk(dir);
  if (free > 0.0 && need > 0.9 * free) {
    char count[32];
    std::snprintf(count, sizeof count, "%.0f", samples);
    throw OutputError(
        dir.string() + ": writing " + count + " samples of " + std::to_string(model.objectCount()) +
        " objects to " + trajectoryFiles(f) + " needs about " + formatBytes(need) +
        ", and the disk there has " + formatBytes(free) +
        " free; expected a larger --sample-every" +
        (f == TrajectoryFormat::Csv ? ", --trajectory npy (less than half the size)" : "") +
        " or --trajectory none");
  }
  return f;
}

std::string runReportJson(const Model& model, const RunResult& run, TrajectoryFormat format,
                          bool interrupted) {
  RunInfo info;
  info.scenario = model.name();
  info.engine = toString(run.engine);
  info.interrupted = interrupted;
  info.trajectory = trajectoryFiles(format);
  info.samples = run.samples;
  info.integration = run.integration;
  info.failure = run.failure;
  auto whose = [&](const StepFailure& f) {
    std::vector<std::string> names;
    for (int i : f.objects) names.push_back(model.objectName(i));
    return names;
  };
  info.failureKind = kindName(run.failed.kind);
  info.failureObjects = whose(run.failed);
  info.end = run.end;
  if (run.validation) {
    info.judge = run.engine == EngineKind::Bullet ? "rk4" : "bullet";
    info.judgeFailure = run.judgeFailure;
    info.judgeFailureKind = kindName(run.judgeFailed.kind);
    info.judgeFailureObjects = whose(run.judgeFailed);
    info.judgeEnd = run.judgeFailure.empty() ? run.end : run.judgeEnd;
  }
  return reportJson(
      model, run.report, info,
      run.engine == EngineKind::Bullet && run.validation ? &*run.validation : nullptr);
}

void writeRunFiles(const std::filesystem::path& dir, const Model& model, const RunResult& run,
                   TrajectoryFormat format, bool interrupted) {
  writeFileAtomic(dir / "report.json", runReportJson(model, run, format, interrupted));
}

namespace {

// Whether `file`, of a name a run writes, is findpath's own by its content (the page by its title,
// the CSV trajectory by its header, the report by its keys); the .npy files and the plots are
// taken for findpath's where the folder's report.json is (`runFolder`).
bool writtenByFindpath(const std::filesystem::path& file, bool runFolder) {
  std::ifstream in(file, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const std::string name = file.filename().string();
  if (name == "index.html") return head.find("<title>findpath: ") != std::string::npos;
  if (name == "trajectory.csv") return head.rfind("t,object,x,y,z,vx,vy,vz,ux,uy,uz\n", 0) == 0;
  if (name == "report.json")
    return head.find("\"engine\"") != std::string::npos &&
           head.find("\"liapunov\"") != std::string::npos;
  return runFolder;  // trajectory.npy and time.npy, and the plots
}

}  // namespace

namespace {

// The files a run writes into its folder.
std::vector<std::filesystem::path> runFiles() {
  std::vector<std::filesystem::path> owned = {"report.json", "trajectory.csv", "trajectory.npy",
                                              "time.npy", "index.html"};
  for (const char* name : {"three.min.js", "OrbitControls.js", "replay.js", "data.js"})
    owned.push_back(std::filesystem::path("replay") / name);
  for (const std::string& name : runPlotNames()) {
    for (const char* ext : {".png", ".dat", ".gp"})
      owned.push_back(std::filesystem::path("plots") / (name + ext));
  }
  return owned;
}

}  // namespace

void checkRunFolder(const std::filesystem::path& dir, bool plots) {
  std::error_code ec;
  // A study's folder is the study's: a run's report.json would replace the one that says which
  // sweep or tune its rows belong to.
  for (const char* table : {"sweep.csv", "tune.csv"}) {
    if (std::filesystem::exists(dir / table, ec)) {
      throw OutputError(dir.string() + ": holds a " +
                        std::string(table == std::string("sweep.csv") ? "sweep" : "tune") +
                        "'s files (" + table +
                        ", report.json); a run would overwrite its report: expected another --out");
    }
  }
  if (plots && std::filesystem::exists(dir / "plots", ec) &&
      !std::filesystem::is_directory(dir / "plots", ec)) {
    throw OutputError((dir / "plots").string() +
                      ": is a file where findpath writes its plots folder; expected it moved "
                      "away, --no-plots, or another --out");
  }
  for (const std::filesystem::path& p : runFiles()) {
    if (std::filesystem::is_directory(dir / p, ec)) {
      throw OutputError((dir / p).string() +
                        ": is a folder where findpath writes a file; expected it moved away, or "
                        "another --out");
    }
  }
}

void prepareRunFolder(const std::filesystem::path& dir, bool plots) {
  checkRunFolder(dir, plots);
  prepareOutputDir(dir);
  std::error_code ec;
  // A plots/ that links elsewhere is not emptied: what it holds is outside DIR.
  const bool plotsHere = !std::filesystem::is_symlink(dir / "plots", ec);
  const bool runFolder = std::filesystem::is_regular_file(dir / "report.json", ec) &&
                         writtenByFindpath(dir / "report.json", false);
  std::vector<std::filesystem::path> files = runFiles();
  if (runFolder) {
    // What an earlier render there drew: its poster and video (named after the scenario its
    // report names) and its frames; they would otherwise sit beside this run's files.
    try {
      std::ifstream in(dir / "report.json", std::ios::binary);
      const nlohmann::json doc = nlohmann::json::parse(in);
      const std::string name = doc.at("scenario").get<std::string>();
      if (!name.empty() && name.find('/') == std::string::npos && name != "." && name != "..") {
        files.emplace_back(name + ".png");
        files.emplace_back(name + ".mp4");
      }
    } catch (const nlohmann::json::exception&) {
    }
    if (std::filesystem::is_directory(dir / "frames", ec) &&
        !std::filesystem::is_symlink(dir / "frames", ec)) {
      for (const auto& e : std::filesystem::directory_iterator(dir / "frames", ec)) {
        const std::string f = e.path().filename().string();
        if (f.rfind("frame_", 0) == 0 && e.path().extension() == ".png")
          files.push_back(std::filesystem::path("frames") / f);
      }
    }
  }
  for (const std::filesystem::path& p : files) {
    if (!std::filesystem::exists(dir / p, ec)) continue;  // none (or plots/ is a file)
    if (*p.begin() == "plots" && !plotsHere) continue;
    if (!std::filesystem::is_symlink(dir / p, ec) && !writtenByFindpath(dir / p, runFolder))
      continue;
    if (!std::filesystem::remove(dir / p, ec) && ec) {
      throw OutputError((dir / p).string() +
                        ": an earlier run's file cannot be removed: " + ec.message());
    }
  }
  if (plotsHere && std::filesystem::is_directory(dir / "plots", ec))
    std::filesystem::remove(dir / "plots", ec);  // only where it is empty now
  for (const char* sub : {"replay", "frames"}) {
    if (std::filesystem::is_directory(dir / sub, ec) && !std::filesystem::is_symlink(dir / sub, ec))
      std::filesystem::remove(dir / sub, ec);  // likewise
  }
}

RunResult runRecorded(const Model& model, const EngineOptions& options, ThreadPool* pool,
                      const std::filesystem::path& dir, TrajectoryFormat format) {
  TrajectoryFile file(dir, format, model, options.sampleEvery);
  RunResult run = runEngines(model, options, pool, {&file});
  file.finish();
  run.samples = file.samples();
  return run;
}

std::vector<ReplayCamera> replayCameras(const SceneBuilder& scene, double aspect) {
  std::vector<ReplayCamera> cameras;
  for (const std::string& name : scene.cameraNames()) {
    if (name == "orbit") continue;  // it turns with the time
    const CameraView c = scene.camera(name, 0.0, aspect);
    cameras.push_back({name, c.eye, c.target, c.up, c.fovY});
  }
  return cameras;
}

namespace {

// The replay's presets framed as render frames them, from the samples of DIR's trajectory file
// (a crowd's from a few of them: render frames a crowd on 32 times of its run).
std::vector<ReplayCamera> framedCameras(const std::filesystem::path& dir, const Model& m,
                                        const RunResult& run, const std::vector<ViewSpec>& views) {
  const SceneStyle style;
  if (run.trajectory.samples() > 0) {
    return replayCameras(SceneBuilder(m, run.trajectory, run.report, nullptr, views, style),
                         16.0 / 9.0);
  }
  TrajectoryReader reader(dir, m.objectCount());
  const int n = m.objectCount(), written = reader.samples();
  const int keep = isCrowd(n) ? std::clamp(static_cast<int>(1e6 / n), 2, 32) : written;
  Trajectory tr;
  tr.reserve(std::min(keep, written), n);
  Points x, v, u;
  for (int k = 0; k < std::min(keep, written); ++k) {
    const int s =
        keep >= written
            ? k
            : static_cast<int>(std::lround(static_cast<double>(k) * (written - 1) / (keep - 1)));
    reader.read(s, x, v, u);
    tr.append(reader.time()[s], x, v, u);
  }
  return replayCameras(SceneBuilder(m, tr, run.report, nullptr, views, style), 16.0 / 9.0);
}

// DIR/replay/ for the page, or why not (a note on the page, and a warning where something
// failed that should not have).
std::optional<ReplaySummary> writePageReplay(const std::filesystem::path& dir, const Model& m,
                                             const RunResult& run, const PageMedia& media,
                                             std::vector<std::string>& notes) {
  std::error_code ec;
  if (!std::filesystem::exists(dir / "trajectory.csv", ec) &&
      !std::filesystem::exists(dir / "trajectory.npy", ec)) {
    notes.push_back("No 3D replay: the run wrote no trajectory (--trajectory none).");
    return std::nullopt;
  }
  try {
    ReplayLook look;
    const int n = m.objectCount();
    look.crowd = isCrowd(n);
    for (int i = 0; i < std::min(n, kFewObjects); ++i) {
      const Rgba c = SceneBuilder::objectColour(i);
      look.objectColours.push_back({c(0), c(1), c(2)});
    }
    for (int k = 0; k <= 24; ++k) {
      const Rgba c = SceneBuilder::progressColour(k / 24.0);
      look.progressColours.push_back({c(0), c(1), c(2)});
    }
    look.cameras = media.cameras.empty() ? framedCameras(dir, m, run, media.views) : media.cameras;
    look.poster = media.replayPoster;
    if (run.validation) look.contacts = run.validation->contacts;
    for (const ObjectResult& o : run.report.objects) look.timeToTarget.push_back(o.timeToTarget);
    return writeReplay(dir, m, look);
  } catch (const std::exception& e) {
    notes.push_back(std::string("The 3D replay was skipped: ") + e.what());
    std::cerr << "findpath: warning: the 3D replay was skipped: " << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace

bool writeRunPage(const std::filesystem::path& dir, const Model& m, const RunResult& run,
                  const Verdict& verdict, const PageMedia& media) {
  const Report& rep = run.report;
  const Validation* val = run.validation ? &*run.validation : nullptr;
  PageContent page;
  bool plotted = true;
  try {
    page.plots = writeRunPlots(dir / "plots", m, rep, val);
  } catch (const MediaError& e) {
    plotted = false;
    page.notes.push_back(std::string("The plots were skipped: ") + e.what());
    std::cerr << "findpath: warning: the plots were skipped: " << e.what() << "\n";
  }
  page.title = m.name();
  page.verdict = verdict.line;
  page.tone = verdict.tone == Tone::Good      ? PageTone::Good
              : verdict.tone == Tone::Warning ? PageTone::Warning
                                              : PageTone::Bad;
  const Clearance& c = rep.solidClearance;
  page.facts = {
      {"engine", toString(run.engine)},
      {"controller", toString(m.controller())},
      {"avoidance", toString(m.avoidance())},
      {"duration", formatNumber(m.duration()) + " s, step " + formatNumber(m.step()) + " s"},
      {"L", formatNumber(rep.liapunov.initial, 6) + " -> " + formatNumber(rep.liapunov.final, 3) +
                (rep.liapunov.monotone
                     ? ", never rose"
                     : ", rose by up to " + formatNumber(rep.liapunov.maxIncrease, 3))},
      {"closest, surface to surface", c.known() ? c.a + "-" + c.b + " " + formatNumber(c.value) +
                                                      " at t = " + formatNumber(c.t) + " s"
                                                : "no pairs"}};
  if (val) {
    page.facts.push_back({"deviation from RK4", formatNumber(val->deviationFromRk4, 3)});
    page.facts.push_back(
        {"physics substep", val->bound.automatic && val->substeps > 0
                                ? formatNumber(run.end / static_cast<double>(val->substeps), 3) +
                                      " s on average (automatic), the shortest " +
                                      formatNumber(val->bound.physicsStep, 3) + " s"
                                : formatNumber(val->bound.physicsStep, 3) + " s"});
  }
  int arrived = 0, stalled = 0;
  for (const ObjectResult& o : rep.objects) arrived += o.arrived, stalled += o.stalled.has_value();
  page.facts.push_back(
      {"arrived", std::to_string(arrived) + " of " + std::to_string(rep.objects.size()) +
                      (stalled ? ", " + std::to_string(stalled) + " stalled" : "")});
  // What the run asked of the vehicles, and the limits, as the console says them: top speed,
  // largest |u|, paths, makespan and flowtime; whether the limits held.
  const std::string vehicles =
      vehicleLine(m, rep, run.failure.empty() ? std::nullopt : std::optional(run.end));
  const size_t cut = vehicles.find("\n  limits: ");
  page.facts.push_back({"vehicles", vehicles.substr(std::string("vehicles: ").size(),
                                                    cut == std::string::npos
                                                        ? std::string::npos
                                                        : cut - std::string("vehicles: ").size())});
  if (cut != std::string::npos)
    page.facts.push_back({"limits", vehicles.substr(cut + std::string("\n  limits: ").size())});
  page.header = {
      "object",      "arrived",     "time to target (s)",          "final distance to target",
      "path length", "largest |u|", "closest (surface to surface)"};
  // Many objects: the ones that did worst (not arrived first, then the closest approaches).
  std::vector<const ObjectResult*> shown;
  for (const ObjectResult& o : rep.objects) shown.push_back(&o);
  if (shown.size() > kObjectsShownOneByOne) {
    std::stable_sort(shown.begin(), shown.end(), [](const ObjectResult* a, const ObjectResult* b) {
      if (a->arrived != b->arrived) return !a->arrived;
      return a->minClearance < b->minClearance;
    });
    page.notes.push_back("The table shows the " + std::to_string(kObjectsShownOneByOne) +
                         " objects that did worst of " + std::to_string(shown.size()) +
                         "; report.json holds them all.");
    shown.resize(kObjectsShownOneByOne);
  }
  for (const ObjectResult* o : shown) {
    page.rows.push_back({o->name,
                         o->arrived   ? "yes"
                         : o->stalled ? "no, stalled since t = " + formatNumber(o->stalled->since)
                                      : "no",
                         o->timeToTarget ? formatNumber(*o->timeToTarget) : "never",
                         formatNumber(o->finalDistanceToTarget, 3), formatNumber(o->pathLength, 5),
                         formatNumber(o->maxControl, 4), formatNumber(o->minClearance, 4)});
  }
  page.replay = writePageReplay(dir, m, run, media, page.notes);
  page.poster = media.poster;
  page.video = media.video;
  writeReportPage(dir / "index.html", page);
  return plotted;
}

}  // namespace findpath

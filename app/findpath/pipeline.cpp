#include "pipeline.hpp"

#include <chrono>
#include <cmath>

#include "findpath/core/format.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/report_page.hpp"
#include "findpath/media/run_plots.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/platform/memory.hpp"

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
  try {
    return Model(scenario, availableMemory());
  } catch (const ScenarioError& e) {
    throw e.inFile(file);
  } catch (const MemoryError& e) {
    throw e.inFile(file);
  }
}

const char* toString(Engine engine) {
  return engine == Engine::Bullet ? "bullet" : "rk4";
}

void checkRun(const Model& model, const EngineOptions& options, const std::string& file,
              MemoryRemedy remedy, int parallelRuns) {
  if (options.bullet() && options.physicsStep > 0.0) {
    const std::string problem = physicsStepProblem(model, options.physicsStep);
    if (!problem.empty()) throw UsageError("--physics-step", problem);
  }
  // A Bullet run keeps its RK4 reference beside its own trajectory.
  const int copies = (options.bullet() ? 2 : 1) * parallelRuns;
  const double available = availableMemory();
  try {
    requireTrajectoryMemory(model, options.sampleEvery, copies, available);
  } catch (const MemoryError& e) {
    std::string expected = e.expected();
    const double perSample = (1.0 + 9.0 * model.objectCount()) * 8.0;
    if (remedy == MemoryRemedy::SampleEvery) {
      // The smallest K for which the samples fit.
      const double fit = kMemoryShare * available / (copies * perSample) - 2.0;
      const double steps = std::ceil(model.duration() / model.step());
      if (fit >= 2.0 && steps / fit < 2e9) {
        expected += ", or keep every K-th step with --sample-every " +
                    formatNumber(std::ceil(steps / fit), 12);
      }
    } else if (remedy == MemoryRemedy::Jobs) {
      const double runs = std::floor(kMemoryShare * available / (e.need() / parallelRuns));
      if (runs >= 1.0) expected += ", or fewer runs at once with --jobs " + formatNumber(runs, 12);
    }
    throw e.withExpected(expected).inFile(file);
  }
}

RunResult runEngines(const Model& model, const EngineOptions& options, ThreadPool* pool) {
  RunResult run;
  run.engine = options.engine;
  const auto start = std::chrono::steady_clock::now();
  // The RK4 reference: the paper's method, and what Bullet's substep and deviation are set by.
  Trajectory reference = runRk4(model, {options.bullet() ? 1 : options.sampleEvery, pool});
  if (options.bullet()) {
    BulletOptions bo;
    bo.physicsStep = options.physicsStep;
    bo.reference = &reference;
    bo.contactResponse = options.contactResponse;
    bo.clearanceQueries = options.clearanceQueries;
    bo.pool = pool;
    BulletRun bullet = runBullet(model, bo);
    bullet.validation.deviationFromRk4 = largestDeviation(bullet.trajectory, reference);
    bullet.validation.failure = bullet.trajectory.failure;
    run.validation = std::move(bullet.validation);
    run.trajectory = std::move(options.engine == Engine::Bullet ? bullet.trajectory : reference);
  } else {
    run.trajectory = std::move(reference);
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.report = analyse(model, run.trajectory);
  return run;
}

std::filesystem::path outputDir(const std::string& out, const std::string& scenarioName,
                                const std::string& suffix) {
  return out.empty() ? std::filesystem::path("renders") / (scenarioName + suffix)
                     : std::filesystem::path(out);
}

void writeRunFiles(const std::filesystem::path& dir, const Model& model, const RunResult& run,
                   bool interrupted) {
  writeFileAtomic(dir / "trajectory.csv", trajectoryCsv(model, run.trajectory));
  writeFileAtomic(
      dir / "report.json",
      reportJson(model, run.trajectory, run.report,
                 {model.name(), toString(run.engine), interrupted},
                 run.engine == Engine::Bullet && run.validation ? &*run.validation : nullptr));
}

void writeRunPage(const std::filesystem::path& dir, const Model& m, const RunResult& run,
                  const std::string& verdict, bool good, const PageMedia& media) {
  const Report& rep = run.report;
  const Validation* val = run.validation ? &*run.validation : nullptr;
  const auto plots = writeRunPlots(dir / "plots", m, run.trajectory, rep, val);
  PageContent page;
  page.title = m.name();
  page.verdict = verdict;
  page.good = good;
  page.facts = {
      {"engine", toString(run.engine)},
      {"controller", toString(m.controller())},
      {"avoidance", toString(m.avoidance())},
      {"duration", formatNumber(m.duration()) + " s, step " + formatNumber(m.step()) + " s"},
      {"L", formatNumber(rep.liapunov.initial, 6) + " -> " + formatNumber(rep.liapunov.final, 3) +
                (rep.liapunov.monotone
                     ? ", never rose"
                     : ", rose by up to " + formatNumber(rep.liapunov.maxIncrease, 3))},
      {"closest, surface to surface", rep.solidClearance.a + "-" + rep.solidClearance.b + " " +
                                          formatNumber(rep.solidClearance.value) +
                                          " at t = " + formatNumber(rep.solidClearance.t) + " s"}};
  if (val) {
    page.facts.push_back({"deviation from RK4", formatNumber(val->deviationFromRk4, 3)});
    page.facts.push_back({"physics substep", formatNumber(val->bound.physicsStep, 3) + " s"});
  }
  page.header = {"object", "time to target (s)", "final distance to target", "path length",
                 "largest |u|"};
  for (const ObjectResult& o : rep.objects) {
    page.rows.push_back({o.name, o.timeToTarget ? formatNumber(*o.timeToTarget) : "never",
                         formatNumber(o.finalDistanceToTarget, 3), formatNumber(o.pathLength, 5),
                         formatNumber(o.maxControl, 4)});
  }
  page.poster = media.poster;
  page.video = media.video;
  page.plots = plots;
  writeReportPage(dir / "index.html", page);
}

}  // namespace findpath

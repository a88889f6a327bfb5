// findpath simulate: the paper's method, RK4, on one scenario; trajectory.csv, report.json and
// the page.
#include <algorithm>
#include <iostream>
#include <limits>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/core/rk4.hpp"
#include "findpath/io/output.hpp"
#include "pipeline.hpp"
#include "progress.hpp"
#include "verdict.hpp"

namespace findpath {

namespace {

// A certificate residual above this is said as a warning (printSummary).
constexpr double kResidualWarning = 1.0;

struct SimulateArgs {
  RunOptions run;
  int sampleEvery = 1;
  std::string trajectory = "auto";
};

// One line per object, or for many objects a count and the worst few.
void printObjects(const Model& m, const Report& rep) {
  const int n = m.objectCount();
  if (n > kObjectsShownOneByOne) {
    int arrived = 0, stalled = 0;
    double last = 0.0;
    for (const ObjectResult& o : rep.objects) {
      arrived += o.arrived;
      stalled += o.stalled.has_value();
      if (o.timeToTarget) last = std::max(last, *o.timeToTarget);
    }
    std::cout << "  " << arrived << " of " << n << " objects arrived"
              << (arrived ? " (the last inside its target from t = " + formatNumber(last) + " s)"
                          : "")
              << (stalled ? "; " + std::to_string(stalled) + " stalled" : "") << "\n";
    return;
  }
  for (const ObjectResult& o : rep.objects) {
    std::cout << "  " << o.name << ": ";
    if (o.timeToTarget) {
      std::cout << "inside its target from t = " << formatNumber(*o.timeToTarget) << " s";
    } else if (o.leftTarget) {
      std::cout << "left its target at t = " << formatNumber(*o.leftTarget) << " s";
    } else {
      std::cout << "never inside its target";
    }
    std::cout << "; ends " << formatNumber(o.finalDistanceToTarget, 3) << " from the target centre"
              << (o.arrived   ? ""
                  : o.stalled ? ", STALLED"
                              : ", not arrived")
              << "\n";
  }
}

void printSummary(const Model& m, const RunResult& run) {
  const Report& rep = run.report;
  std::cout << m.name() << ": " << toString(m.integrator()) << ", " << toString(m.controller())
            << " controller, " << toString(m.avoidance()) << " avoidance"
            << (m.local() ? ", local L (range " + formatNumber(m.interactionRange()) + ")" : "")
            << (m.gyroscopic() > 0.0 ? ", gyroscopic " + formatNumber(m.gyroscopic()) : "") << ", "
            << stepCount(m) << " steps of " << formatNumber(m.step()) << " s over "
            << formatNumber(m.duration()) << " s";
  if (m.integrator() == IntegratorKind::Adaptive) {
    const IntegrationStats& s = run.integration;
    std::cout << " (" << s.steps << " adaptive steps, "
              << s.rejectedForError + s.rejectedForCertificate
              << " rejected: " << s.rejectedForCertificate << " by the certificate)";
  }
  std::cout << " in " << formatNumber(run.seconds, 3) << " s\n";
  printObjects(m, rep);
  auto clearance = [](const char* sense, const Clearance& c) {
    if (!c.known()) {
      std::cout << "  closest (" << sense << "): no pairs\n";
      return;
    }
    std::cout << "  closest (" << sense << "): " << c.a << " to " << c.b << ", "
              << formatNumber(c.value) << " at t = " << formatNumber(c.t) << " s"
              << (c.value < 0 ? "  OVERLAP" : "") << "\n";
  };
  clearance("centre to surface", rep.pointClearance);
  clearance("surface to surface", rep.solidClearance);
  const LiapunovSummary& l = rep.liapunov;
  std::cout << "  L: " << formatNumber(l.initial, 6) << " -> " << formatNumber(l.final, 3) << ", "
            << (l.monotone ? "never rose" : "ROSE by up to " + formatNumber(l.maxIncrease, 3))
            << "; certificate residual " << formatNumber(l.certificateResidual, 2) << "\n";
  // Under the gradient controller dL/dt is the dissipation the controller gives, exactly; the
  // residual compares it with L's differences over the samples, so it is O(step^2) where the
  // samples resolve L. Far above 1 they do not (a start just under a top speed, a pair at its
  // barrier): said, with where.
  if (m.controller() == ControllerKind::Gradient && l.certificateResidual > kResidualWarning) {
    std::cout << "  warning: certificate residual " << formatNumber(l.certificateResidual, 2)
              << " at t = " << formatNumber(l.certificateResidualAt) << " s: L's rate over the "
              << "samples there is not the dissipation the controller gives (L changes faster "
                 "than samples "
              << formatNumber(m.step()) << " s apart show); a smaller step shows whether the "
              << "certificate holds there\n";
  }
  std::cout << "  "
            << vehicleLine(m, rep, run.failure.empty() ? std::nullopt : std::optional(run.end))
            << "\n";
}

int simulate(const SimulateArgs& a) {
  const Scenario sc = loadScenarioWith(a.run);
  const Model model = compileModel(sc, a.run.scenario);
  EngineOptions eo;
  eo.sampleEvery = a.sampleEvery;
  // Refused before anything is allocated or written: a run whose samples would not fit.
  checkRun(model, eo, a.run.scenario, MemoryRemedy::SampleEvery);
  const std::filesystem::path dir = outputDir(a.run.out, sc.name);
  const TrajectoryFormat format = trajectoryFormat(a.trajectory, model, a.sampleEvery, dir);
  prepareRunFolder(dir, !a.run.noPlots);
  ThreadPool pool(a.run.threads);
  // Ctrl-C or SIGTERM: the step under way ends the run; its files hold the samples so far.
  catchStopSignals();
  eo.loop.stop = &stopFlag();
  RunProgress progress("simulate", model, a.run.quiet,
                       "\"integrator\": \"adaptive\" or a larger \"step\", or max_speed and "
                       "max_acceleration limits in the scenario");
  eo.progress = &progress;
  const RunResult run = runRecorded(model, eo, &pool, dir, format);
  writeRunFiles(dir, model, run, format, run.interrupted);
  if (run.interrupted) {
    std::cerr << "findpath: simulate interrupted at t = " << formatNumber(run.end) << " s of "
              << formatNumber(model.duration()) << " s; report.json says so"
              << (format == TrajectoryFormat::None
                      ? ""
                      : ", and " + trajectoryFiles(format) +
                            (format == TrajectoryFormat::Csv ? " holds" : " hold") +
                            " the samples up to then")
              << "\n";
    return kExitInterrupted;
  }
  if (stopFlag()) {
    // The signal came after the run's last step: its files are whole, only the page is not.
    std::cerr << "findpath: simulate interrupted after the run's end (t = " << formatNumber(run.end)
              << " s): report.json"
              << (format == TrajectoryFormat::None ? "" : " and " + trajectoryFiles(format))
              << (format == TrajectoryFormat::None ? " is" : " are") << " whole"
              << (a.run.noPlots ? "" : "; plots/ and index.html were not drawn") << "\n";
    return kExitInterrupted;
  }
  const Verdict verdict = verdictOf(model, run);
  PageMedia media;
  media.views = sc.views;
  const bool plotted = a.run.noPlots || writeRunPage(dir, model, run, verdict, media);
  if (!a.run.quiet) {
    printSummary(model, run);
    std::cout << "  " << verdict.line << "\n";
    std::cout << "wrote "
              << (format == TrajectoryFormat::None
                      ? ""
                      : (dir / trajectoryFiles(format)).string() + ", ")
              << (dir / "report.json").string()
              << (a.run.noPlots ? ""
                  : plotted     ? ", plots/ and index.html"
                                : " and index.html (without plots)")
              << "\n";
  }
  if (!run.failure.empty()) {
    std::cerr << "findpath: " << a.run.scenario << ": the run failed: " << run.failure << "\n";
  }
  return verdict.code;
}

}  // namespace

Command addSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Integrate a scenario with RK4 (the paper's method); write trajectory.csv and report.json");
  addRunOptions(cmd, args->run);
  exitCodes(cmd,
            "0 no overlap and every object arrived; 1 an overlap, or the run failed (it diverged "
            "or left D(L)); 3 no overlap, but some object did not arrive (stalled, or still on "
            "its way); 2 bad input or usage; 130 interrupted (Ctrl-C, SIGTERM).");
  addTrajectoryOption(cmd, args->trajectory);
  cmd->add_option("--sample-every", args->sampleEvery,
                  "Keep every K-th step in the trajectory (default 1: every step)")
      ->check(wholeWithin(1, std::numeric_limits<int>::max()));
  return {cmd, [args] { return simulate(*args); }};
}

}  // namespace findpath

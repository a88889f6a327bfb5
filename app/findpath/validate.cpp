// findpath validate: each scenario in Bullet beside its RK4 reference; Bullet's own contact
// detection is the judge. One line a scenario, and a table for several.
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <vector>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/io/output.hpp"
#include "pipeline.hpp"
#include "progress.hpp"
#include "verdict.hpp"

namespace findpath {

namespace {

struct ValidateArgs {
  std::vector<std::string> scenarios;
  RunOptions run;  // its scenario is each of `scenarios` in turn
  double physicsStep = 0.0;
  bool contactResponse = false;
  std::string trajectory = "auto";
};

// One validated scenario, for the summary table.
struct Validated {
  std::string scenario, line;
  int code = kExitOk;
  Validation validation;
  double end = 0.0;          // the time the run reached, seconds
  std::string judgeFailure;  // the RK4 reference's failure, if it stopped early
  double judgeEnd = 0.0;     // and the time it reached
};

// A scenario loaded, checked and compiled: everything a run needs but the run.
struct Prepared {
  std::string file, name;
  std::unique_ptr<Model> model;
  std::filesystem::path dir;
  TrajectoryFormat format = TrajectoryFormat::Csv;
  std::vector<ViewSpec> views;  // the scenario's cameras, for the page
};

// names: the scenario name of each file prepared so far, whose outputs a second scenario of the
// same name would overwrite.
Prepared prepare(const ValidateArgs& a, const std::string& file, bool many,
                 std::map<std::string, std::string>& names, const EngineOptions& eo) {
  RunOptions options = a.run;
  options.scenario = file;
  const Scenario sc = loadScenarioWith(options);
  const auto [it, fresh] = names.emplace(sc.name, file);
  if (!fresh) {
    throw ScenarioError(file, "name",
                        "\"" + sc.name + "\" is also the name of " + it->second +
                            ", whose outputs it would overwrite; expected distinct names");
  }
  Prepared p{file, sc.name, std::make_unique<Model>(compileModel(sc, file)), {}, {}, sc.views};
  checkRun(*p.model, eo, file);
  p.dir = outputDir(a.run.out, sc.name);
  if (many && !a.run.out.empty()) p.dir /= sc.name;
  std::error_code ec;
  if (std::filesystem::exists(p.dir, ec) && !std::filesystem::is_directory(p.dir, ec)) {
    throw OutputError(p.dir.string() + ": is a file, expected an output folder");
  }
  p.format = trajectoryFormat(a.trajectory, *p.model, 1, p.dir);
  checkRunFolder(p.dir, !a.run.noPlots);
  return p;
}

Validated validateOne(const ValidateArgs& a, const Prepared& p, EngineOptions eo) {
  prepareRunFolder(p.dir, !a.run.noPlots);
  ThreadPool pool(a.run.threads);
  eo.loop.stop = &stopFlag();
  RunProgress progress("validate " + p.name, *p.model, a.run.quiet,
                       "a larger --physics-step (the automatic one follows the fastest body), or "
                       "max_speed and max_acceleration limits in the scenario");
  eo.progress = &progress;
  const RunResult run = runRecorded(*p.model, eo, &pool, p.dir, p.format);
  writeRunFiles(p.dir, *p.model, run, p.format, run.interrupted);
  if (run.interrupted || stopFlag()) {
    if (run.interrupted) {
      std::cerr << "findpath: validate interrupted in " << p.file
                << " at t = " << formatNumber(run.end) << " s of "
                << formatNumber(p.model->duration()) << " s; " << p.dir.string()
                << " holds the run up to then\n";
    } else {
      // The signal came after the run's last step: its files are whole, only the page is not.
      std::cerr << "findpath: validate interrupted in " << p.file
                << " after the run's end (t = " << formatNumber(run.end)
                << " s): " << p.dir.string() << " holds the whole run"
                << (a.run.noPlots ? "" : ", without plots/ and index.html") << "\n";
    }
    return {p.name,  "interrupted",    kExitInterrupted, *run.validation,
            run.end, run.judgeFailure, run.judgeEnd};
  }
  const Verdict verdict = verdictOf(*p.model, run);
  if (!a.run.noPlots) {
    PageMedia media;
    media.views = p.views;
    writeRunPage(p.dir, *p.model, run, verdict, media);
  }
  // As simulate does, quiet or not: a run that failed says why on the error stream.
  if (!run.failure.empty()) {
    std::cerr << "findpath: " << p.file << ": the run failed: " << run.failure << "\n";
  }
  return {p.name,  verdict.line,     verdict.code, *run.validation,
          run.end, run.judgeFailure, run.judgeEnd};
}

void printTable(const std::vector<Validated>& verdicts) {
  std::cout << "\n"
            << std::left << std::setw(16) << "scenario" << std::setw(16) << "verdict"
            << std::setw(10) << "contacts" << std::setw(24) << "closest (Bullet)" << std::setw(12)
            << "clearance" << std::setw(14) << "vs RK4"
            << "substep\n";
  for (const Validated& v : verdicts) {
    const Validation& x = v.validation;
    // The verdict's word, as its exit code says it: a stall or a failure is not "collision-free".
    const char* word = !x.collisionFree()          ? "CONTACT"
                       : v.code == kExitNotArrived ? "NOT ARRIVED"
                       : v.code != kExitOk         ? "RUN FAILED"
                                                   : "collision-free";
    std::cout << std::setw(16) << v.scenario << std::setw(16) << word << std::setw(10)
              << x.contacts.size() << std::setw(24)
              << (x.bulletMinClearance.a + "-" + x.bulletMinClearance.b + " at " +
                  formatNumber(x.bulletMinClearance.t) + " s")
              << std::setw(12) << formatNumber(x.bulletMinClearance.value, 4) << std::setw(14)
              << (v.judgeFailure.empty() ? formatNumber(x.deviationFromRk4, 3)
                                         : formatNumber(x.deviationFromRk4, 3) + " to " +
                                               formatNumber(v.judgeEnd) + " s")
              // The mean substep: the automatic one follows the state, and its shortest
              // (report.json's physics_step) may be a sliver where a vehicle nears its top speed.
              << formatNumber(
                     x.substeps > 0 ? v.end / static_cast<double>(x.substeps) : x.bound.physicsStep,
                     3)
              << " s\n";
  }
}

int validate(const ValidateArgs& a) {
  const bool many = a.scenarios.size() > 1;
  EngineOptions eo;
  eo.engine = EngineKind::Bullet;
  eo.physicsStep = a.physicsStep;
  eo.contactResponse = a.contactResponse;
  // Every file loaded and checked before anything runs or is written: a bad one (each is
  // named) stops them all, exit 2.
  std::vector<Prepared> ready;
  std::map<std::string, std::string> names;
  int code = kExitOk;
  for (const std::string& file : a.scenarios) {
    try {
      ready.push_back(prepare(a, file, many, names, eo));
    } catch (...) {
      code = worseExit(code, reportError(std::current_exception()));
    }
  }
  if (code != kExitOk) return code;
  // Ctrl-C or SIGTERM: the scenario under way ends at the step under way, and no other starts.
  catchStopSignals();
  std::vector<Validated> verdicts;
  for (const Prepared& p : ready) {
    if (stopFlag()) return kExitInterrupted;
    try {
      verdicts.push_back(validateOne(a, p, eo));
      if (verdicts.back().code == kExitInterrupted) return kExitInterrupted;
      code = worseExit(code, verdicts.back().code);
      if (!a.run.quiet) {
        std::cout << (many ? verdicts.back().scenario + ": " : "") << verdicts.back().line << "\n";
      }
    } catch (...) {
      // A run that cannot write its files does not stop the others; the worst exit code wins.
      code = worseExit(code, reportError(std::current_exception()));
    }
  }
  if (many && !a.run.quiet && !verdicts.empty()) printTable(verdicts);
  return code;
}

}  // namespace

Command addValidate(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Run scenarios in Bullet Physics beside the RK4 reference: Bullet's own contact detection "
      "judges whether any two solids touched");
  exitCodes(cmd,
            "0 collision-free and every object arrived; 1 a contact (Bullet's), or a run failed; "
            "3 collision-free, but some object did not arrive; 2 bad input or usage (every file "
            "is checked before any runs); 130 interrupted (Ctrl-C, SIGTERM). Of several "
            "scenarios, the worst: 2, then 1, then 3.");
  addRunOptions(cmd, args->run, &args->scenarios);
  cmd->add_option(
         "--physics-step", args->physicsStep,
         "Bullet substep H in seconds, a divisor of the scenario step (default: the largest "
         "for which no body moves more than 10% of the smallest radius per substep)")
      ->check(atLeast(0.0, true));
  cmd->add_flag("--contact-response", args->contactResponse,
                "Let Bullet resolve contacts physically (default: it only observes)");
  addTrajectoryOption(cmd, args->trajectory);
  return {cmd, [args] { return validate(*args); }};
}

}  // namespace findpath

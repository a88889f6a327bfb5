// findpath sweep: the parameter study of the paper's section VII. Every combination of the
// varied parameters runs through the same pipeline as a single validate, in parallel; the rows
// go to sweep.csv as they come, so that an interrupted sweep resumes.
#include "sweep.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/io/output.hpp"
#include "findpath/io/scenario_json.hpp"
#include "progress.hpp"

namespace findpath {

namespace {

// Compiles a combination for each value of each parameter (the others at their first value), so
// that a name that does not exist or a start outside D(L) is found before any run.
void checkCombinations(const StudyGrid& grid, const std::string& file) {
  std::vector<long long> runs = {0};
  long long stride = grid.runs();
  for (const SweepVariable& v : grid.vars()) {
    stride /= static_cast<long long>(v.values.size());
    for (size_t k = 1; k < v.values.size(); ++k) runs.push_back(static_cast<long long>(k) * stride);
  }
  for (long long k : runs) {
    try {
      const Scenario sc = grid.scenario(k);
      checkScenarioRanges(sc, "");
      Model check(sc);
    } catch (const ScenarioError& e) {
      std::string combo;
      const std::vector<double> values = grid.values(k);
      for (size_t q = 0; q < values.size(); ++q)
        combo += (q ? ", " : "") + grid.vars()[q].name + " = " + shortestNumber(values[q]);
      throw UsageError("--vary",
                       "the run with " + combo + " cannot start: " + e.inFile(file).what());
    }
  }
}

}  // namespace

SweepResult runSweep(const StudyGrid& grid, const SweepOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  SweepResult res;
  res.runs = grid.runs();
  checkCombinations(grid, opt.file);
  if (opt.ranks && opt.ranks->rank() > 0) {
    // An MPI worker: runs what rank 0 hands out; rank 0 writes everything.
    opt.ranks->work([&](long long k) -> std::optional<std::string> {
      try {
        return studyLine(k, runStudy(grid, k, opt.file, opt.engine, opt.stop));
      } catch (const RunInterrupted&) {
        return std::nullopt;  // rank 0 counts no row; the same command resumes it
      }
    });
    res.worker = true;
    return res;
  }
  prepareOutputDir(opt.out);
  StudyFolder folder(opt.out, grid, identify(grid, opt.engine), opt.shard);
  {
    // scenario.json loads from wherever the folder is (merge reads it).
    Scenario copy = grid.base();
    absolutePaths(copy, std::filesystem::path(opt.file).parent_path());
    folder.setScenarioText(scenarioToJson(copy));
  }
  std::map<long long, std::string> lines = folder.resume(opt.restart);
  res.resumed = static_cast<long long>(lines.size());
  res.runs = shardRuns(opt.shard, grid.runs());
  std::vector<long long> todo;
  for (long long k = 0; k < grid.runs(); ++k) {
    if (opt.shard.owns(k) && !lines.count(k)) todo.push_back(k);
  }
  // The folder says from the start which study it holds, so that a sweep killed outright can
  // be resumed, and not mixed with another.
  folder.write(lines);
  std::mutex m;
  size_t next = 0;
  std::exception_ptr failure;  // the first error of any run or write: the sweep stops on it
  // Rows reach the disk within a quarter second of their run's end, written by a thread of their
  // own: sweep.csv is rewritten whole (atomically), so at most every quarter second (a write per
  // row would cost O(rows^2) for a large sweep). A sweep killed outright loses at most the rows
  // of that quarter second; one stopped by a signal loses nothing.
  std::condition_variable changed;
  bool dirty = false, finished = false;
  auto keep = [&] {  // under m: a row came
    dirty = true;
    changed.notify_one();
  };
  std::thread writer([&] {
    std::unique_lock lock(m);
    auto lastWrite = std::chrono::steady_clock::now();
    for (;;) {
      changed.wait(lock, [&] { return dirty || finished; });
      changed.wait_until(lock, lastWrite + std::chrono::milliseconds(250),
                         [&] { return finished; });
      if (finished) return;  // the last write is the sweep's own, below
      try {
        folder.write(lines);
      } catch (...) {
        if (!failure) failure = std::current_exception();
        return;
      }
      dirty = false;
      lastWrite = std::chrono::steady_clock::now();
    }
  });
  auto stopWriter = [&] {
    {
      std::lock_guard lock(m);
      finished = true;
    }
    changed.notify_one();
    if (writer.joinable()) writer.join();
  };
  // The writer ends on every way out of here, an error's included.
  struct OnExit {
    std::function<void()> run;
    ~OnExit() { run(); }
  } ending{stopWriter};
  Progress progress("sweep", res.runs, "runs", opt.quiet);
  auto worker = [&] {
    for (;;) {
      long long k;
      {
        std::lock_guard lock(m);
        if (next >= todo.size() || failure || (opt.stop && *opt.stop)) return;
        k = todo[next++];
      }
      try {
        const StudyRow r = runStudy(grid, k, opt.file, opt.engine, opt.stop);
        std::lock_guard lock(m);
        lines[k] = studyLine(k, r);
        ++res.done;
        keep();
        progress.update(static_cast<long long>(lines.size()));
      } catch (const RunInterrupted&) {
        return;  // no row: a resumed sweep runs it again
      } catch (...) {
        std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(resolveThreads(opt.jobs),
                                             static_cast<int>(std::max<size_t>(1, todo.size()))));
  if (opt.ranks && opt.ranks->distributed()) {
    // Rank 0 of an MPI launch: the runs go one at a time to whichever rank asks, so that slow
    // runs hold up no static partition; rows are written as they come, as here.
    try {
      opt.ranks->serve(
          todo,
          [&](long long k, const std::string& line) {
            std::lock_guard lock(m);
            if (failure) std::rethrow_exception(failure);
            lines[k] = line;
            ++res.done;
            keep();
            progress.update(static_cast<long long>(lines.size()));
          },
          [&] { return opt.stop && opt.stop->load(); });
    } catch (...) {
      std::lock_guard lock(m);
      if (!failure) failure = std::current_exception();
    }
  } else {
    std::vector<std::jthread> pool;
    for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
    worker();
  }
  stopWriter();
  progress.finish();
  if (failure) std::rethrow_exception(failure);
  res.interrupted = static_cast<long long>(lines.size()) < res.runs;
  folder.write(lines);
  // A shard's figures are drawn by `findpath merge`, from every shard's rows.
  if (opt.plots && !res.interrupted && opt.shard.whole()) folder.writeFigures(lines);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

void checkSweep(const StudyGrid& grid, const std::string& file, int jobs) {
  // Every row is held, and sweep.csv's text beside the rows when it is written: about 200 bytes
  // a run, more per parameter and per object (few objects get a time to target each).
  requireMemory("--vary", static_cast<double>(grid.runs()), "runs",
                2.0 * (200.0 + 24.0 * static_cast<double>(grid.vars().size()) +
                       12.0 * static_cast<double>(grid.base().objects.size())) +
                    64.0,
                "fewer values");
  const Model model = compileModel(grid.base(), file);
  EngineOptions eo;
  eo.judge = true;  // each run keeps its RK4 reference and its Bullet trajectory
  checkRun(model, eo, file, MemoryRemedy::Jobs, resolveThreads(jobs));
}

namespace {

struct SweepArgs {
  RunOptions run;
  std::vector<std::string> vary;
  std::string engine = "rk4";
  int jobs = 0;
  bool restart = false;
  std::string shard;
};

int sweep(const SweepArgs& a) {
  Scenario sc = loadScenarioWith(a.run);
  std::vector<SweepVariable> vars;
  for (const std::string& v : a.vary) vars.push_back(parseVary(v, sc));
  const Shard shard = a.shard.empty() ? Shard{} : parseShard(a.shard);
  const StudyGrid grid(std::move(sc), std::move(vars));
  checkSweep(grid, a.run.scenario, a.jobs);
  SweepOptions opt;
  opt.file = a.run.scenario;
  opt.engine = a.engine == "bullet" ? EngineKind::Bullet : EngineKind::Rk4;
  opt.jobs = a.jobs;
  opt.out = outputDir(a.run.out, grid.base().name, "-sweep");
  if (!shard.whole()) opt.out /= shard.folder();
  opt.shard = shard;
  opt.quiet = a.run.quiet;
  opt.plots = !a.run.noPlots;
  opt.restart = a.restart;
  opt.stop = &stopFlag();
  catchStopSignals();
  Ranks ranks;
  opt.ranks = &ranks;
  SweepResult r;
  try {
    r = runSweep(grid, opt);
  } catch (...) {
    if (!ranks.distributed()) throw;
    ranks.abort(reportError(std::current_exception()));
  }
  if (r.worker) return kExitOk;
  if (!a.run.quiet) {
    std::cout << grid.base().name << ": " << r.done << " runs in " << formatNumber(r.seconds, 3)
              << " s"
              << (r.resumed ? " (" + std::to_string(r.resumed) + " kept from before)"
                            : std::string())
              << ", " << r.runs
              << (shard.whole() ? " in all"
                                : " in shard " + shard.text() + " of " +
                                      std::to_string(grid.runs()) + " runs")
              << "; wrote " << (opt.out / "sweep.csv").string()
              << (opt.plots && !r.interrupted && shard.whole()
                      ? ", " + (opt.out / "plots").string() + "/ and index.html"
                      : std::string())
              << (shard.whole() ? "" : " (findpath merge draws the figures of all shards)") << "\n";
  }
  if (r.interrupted) {
    std::cerr << "findpath: sweep interrupted: " << (r.resumed + r.done) << " of " << r.runs
              << " runs are in sweep.csv; run the same command again to resume\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

Command addSweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  SweepArgs& a = *args;
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "The parameter study of section VII: run every combination of the varied parameters, in "
      "parallel, and write sweep.csv, report.json, plots of each outcome against each "
      "parameter and index.html");
  addRunOptions(cmd, a.run, nullptr, "-sweep");
  exitCodes(cmd,
            "0 every run done (each run's verdict is in its row); 2 bad input or usage, --out "
            "holding another sweep, or a file that cannot be written; 1 a failure of findpath "
            "itself (out of memory); 130 interrupted (Ctrl-C, SIGTERM: the rows so far are kept, "
            "and the same command resumes).");
  cmd->add_option(
         "--vary", a.vary,
         "NAME=V1,V2,... with NAME " + parameterForms(true) +
             "; a value may be a range "
             "START..STOP (steps of 1: alpha=1..25) or START..STOP..STEP (beta=0..1..0.25), mixed "
             "with commas; repeat for a grid (the first varies slowest)")
      ->required();
  cmd->add_option("--engine", a.engine,
                  "rk4 (default) or bullet for the metrics; collision_free is always Bullet's")
      ->check(oneOf({"rk4", "bullet"}));
  cmd->add_option("--jobs", a.jobs,
                  "Runs in parallel (default 0: all cores); the files are the same for any value")
      ->check(threadCount());
  cmd->add_option("--shard", a.shard,
                  "Only shard I of N (I from 0): the runs k with k mod N == I, into "
                  "OUT/shard-I-of-N/ with their global run numbers; slurm: the array task's "
                  "((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP of "
                  "SLURM_ARRAY_TASK_COUNT: --array=A-B or A-B:STEP); "
                  "k8s/N: JOB_COMPLETION_INDEX of N. Then findpath merge OUT --out DIR");
  cmd->add_flag("--restart", a.restart,
                "Start afresh where --out holds rows of another set-up (default: resume the "
                "same study, refuse another)");
  return {cmd, [args] { return sweep(*args); }};
}

}  // namespace findpath

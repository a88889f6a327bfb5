// findpath sweep: a study's runs on this machine, in parallel, resumable.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>

#include "ranks.hpp"
#include "study.hpp"

namespace findpath {

struct SweepOptions {
  std::string file;                     // the scenario file, for messages
  EngineKind engine = EngineKind::Rk4;  // whose metrics the rows hold (collision_free is Bullet's)
  int jobs = 0;                         // parallel runs, 0 = the machine's cores
  std::filesystem::path out;            // sweep.csv, report.json, plots/, index.html
  bool quiet = false, plots = true, restart = false;
  const std::atomic<bool>* stop = nullptr;  // set by SIGINT/SIGTERM: stop the runs under way
  Shard shard;                              // the runs of one shard only (default: all)
  Ranks* ranks = nullptr;                   // an MPI launch's ranks (null: this process alone)
};

struct SweepResult {
  long long runs = 0, done = 0, resumed = 0;  // runs: of this shard (all, for a whole sweep)
  bool interrupted = false;
  bool worker = false;  // an MPI rank other than 0: it computed, rank 0 wrote
  double seconds = 0.0;
};

// What a sweep refuses before any run: rows that would not fit in memory (UsageError naming
// --vary), a base scenario the model refuses, runs whose trajectories would not fit `jobs` at
// once (MemoryError naming `file`).
void checkSweep(const StudyGrid& grid, const std::string& file, int jobs);

// Runs every combination (skipping those an earlier run of the same study left in `out`),
// writing sweep.csv after each run. Throws UsageError for a combination outside D(L) (before
// any run) and OutputError for a folder that holds another study.
SweepResult runSweep(const StudyGrid& grid, const SweepOptions& options);

}  // namespace findpath

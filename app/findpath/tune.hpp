// findpath tune's work, for the CLI and the Python module: an optimiser's search of a box of
// parameters for the least objective under constraints, each evaluation a run of the pipeline.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "cli.hpp"
#include "findpath/core/scenario.hpp"

namespace findpath {

struct TuneArgs {
  RunOptions run;
  std::vector<std::string> vary, require;  // NAME=LOW:HIGH; all_arrived, METRIC<=V, ...
  std::string minimize = "max_time_to_target";
  std::string engine = "rk4";
  long long budget = 40;
  unsigned long long seed = 1;
  int jobs = 0;
};

// Tunes `scenario` (null: a.run.scenario's file with the overrides), writing tuned.json,
// tune.csv, report.json, best/ (and plots/, index.html unless a.run.noPlots) into a.run.out
// (default renders/<name>-tune/). `stop` (null: SIGINT and SIGTERM, caught from here on) stops
// the evaluations under way; what finished is kept, and best/ is not run. Returns the exit
// code: 0 feasible, 1 none feasible, kExitInterrupted. Throws UsageError for a bad --vary or
// --require, a box whose corners cannot start, or a budget that would not fit in memory.
int tuneRun(const TuneArgs& a, const Scenario* scenario, const std::atomic<bool>* stop);

}  // namespace findpath

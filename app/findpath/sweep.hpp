// findpath sweep: the parameter study of the paper's section VII as a command.
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "findpath/core/scenario.hpp"

namespace findpath {

// One --vary NAME=V1,V2,...: alpha, beta, convergence:OBJECT, alpha:OBJECT/AVOID or
// beta:OBJECT/OBJECT.
struct SweepVariable {
  std::string name;
  std::vector<double> values;
};

// Parses "NAME=V1,V2,..."; throws UsageError (option "--vary ...") naming what was expected.
SweepVariable parseVary(const std::string& text, const Scenario& scenario);

// The scenario with run `index`'s values: the first variable changes slowest.
Scenario sweepScenario(const Scenario& base, const std::vector<SweepVariable>& vars,
                       long long index, std::vector<double>* values = nullptr);

struct SweepOptions {
  std::string file;  // the scenario file, for messages
  std::vector<SweepVariable> vars;
  bool bulletEngine = false;  // metrics from the Bullet run instead of RK4
  int jobs = 0;               // parallel runs, 0 = the machine's cores
  std::filesystem::path out;  // sweep.csv and plots/
  bool quiet = false, plots = true;
  const std::atomic<bool>* stop = nullptr;  // set by SIGINT/SIGTERM: finish the runs under way
};

struct SweepResult {
  long long runs = 0, done = 0, resumed = 0;
  bool interrupted = false;
  double seconds = 0.0;
};

// Runs every combination (skipping those a previous sweep.csv in `out` already holds), writing
// sweep.csv after each run. Throws UsageError for a combination outside D(L) (before any run)
// and OutputError for a sweep.csv of another sweep.
SweepResult runSweep(const Scenario& base, const SweepOptions& options);

}  // namespace findpath

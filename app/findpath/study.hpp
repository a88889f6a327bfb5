// A parameter study (the paper's section VII): the grid of runs that `sweep` walks, shards and
// merges, what identifies it, the row each run gives, and the files a finished study writes.
// Every run goes through the same pipeline as a single validate.
#pragma once

#include <atomic>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "findpath/core/scenario.hpp"
#include "findpath/io/results.hpp"
#include "pipeline.hpp"

namespace findpath {

// One --vary NAME=V1,V2,...: alpha, beta, gyroscopic, convergence:OBJECT, alpha:OBJECT/AVOID or
// beta:OBJECT/OBJECT.
struct SweepVariable {
  std::string name;
  std::vector<double> values;
};

// What a --vary NAME addresses in a scenario: alpha, beta, gyroscopic, convergence:OBJECT,
// alpha:OBJECT/AVOID (a target or an obstacle) or beta:OBJECT/OBJECT. Names are the scenario's
// as they are (any characters: ':', '/', '=' and commas included); a name may be written in
// double quotes, with "" for a quote, where a '/' in it would leave the pair ambiguous.
struct ParameterRef {
  enum Kind {
    Alpha,
    Beta,
    Gyroscopic,
    Convergence,
    PairAlpha,
    PairBeta,
    MaxSpeed,
    MaxAcceleration
  } kind = Alpha;
  int object = -1;    // convergence and pairs: the object's index
  std::string avoid;  // pairs: the name of what it avoids
};
// The parameters sweep's and tune's --vary address: one table, read by the parsing, both
// commands' help and every message about a parameter.
struct TunableParameter {
  ParameterRef::Kind kind;
  const char* form;     // as written after --vary: "convergence:OBJECT"
  const char* meaning;  // "rho = gamma = upsilon of one object"
};
const std::vector<TunableParameter>& tunableParameters();
// "alpha, beta, gyroscopic, convergence:OBJECT, alpha:OBJECT/AVOID or beta:OBJECT/OBJECT";
// with meanings: "alpha (the gain of every ...), ...".
std::string parameterForms(bool withMeanings = false);

// Throws UsageError naming `option` and what was expected.
ParameterRef resolveParameter(const std::string& name, const Scenario& scenario,
                              const std::string& option);

// Checks that NAME is a parameter of the scenario; returns the smallest value it allows and
// whether that value itself is excluded (convergence and the limits: > 0; the rest: >= 0).
// Throws UsageError naming `option` (max_acceleration where the scenario sets no top speed).
std::pair<double, bool> parameterDomain(const std::string& name, const Scenario& scenario,
                                        const std::string& option);
// The column of sweep.csv and tune.csv that holds parameter NAME: the name itself, but
// "limit:max_speed" and "limit:max_acceleration" for the limits, whose names are those of the
// outcome columns (the largest speed and |u| reached).
std::string parameterColumn(const std::string& name);
// Sets parameter NAME of the scenario to `value`.
void applyParameter(Scenario& scenario, const std::string& name, double value);
// The scenario's own value of a parameter, where it is one number (a convergence with three
// different entries, or a pair's gain that is not set alone, has none).
std::optional<double> parameterValue(const Scenario& scenario, const ParameterRef& parameter);

// Parses "NAME=V1,V2,...", where each item may be a range START..STOP (steps of 1) or
// START..STOP..STEP, STOP included where the steps land on it; throws UsageError (option
// "--vary ...") naming what was expected.
SweepVariable parseVary(const std::string& text, const Scenario& scenario);
// The most values one range may give.
constexpr long long kMostValues = 10'000'000;

// Every combination of the variables' values; run k's values: the first variable changes
// slowest. Throws UsageError if a parameter is varied twice.
class StudyGrid {
 public:
  StudyGrid(Scenario base, std::vector<SweepVariable> vars);
  long long runs() const { return runs_; }
  const Scenario& base() const { return base_; }
  const std::vector<SweepVariable>& vars() const { return vars_; }
  std::vector<double> values(long long run) const;
  Scenario scenario(long long run) const;

 private:
  Scenario base_;
  std::vector<SweepVariable> vars_;
  long long runs_ = 1;
};

// Everything the rows depend on, so that a resumed or merged study never mixes rows of another
// set-up: the scenario's content (the file after the overrides, meshes included), the engine,
// the varied parameters and findpath's version.
struct StudyIdentity {
  std::string scenario;     // the scenario's name
  std::string contentHash;  // FNV-1a of the scenario as findpath reads it
  std::string engine, controller, avoidance, vary, version;
  std::string fingerprint() const;
  // In words, what differs from `earlier` ("--engine was rk4 and is bullet now"); empty if
  // nothing does.
  std::string differences(const StudyIdentity& earlier) const;
};
StudyIdentity identify(const StudyGrid& grid, EngineKind engine);
// The identity a study folder's report.json records.
StudyIdentity identityOf(const SweepSummary& summary);

// The outcomes of one run, in the order of sweep.csv's columns after the parameters.
struct StudyRow {
  std::vector<double> values;                       // the varied parameters
  std::vector<std::optional<double>> timeToTarget;  // per object (few objects only)
  std::optional<double> maxTimeToTarget;            // none if some object never arrived
  double clearancePoint = 0, clearanceSolid = 0, pathLength = 0, maxControl = 0;
  bool collisionFree = false, monotone = false, completed = false, allArrived = false;
  int arrived = 0, stalled = 0;
  // What the run asked of a vehicle: report.json's makespan and flowtime (none where some
  // object did not arrive) and the largest of the objects' max_speed. (Its max_acceleration is
  // |u|, maxControl: the column max_acceleration of sweep.csv and tune.csv repeats it.)
  std::optional<double> makespan, flowtime;
  double maxSpeed = 0;
  // The limits held at every step (report.json's limits.held), and the object-steps where no
  // control within them kept L falling (limits.saturated's object_steps; 0 where none).
  bool limitsHeld = true;
  long long saturated = 0;
};

// A study's run that a signal stopped before its end: it gives no row (a sweep runs it again
// when resumed).
struct RunInterrupted : std::runtime_error {
  RunInterrupted() : std::runtime_error("interrupted") {}
};

// Runs run k of the grid through the pipeline (RK4, Bullet as the judge) on this thread. Once
// `stop` is set (a signal) the run ends at the step under way and RunInterrupted is thrown.
StudyRow runStudy(const StudyGrid& grid, long long run, const std::string& file, EngineKind engine,
                  const std::atomic<bool>* stop = nullptr);

std::string studyHeader(const StudyGrid& grid);
std::string studyLine(long long run, const StudyRow& row);
StudyRow parseStudyLine(const std::string& line, const StudyGrid& grid);
// The run number of a line of sweep.csv.
long long runOfLine(const std::string& line);

// Shard I of N of a study: runs k with k mod N == I (I from 0). N == 0: the whole study.
struct Shard {
  long long index = 0, count = 0;
  bool whole() const { return count == 0; }
  bool owns(long long run) const { return whole() || run % count == index; }
  std::string text() const;    // "I/N", empty for the whole study
  std::string folder() const;  // "shard-I-of-N"
};
// "I/N", "slurm" (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT) or
// "k8s/N" (JOB_COMPLETION_INDEX of N, a Kubernetes Indexed Job). Throws UsageError (--shard).
Shard parseShard(const std::string& text);
// How many runs of a study of `runs` runs a shard holds.
long long shardRuns(const Shard& shard, long long runs);

// The rows of a sweep.csv that findpath wrote for `shard` of `grid`, by run (each line with its
// newline). Throws std::invalid_argument naming the line and what is wrong: other columns, a
// line cut short or with cells missing, a cell that is not what findpath writes there, a run of
// another grid or shard, a run given twice.
std::map<long long, std::string> readStudyRows(const std::filesystem::path& csv,
                                               const StudyGrid& grid, const Shard& shard);

// Paths in the scenario made absolute (meshes, models), so that a copy of it elsewhere loads.
void absolutePaths(Scenario& scenario, const std::filesystem::path& scenarioDir);

// The cells of one line of a CSV file findpath wrote (RFC 4180), its line break dropped.
std::vector<std::string> splitCells(const std::string& line);

// A study's folder: sweep.csv (the header, then one line per run in run order), report.json
// (its identity and how far it got), and once whole plots/ and index.html. Byte for byte the
// same for the same rows, however they were computed (one machine, shards, MPI ranks).
class StudyFolder {
 public:
  // shard: the part of the study this folder holds (its runs, its report's "shard").
  StudyFolder(std::filesystem::path dir, const StudyGrid& grid, StudyIdentity identity,
              Shard shard = {});
  const std::filesystem::path& dir() const { return dir_; }
  // The rows an earlier run of this same study left here; throws OutputError saying what
  // differs if the folder holds another study (unless restart: then it starts afresh).
  std::map<long long, std::string> resume(bool restart) const;
  // sweep.csv with these lines, report.json (interrupted while rows are missing) and
  // scenario.json (the scenario the study varies, for `findpath merge`).
  void write(const std::map<long long, std::string>& lines) const;
  // What scenario.json holds (default: the grid's base scenario as findpath writes it).
  void setScenarioText(std::string text) { scenarioText_ = std::move(text); }
  // plots/ and index.html, from every row.
  void writeFigures(const std::map<long long, std::string>& lines) const;

 private:
  std::filesystem::path dir_;
  const StudyGrid& grid_;
  StudyIdentity identity_;
  Shard shard_;
  std::string scenarioText_;
};

}  // namespace findpath

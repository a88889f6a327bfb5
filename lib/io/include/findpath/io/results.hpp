// Results of a run out: trajectory CSV and report JSON.
#pragma once

#include <filesystem>
#include <string>

#include "findpath/core/metrics.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"

namespace findpath {

// An output that cannot be written: names the path and the reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Creates the folder (and its parents) or throws OutputError.
void prepareOutputDir(const std::filesystem::path& dir);

// Writes `content` to a temporary file beside `file`, then renames it over `file`: a reader never
// sees half a file. Throws OutputError.
void writeFileAtomic(const std::filesystem::path& file, const std::string& content);

// Header `t,object,x,y,z,vx,vy,vz,ux,uy,uz`, then one row per sample and object, numbers in the
// shortest form that reads back to the same double.
std::string trajectoryCsv(const Model& model, const Trajectory& trajectory);

// What identifies a run beside its report.
struct RunInfo {
  std::string scenario;      // the scenario's name
  std::string engine;        // "rk4" or "bullet"
  bool interrupted = false;  // stopped by SIGINT or SIGTERM before its end
};

// The report of a run as JSON text (the keys of `findpath simulate`), and with a validation also
// `contacts`, `collision_free`, `bullet_min_clearance`, `deviation_from_rk4` and `step_bound`.
std::string reportJson(const Model& model, const Trajectory& trajectory, const Report& report,
                       const RunInfo& info, const Validation* validation = nullptr);

}  // namespace findpath

// Results of a run out: trajectory CSV and report JSON.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "findpath/core/integrator.hpp"
#include "findpath/core/metrics.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"
#include "findpath/io/output.hpp"

namespace findpath {

// Header `t,object,x,y,z,vx,vy,vz,ux,uy,uz`, then one row per sample and object, numbers in the
// shortest form that reads back to the same double.
std::string trajectoryCsv(const Model& model, const Trajectory& trajectory);

// What identifies a run beside its report.
struct RunInfo {
  std::string scenario;      // the scenario's name
  std::string engine;        // "rk4" or "bullet"
  bool interrupted = false;  // stopped by SIGINT or SIGTERM before its end
  std::string trajectory;    // the files the samples went to ("" none)
  long long samples = 0;     // how many
  IntegrationStats integration;
  std::string failure;  // why the run stopped early, empty if it reached its end
  // Its kind ("not_finite", "left_domain", "diverged", "step_vanished"; "" none) and the
  // objects it concerns (names).
  std::string failureKind;
  std::vector<std::string> failureObjects;
  double end = 0.0;     // the time it reached, seconds
  // The engine that ran beside it ("rk4" as Bullet's reference, "bullet" as the judge; "" none),
  // why it stopped early (empty: it did not) and the time it reached.
  std::string judge, judgeFailure, judgeFailureKind;
  std::vector<std::string> judgeFailureObjects;
  double judgeEnd = 0.0;
};

// The report of a run as JSON text (the keys of `findpath simulate`), and with a validation also
// `contacts`, `collision_free`, `bullet_min_clearance`, `deviation_from_rk4` and `step_bound`.
std::string reportJson(const Model& model, const Report& report, const RunInfo& info,
                       const Validation* validation = nullptr);

// What a sweep holds and whether it is whole (DIR/report.json of `findpath sweep`): its
// identity (what its rows depend on), how many runs it has and how many rows are in. Holds no
// timings, so that the same rows give the same bytes however they were computed.
struct SweepSummary {
  std::string scenario, fingerprint, contentHash, engine, controller, avoidance, version;
  std::vector<std::pair<std::string, std::vector<double>>> vary;  // name, values
  long long runs = 0, rows = 0;
  bool interrupted = false;
  std::string shard;  // "I/N" for one shard of a sweep, empty for a whole one
};
std::string sweepReportJson(const SweepSummary& summary);
// The report.json a sweep wrote, or nothing if the file is absent. Throws OutputError if it
// cannot be read as one.
std::optional<SweepSummary> readSweepReport(const std::filesystem::path& file);

// The viewer's end state (`findpath view --report`), for scripts and tests.
struct ViewerState {
  struct Object {
    std::string name;
    double pixelX = 0, pixelY = 0;  // where the camera shows its centre
    bool visible = false;
    double depth = 0;        // its centre's distance from the eye, scene units
    double convergence = 0;  // rho_i as the panel has set it
  };
  // The object a click picked, as the panel shows it.
  struct Picked {
    std::string name;
    double speed = 0, distanceToTarget = 0;  // units per second; centre to target centre
    double convergence = 0, radius = 0, mass = 0, targetRadius = 0;
  };
  // A control of the panel: its label and the pixels of its frame (window pixels, x right,
  // y down), without the label beside it.
  struct Control {
    std::string label;
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  int frames = 0, restarts = 0;
  int width = 0, height = 0;  // the window's, pixels
  int sceneWidth = 0;         // of which the scene beside the panel
  double seconds = 0, fps = 0, drawFps = 0, speed = 1, simTime = 0;
  bool paused = false;
  std::string error;
  bool running = false;  // a run is loaded: objects and contacts below are known
  std::vector<Object> objects;
  long long contacts = 0;
  std::optional<Picked> picked;
  std::vector<Control> controls;
};
std::string viewerStateJson(const ViewerState& state);

}  // namespace findpath

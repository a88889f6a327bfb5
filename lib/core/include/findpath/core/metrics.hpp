// What a run achieved, computed on every step as the engine goes (streaming): convergence,
// arrival and stalls, clearances, the Liapunov certificate, and the series its plots draw. None of
// it depends on how often samples are stored.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "findpath/core/trajectory.hpp"

namespace findpath {

class ThreadPool;

// The closest approach of one pair over a run.
struct Clearance {
  double value = 0.0;  // scene units; negative means overlap
  std::string a, b;    // point: a's centre to b's surface; solid: surface to surface; "" no pair
  double t = 0.0;      // seconds
  bool known() const { return !a.empty(); }
};

// An object at rest outside its target: a critical point of L other than the target.
struct Stall {
  double since = 0.0;  // t at which it came to rest, seconds
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double distanceToTarget = 0.0;
  // L's Hessian in the object's own position has a negative eigenvalue there: a saddle of L
  // (a way out exists); otherwise a local minimum of L in its own position.
  bool saddle = false;
};

// When an object counts as at rest: speed and acceleration below these for this long.
struct StallTolerance {
  double speed = 0.0;         // scene units per second (1e-3 of the smallest object radius)
  double acceleration = 0.0;  // scene units per second squared (likewise)
  double time = 0.0;          // seconds (1 s, or a tenth of a shorter run)
};

struct ObjectResult {
  std::string name;
  Eigen::Vector3d finalPosition = Eigen::Vector3d::Zero();
  double finalDistanceToTarget = 0.0;  // |x_i - p_i| at the end
  // Arrival: the first step of the last stay with the centre inside T_i, where it is inside at the
  // end (none otherwise). An object that passes through, or starts inside and leaves, has not
  // arrived then.
  std::optional<double> timeToTarget;
  std::optional<double> leftTarget;  // the last step at which it left T_i, if it ever did
  bool arrived = false;              // inside T_i at the end
  std::optional<Stall> stalled;      // at rest outside T_i at the end
  double pathLength = 0.0;           // length of the path over every step, scene units
  // pathLength over the straight distance from the start to the target centre; none for an
  // object that starts there (that line is 0 long).
  std::optional<double> pathRatio;
  double maxSpeed = 0.0;      // largest |r_i| at any step, units per second
  double maxControl = 0.0;    // largest |u_i| at any step, units per second squared
  double minClearance = 0.0;  // its own closest approach, surface to surface
};

// What a run asked of the vehicles' limits (limits.hpp), over every step.
struct LimitsSummary {
  // No step of any object reached its top speed or exceeded its largest acceleration.
  bool held = true;
  // The step and object nearest its limit (or furthest beyond it): the largest |r_i| / V_i and
  // |u_i| / a_i; object empty where no object has that limit.
  struct Worst {
    std::string object;
    double t = 0.0, value = 0.0, limit = 0.0;
    double ratio() const { return limit > 0.0 ? value / limit : 0.0; }
  };
  Worst speed, acceleration;
  long long projected = 0;  // object-steps whose gradient control asked for more than a_i
  // Where no control kept the certificate within the limit (the hardest braking instead): the
  // steps, the first and last time, the objects (the first kSaturatedShown named), and whether L
  // rose over a step that began or ended saturated, by how much at most.
  long long saturatedSteps = 0, saturatedObjectSteps = 0;
  double firstSaturated = 0.0, lastSaturated = 0.0;
  std::vector<std::string> saturatedObjects;
  long long saturatedObjectCount = 0;
  bool roseWhileSaturated = false;
  double maxRiseWhileSaturated = 0.0;
  static constexpr size_t kSaturatedShown = 12;
};

struct LiapunovSummary {
  double initial = 0.0, final = 0.0;
  bool monotone = true;      // L never rose between steps (beyond rounding, see metrics.cpp)
  double maxIncrease = 0.0;  // largest L_{k+1} - L_k, 0 if it never rose
  double maxIncreaseAt = 0.0;
  // max_k |dL/dt(t_k) + sum_i r_i^T K_i r_i| / max_k |sum_i r_i^T K_i r_i|, dL/dt by central
  // differences over the steps: O(h^2) for the gradient controller, O(1) if it is not a gradient.
  double certificateResidual = 0.0;
  double certificateResidualAt = 0.0;  // the sample where that worst difference is
  // Under the gradient controller L must never rise: where it did, the step was too large for
  // RK4, and this is the largest step (a whole fraction of the scenario's) that would likely
  // hold (see metrics.cpp); 0 where L did not rise or the controller is not a gradient.
  double suggestedStep = 0.0;
};

// A per-step series thinned to at most a fixed number of buckets, each keeping its smallest and
// its largest value and when they came: a peak survives any decimation.
class Series {
 public:
  Series() = default;
  Series(std::string name, long long steps, int buckets);
  void add(long long step, double t, double value);
  // (t, value) in time order: each bucket's minimum and maximum.
  std::vector<std::pair<double, double>> points() const;
  // The smallest value at or before t (exact to within one bucket).
  double minimumUntil(double t) const;
  const std::string& name() const { return name_; }
  bool empty() const { return used_ == 0; }

 private:
  struct Bucket {
    double tMin, vMin, tMax, vMax;
  };
  std::string name_;
  long long steps_ = 1;
  std::vector<Bucket> buckets_;
  std::vector<bool> filled_;
  long long used_ = 0;
};

// The series a run's plots draw, step by step.
struct RunSeries {
  Series liapunov, dLdt, dissipation;     // L, dL/dt by central differences, -sum r^T K r
  Series clearancePoint, clearanceSolid;  // smallest over the pairs, each step
  // Few objects: each object's distance to its target and control, and each pair's clearance.
  std::vector<Series> distance, controlX, controlY, controlZ;
  struct Pair {
    std::string name;
    Series point, solid;
    double closest = 0.0;  // smallest solid clearance over the run
  };
  std::vector<Pair> pairs;
  // Many objects: the distribution over objects, each step (min, median, 90th percentile, max).
  std::vector<Series> distancePercentiles, controlPercentiles;
};

struct Report {
  std::vector<ObjectResult> objects;
  // Over the pairs that matter: object pairs, and objects with the obstacles and the targets
  // they avoid (another object's target is not, where targets are not avoided).
  Clearance pointClearance, solidClearance;
  // 0: every such pair was measured at every step. Else pairs were measured where their surfaces
  // came within this reach (scene units): a clearance not known came no closer.
  double clearanceReach = 0.0;
  LiapunovSummary liapunov;
  LimitsSummary limits;
  StallTolerance stallTolerance;
  bool allArrived = false;
  // The last arrival and the sum of the arrival times, where every object arrived.
  std::optional<double> makespan, flowtime;
  long long steps = 0;  // steps observed, the start included
  RunSeries series;
  // Analytic contact: two spheres (or a sphere and an obstacle) overlapped at some step.
  bool overlap() const { return solidClearance.known() && solidClearance.value < 0.0; }
};

// Watches a run: observe() at the start and after every step, finish() at the end.
class RunMonitor : public StepObserver {
 public:
  // expectedSteps: how many steps the run will take (for the series' buckets). pool: threads
  // for the clearances of many objects (null: this thread alone); the same report for any.
  RunMonitor(const Model& model, long long expectedSteps, ThreadPool* pool = nullptr);
  ~RunMonitor() override;
  RunMonitor(const RunMonitor&) = delete;
  RunMonitor& operator=(const RunMonitor&) = delete;

  // The state at time t: positions, velocities, the control there, L there, and the run's
  // neighbour lists as of that state (the clearances of many objects read them).
  void observe(const Data& data) override;
  Report finish();
  // The smallest clearance, surface to surface, over the pairs at the last step observed.
  double lastClearance() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The report of stored samples, as a monitor would see them if they were every step; pool:
// threads for the controller and the report's passes (null: this thread alone), the same report
// for any.
Report analyse(const Model& model, const Trajectory& trajectory, ThreadPool* pool = nullptr);

// Objects in the report at which the plots and the console switch from one line (or series)
// per object to a summary.
constexpr int kObjectsShownOneByOne = 12;

}  // namespace findpath

// The paper's method: system (2) under the controller, integrated by classical RK4.
#pragma once

#include "findpath/core/engine.hpp"
#include "findpath/core/integrator.hpp"
#include "findpath/core/thread_pool.hpp"
#include "findpath/core/trajectory.hpp"

namespace findpath {

struct Rk4Options {
  int sampleEvery = 1;         // keep every k-th step (the last step is always kept)
  ThreadPool* pool = nullptr;  // the run's threads for the controller (null: this thread alone)
  double until = 0.0;          // stop at this time if before the duration (0: the duration)
};

// Steps of the run: duration / step, rounded up; the last step is shortened to end on duration.
int stepCount(const Model& model);
// The time of grid point s (s * step; the last one is the duration).
double gridTime(const Model& model, int s);

// Integrates from the model's initial state over [0, duration] (or options.until) with the
// model's integrator (RK4 at the fixed step h, the paper's, or adaptive) through the sample loop,
// keeping every options.sampleEvery-th step (and the last) in a Trajectory. Stops early if the
// state stops being finite or leaves D(L), or L grows 100-fold: the trajectory's failure says
// why, and holds the steps up to the last good one.
Trajectory runRk4(const Model& model, const Rk4Options& options = {});

}  // namespace findpath

// The paper's method: system (2) under the controller, integrated by classical RK4.
#pragma once

#include "findpath/core/trajectory.hpp"

namespace findpath {

struct Rk4Options {
  int sampleEvery = 1;  // keep every k-th step (the last step is always kept)
  int threads = 0;      // controller threads, 0 = the machine's cores
};

// Steps of the run: duration / step, rounded up; the last step is shortened to end on duration.
int stepCount(const Model& model);

// Integrates from the model's initial state over [0, duration] with the fixed step h. Stops
// early, with Trajectory::failure set, if the state stops being finite.
Trajectory runRk4(const Model& model, const Rk4Options& options = {});

}  // namespace findpath

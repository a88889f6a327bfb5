// The scenario in a Bullet world: rigid spheres steered by the Liapunov plug-in, targets and
// obstacles as static spheres, and Bullet's own narrowphase as the judge of contact.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "findpath/core/trajectory.hpp"
#include "findpath/core/validation.hpp"

namespace findpath {

struct BulletOptions {
  // Physics substep, seconds; 0 = the largest divisor of the scenario step for which no body
  // moves more than maxMoveFraction of the smallest radius per substep along `reference`.
  double physicsStep = 0.0;
  double maxMoveFraction = 0.1;
  // The RK4 run of the same model, for the automatic step (its largest speed).
  const Trajectory* reference = nullptr;
  // Let Bullet resolve contacts physically instead of only observing them.
  bool contactResponse = false;
  // Ask Bullet for each pair's closest distance at every sample (O(pairs) per sample).
  bool clearanceQueries = true;
};

struct BulletRun {
  Trajectory trajectory;  // sampled at the scenario's step, like the RK4 run
  Validation validation;  // contacts, Bullet's clearance, the step bound (deviation left 0)
};

// Runs the scenario in Bullet through LiapunovSteering. Throws ScenarioError (field
// "--physics-step") if the given step does not divide the scenario step.
BulletRun runBullet(const Scenario& scenario, const BulletOptions& options);

}  // namespace findpath

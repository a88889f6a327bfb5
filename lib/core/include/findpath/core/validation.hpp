// What an independent judge (the physics engine) found about a run: plain data, no Bullet.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <vector>

#include "findpath/core/metrics.hpp"

namespace findpath {

// Consecutive substeps in which the judge found a pair at negative distance.
struct ContactEvent {
  std::string a, b;
  double tStart = 0.0, tEnd = 0.0;                  // seconds
  double maxDepth = 0.0;                            // deepest penetration, scene units
  Eigen::Vector3d where = Eigen::Vector3d::Zero();  // contact point at the deepest moment
};

// What the physics substep achieved: the largest move of any body in one substep.
struct StepBound {
  double physicsStep = 0.0;   // H, seconds (automatic: the shortest substep taken)
  int substepsPerSample = 1;  // scenario step / H (automatic: the most in one step)
  double maxMove = 0.0;       // largest |x(t + H) - x(t)| of any body, scene units
  double limit = 0.0;         // the allowed fraction of the smallest object radius
  bool held = true;           // maxMove <= limit
  bool automatic = true;      // H chosen from the speeds and controls as the run goes, not given
};

struct Validation {
  std::vector<ContactEvent> contacts;
  Clearance bulletMinClearance;  // the judge's closest distance, surface to surface
  StepBound bound;
  double deviationFromRk4 = 0.0;  // largest |x_judge - x_rk4| of any object at a common sample
  long long substeps = 0;
  // Substeps whose control was shortened to keep a top speed within the substep (a fixed substep
  // too long for the state; the certificate does not hold there): 0 with the automatic substep.
  long long speedGuardedSubsteps = 0;
  // Controller evaluations of the judge's steering, the start's included: one per state it
  // reached (substeps + 1), a sample's state being the next substep's start.
  long long evaluations = 0;
  std::string failure;  // empty if the judge's run reached its duration; otherwise why it stopped
  bool collisionFree() const { return contacts.empty(); }
};

}  // namespace findpath

// What a run achieved: convergence, clearances and the Liapunov certificate.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "findpath/core/trajectory.hpp"

namespace findpath {

// The closest approach of one pair over a run.
struct Clearance {
  double value = 0.0;  // scene units; negative means overlap
  std::string a, b;    // point: a's centre to b's surface; solid: surface to surface
  double t = 0.0;      // seconds
};

struct ObjectResult {
  std::string name;
  Eigen::Vector3d finalPosition;
  double finalDistanceToTarget = 0.0;  // |x_i - p_i| at the last sample
  std::optional<double> timeToTarget;  // first sample with the centre inside T_i
  double pathLength = 0.0;             // length of the sampled path, scene units
  double maxControl = 0.0;             // largest |u_i| at any sample, units per second squared
};

struct LiapunovSummary {
  double initial = 0.0, final = 0.0;
  bool monotone = true;      // L never rose between samples (beyond rounding, see metrics.cpp)
  double maxIncrease = 0.0;  // largest L_{k+1} - L_k, 0 if it never rose
  // max_k |dL/dt(t_k) + sum_i r_i^T K_i r_i| / max_k |sum_i r_i^T K_i r_i|, dL/dt by central
  // differences of the samples: O(h^2) for the gradient controller, O(1) if it is not a gradient.
  double certificateResidual = 0.0;
};

struct Report {
  std::vector<ObjectResult> objects;
  Clearance pointClearance, solidClearance;
  LiapunovSummary liapunov;
  std::vector<double> liapunovSamples;        // L at each sample
  std::vector<double> solidClearanceSamples;  // smallest surface-to-surface clearance per sample
};

Report analyse(const Model& model, const Trajectory& trajectory);

}  // namespace findpath

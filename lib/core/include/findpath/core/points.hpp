// The layout every engine shares for the n objects of a run.
#pragma once

#include <Eigen/Core>

namespace findpath {

// Positions or velocities of n objects: row i is object i, columns are x, y, z (so each axis is
// contiguous in memory, which the controller's vector loops rely on).
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// The state x of system (2): positions (x_i, y_i, z_i) and velocities (r_i, s_i, t_i).
struct State {
  Points position;
  Points velocity;
};

}  // namespace findpath

// Samples of a run, whichever engine made it.
#pragma once

#include <string>
#include <vector>

#include "findpath/core/model.hpp"

namespace findpath {

struct Trajectory {
  std::vector<double> time;      // t of each sample, seconds
  std::vector<Points> position;  // x_i at each sample
  std::vector<Points> velocity;  // r_i at each sample
  std::vector<Points> control;   // u_i the controller gave at each sample's state
  // Empty if the run reached its duration; otherwise why it stopped early.
  std::string failure;

  int samples() const { return static_cast<int>(time.size()); }
  void append(double t, const Points& x, const Points& v, const Points& u) {
    time.push_back(t);
    position.push_back(x);
    velocity.push_back(v);
    control.push_back(u);
  }
};

}  // namespace findpath

// Samples of a run, whichever engine made it.
#pragma once

#include <string>
#include <vector>

#include "findpath/core/model.hpp"

namespace findpath {

// Samples of t, x, v and u, each sample's n x 3 blocks stored contiguously (no allocation per
// sample once reserved).
class Trajectory {
 public:
  using View = Eigen::Map<const Points>;

  std::vector<double> time;  // t of each sample, seconds
  // Empty if the run reached its duration; otherwise why it stopped early.
  std::string failure;

  int samples() const { return static_cast<int>(time.size()); }
  int objects() const { return n_; }

  void reserve(int samples, int objects) {
    n_ = objects;
    time.reserve(samples);
    data_.reserve(static_cast<size_t>(samples) * 9 * objects);
  }
  void append(double t, const Points& x, const Points& v, const Points& u) {
    n_ = static_cast<int>(x.rows());
    time.push_back(t);
    for (const Points* p : {&x, &v, &u}) data_.insert(data_.end(), p->data(), p->data() + 3 * n_);
  }

  View position(int s) const { return block(s, 0); }  // x_i at sample s
  View velocity(int s) const { return block(s, 1); }  // r_i at sample s
  View control(int s) const { return block(s, 2); }   // u_i the controller gave at sample s

 private:
  View block(int s, int which) const {
    return View(data_.data() + (static_cast<size_t>(s) * 3 + which) * 3 * n_, n_, 3);
  }
  int n_ = 0;
  std::vector<double> data_;
};

}  // namespace findpath

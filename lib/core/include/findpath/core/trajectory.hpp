// Samples of a run, whichever engine made it.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <string>
#include <vector>

#include "findpath/core/model.hpp"
#include "findpath/core/data.hpp"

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

// What the sample loop hands on at the start and after every step of a run: the engine's data,
// with the state, the control the controller gives there, what it found there (L) and the
// neighbour lists as of that state. The metrics and the stored samples are observers.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void observe(const Data& data) = 0;
};

// Keeps every k-th step of a run, and its last, in a Trajectory.
class Recorder : public StepObserver {
 public:
  Recorder(Trajectory& out, int sampleEvery) : out_(out), every_(std::max(1, sampleEvery)) {}
  void observe(const Data& d) override {
    if (step_++ % every_ == 0) {
      out_.append(d.t, d.x, d.v, d.u);
      pending_ = false;
      return;
    }
    lastT_ = d.t, lastX_ = d.x, lastV_ = d.v, lastU_ = d.u;
    pending_ = true;
  }
  // Keeps the last step if it fell between samples.
  void finish() {
    if (pending_) out_.append(lastT_, lastX_, lastV_, lastU_);
    pending_ = false;
  }

 private:
  Trajectory& out_;
  int every_;
  long long step_ = 0;
  bool pending_ = false;
  double lastT_ = 0.0;
  Points lastX_, lastV_, lastU_;
};

// Hands each step to several observers, in order.
class Observers : public StepObserver {
 public:
  Observers(std::initializer_list<StepObserver*> list) : list_(list) {}
  explicit Observers(std::vector<StepObserver*> list) : list_(std::move(list)) {}
  void observe(const Data& d) override {
    for (StepObserver* o : list_) o->observe(d);
  }

 private:
  std::vector<StepObserver*> list_;
};

}  // namespace findpath

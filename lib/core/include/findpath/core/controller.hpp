// The one implementation of the feedback controllers of eq. (4)-(6), shared by every engine.
#pragma once

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "findpath/core/model.hpp"
#include "findpath/core/spatial.hpp"
#include "findpath/core/thread_pool.hpp"

namespace findpath {

class Controller {
 public:
  // pool: the run's threads, among which rows are split when the scene is large enough to pay
  // for it (null: this thread alone). The result is bit-identical for any pool, since each
  // object's row is computed by one thread in one fixed order. Both must outlive the controller.
  explicit Controller(const Model& model, ThreadPool* pool = nullptr);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // u_i = (u_i, v_i, w_i) for every object at state (x, r):
  //   gradient: u_i = -dL/dx_i - K_i r_i, with L of eq. (3), so dL/dt = -sum r_i^T K_i r_i;
  //   paper:    eq. (4)-(6) as printed (the last sum, over beta_ji, with the opposite sign).
  void accelerations(const Points& position, const Points& velocity, Points& u);

  // Whether the state of the last call lay in D(L): every W_ik and V_ij whose alpha or beta is
  // > 0 was positive there.
  bool inDomain() const;

  // L of eq. (3) at the positions of the last call and these velocities, from the sums that
  // call made: sum_i G_i (1 + F_i) + |r_i|^2 / 2. A by-product, for watching a run.
  double liapunov(const Points& velocity) const;

  // -dL/dx_i for every object (the gradient controller without its damping term).
  void minusGradient(const Points& position, Points& out);
  // -dL/dx_i for object i alone, at O(n) (for the Hessian where an object stalls).
  Eigen::Vector3d minusGradientRow(const Points& position, int i);

  // Pair terms evaluated per call: one per (object, other object) and (object, fixed antitarget)
  // pair whose parameter may be > 0 (for the local L: those within reach at the last call); the
  // unit of the controller benchmark.
  long long pairTermsPerCall() const;

  const Model& model() const { return model_; }

  // The local L keeps, for each object, a list of the objects within reach plus a skin, and
  // rebuilds them once some object has moved nearly half the skin since: how often it has.
  long long neighbourListBuilds() const { return lists_ ? lists_->builds() : 0; }

 private:
  struct Scratch;
  void rows(const Points& x, Points& out, int begin, int end, double sign);
  void localRows(const Points& x, Points& out, int begin, int end, double sign, Scratch& scratch);
  void compute(const Points& x, Points& out, double sign);

  const Model& model_;
  ThreadPool* pool_;
  Eigen::VectorXd g_;    // G_j of every object at the current call
  Eigen::VectorXd low_;  // per row: the smallest W or V of an avoided pair at the last call
  Eigen::VectorXd f_;    // per row: F_i = sum alpha/W + sum beta/V at the last call
  Points row_;           // minusGradientRow's buffer
  // The local L: the objects' neighbour lists (kept across calls), the fixed antitargets' grid
  // (built once), G in the lists' order, and each thread's gathered neighbours.
  std::unique_ptr<NeighbourLists> lists_;
  std::vector<double> sortedG_;
  SphereGrid fixedGrid_;
  std::vector<int> fixedIndex_;  // entry of the fixed grid -> fixed antitarget
  std::vector<Scratch> scratch_;
  std::unique_ptr<Scratch> rowScratch_;  // minusGradientRow's
  long long lastTerms_ = 0;
};

}  // namespace findpath

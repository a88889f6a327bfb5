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
  // With the scenario's gyroscopic gain g > 0, each u_i also gets omega_i x r_i (below).
  void accelerations(const Points& position, const Points& velocity, Points& u);

  // Gyroscopic steering (Chang, Shadden, Marsden and Olfati-Saber, 2003): u_i += omega_i x r_i,
  // that is S_i(x) r_i with S_i = [omega_i]_x skew-symmetric, so r_i . (omega_i x r_i) = 0: the
  // force does no work, dL/dt = -sum r_i^T K_i r_i still holds exactly, and L is unchanged (the
  // term is not a gradient and does not enter L). It turns an object aside instead of braking
  // it head-on into a saddle of L. With d_i the unit vector to i's target, n_i the unit vector
  // to its nearest avoided neighbour (object or fixed antitarget) at surface gap s_i:
  //   omega_i = g w_i tau_i a_i,   w_i = (1 - s_i / rho_i)^2 for s_i < rho_i, else 0,
  //   tau_i = e_i^2 / (e_i^2 + (2 rp_i)^2)   (e_i: distance to the target; 0 at the target),
  //   a_i = unit(n_i x d_i + (1 - |n_i x d_i|) k_i),  k_i = -unit(z - (z . d_i) d_i),
  // rho_i = 2 (rap_i + rp_i), z the vertical (x where d_i is nearly vertical). n_i x d_i turns
  // i away from its neighbour; k_i, which takes over as the two line up head-on (n_i x d_i ->
  // 0), turns every object to its own right about the vertical, so that a crowd circulates
  // one way instead of jamming. omega_i depends on positions only.
  // The accelerations it added at the last call (zero without it).
  const Points& gyroscopicPart() const { return gyro_; }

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
  // pair whose parameter may be > 0 (for the local L: the neighbour list entries, within reach
  // plus the skin, and the fixed antitargets within reach, at the last call); the unit of the
  // controller benchmark.
  long long pairTermsPerCall() const;

  const Model& model() const { return model_; }

  // The local L keeps, for each object, a list of the objects within reach plus a skin, and
  // rebuilds them once the two farthest moves since the build add up to 0.95 of the skin: how
  // often it has.
  long long neighbourListBuilds() const { return lists_ ? lists_->builds() : 0; }

 private:
  struct Scratch;
  void rows(const Points& x, Points& out, int begin, int end, double sign);
  // The local L's rows of sorted positions [begin, end): into `direct` (and low_, f_), minus
  // K r where damping_ is set, where given; else into sortedRows_.
  void localRows(int begin, int end, double sign, Scratch& scratch, Points* direct = nullptr);
  // -dL/dx (with sign for the last sum), minus K r where velocity is given.
  void compute(const Points& x, Points& out, double sign, const Points* velocity = nullptr);
  void gyroscopic(const Points& x, const Points& v, Points& u);

  const Model& model_;
  ThreadPool* pool_;
  Eigen::VectorXd g_;    // G_j of every object at the current call
  Eigen::VectorXd low_;  // per row: the smallest W or V of an avoided pair at the last call
  Eigen::VectorXd f_;    // per row: F_i = sum alpha/W + sum beta/V at the last call
  Points row_;           // minusGradientRow's buffer
  const Points* damping_ = nullptr;  // the velocities of the call, for -K r in the rows' pass
  // The local L: the objects' neighbour lists (kept across calls), the fixed antitargets' grid
  // (built once), and each thread's gathered neighbours; G_j travels with the lists.
  std::unique_ptr<NeighbourLists> lists_;
  bool equalRadii_ = false;  // every object has the same radius
  struct SortedRow {         // a row's results, at its sorted position
    double u[3], low, f;
  };
  std::vector<SortedRow> sortedRows_;
  SphereGrid fixedGrid_;
  std::vector<int> fixedIndex_;  // entry of the fixed grid -> fixed antitarget
  std::vector<Scratch> scratch_;
  std::unique_ptr<Scratch> rowScratch_;  // minusGradientRow's
  long long lastTerms_ = 0;
  // Gyroscopic steering: the objects' grid (rebuilt every call), the fixed antitargets' (built
  // once), and the part it added.
  CellGrid gyroGrid_;
  SphereGrid gyroFixed_;
  std::vector<int> gyroFixedIndex_;  // entry of gyroFixed_ -> fixed antitarget
  std::vector<std::pair<int, int>> gyroRuns_;
  Points gyro_;
};

}  // namespace findpath

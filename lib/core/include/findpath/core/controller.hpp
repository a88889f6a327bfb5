// The one implementation of the feedback controllers of eq. (4)-(6), shared by every engine.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <vector>

#include "findpath/core/limits.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/spatial.hpp"
#include "findpath/core/thread_pool.hpp"

namespace findpath {

struct BrakingWork;

// What one evaluation of the controller found at a state (x, r), beside the u it wrote.
struct Evaluation {
  // L of eq. (3) (or the local L) at (x, r): sum_i G_i (1 + F_i) + |r_i|^2 / 2.
  double liapunov = 0.0;
  // Every W_ik and V_ij whose alpha or beta is > 0 was positive: the state lies in D(L).
  bool inDomain = true;
  // Pair terms evaluated: one per (object, other object) and (object, fixed antitarget) pair
  // whose parameter may be > 0; for the local L the neighbour list entries (within reach plus the
  // skin) and the fixed antitargets within reach. The unit of the controller benchmark.
  long long pairTerms = 0;
  // -dL/dt that the construction gives at (x, r): sum_i r_i^T K_i r_i for the gradient controller
  // of eq. (3) (and, as the identity it fails, for the paper's), sum_i Delta_i where objects have
  // limits (limits.hpp). The certificate the report checks along a run.
  double dissipation = 0.0;
  // Under braking.hpp: the least braking clearance h of any object's pair (its barriers'
  // argument), +inf where no pair is within reach; +inf without acceleration limits.
  double leastClearance = std::numeric_limits<double>::infinity();
  // Limits (limits.hpp): objects whose gradient control asked for more than their largest
  // acceleration (and got the nearest control that keeps the certificate), objects for which no
  // such control existed (saturated: the hardest braking, their share of dL/dt possibly > 0), the
  // first of those, and by how much L may rise there (the sum of the positive shares).
  static constexpr size_t kSaturatedNamed = 4;
  int projected = 0;
  int saturated = 0;
  int saturatedObjects[kSaturatedNamed] = {-1, -1, -1, -1};
  double saturationRise = 0.0;
};

// The controller of one run's state: the model it steers by, and the buffers it keeps between
// calls. The neighbour lists it reads (and rebuilds when objects have moved far enough) belong
// to the run's data and are shared with the stages that read them after it (Data).
class Controller {
 public:
  // lists: the run's neighbour lists (null where the model needs none); pool: the run's threads,
  // among which rows are split by their grain (null: this thread alone). The result is
  // bit-identical for any pool, since each object's row is computed by one thread in one fixed
  // order. All must outlive the controller.
  Controller(const Model& model, NeighbourLists* lists, ThreadPool* pool);
  ~Controller();
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // u_i = (u_i, v_i, w_i) for every object at state (x, r):
  //   gradient: u_i = -dL/dx_i - K_i r_i, with L of eq. (3), so dL/dt = -sum r_i^T K_i r_i;
  //   paper:    eq. (4)-(6) as printed (the last sum, over beta_ji, with the opposite sign).
  // With the scenario's gyroscopic gain g > 0, each u_i also gets omega_i x r_i
  // (gyroscopicSteering).
  Evaluation accelerations(const Points& position, const Points& velocity, Points& u);
  // The same u alone, for an integrator's stage point, whose L, D(L) and dissipation no one
  // reads: without limits the sums over every object that give them are skipped (under limits
  // they come with u, in the same pass); returns the pair terms.
  long long control(const Points& position, const Points& velocity, Points& u);

  const Model& model() const { return model_; }

 private:
  struct Scratch;
  // The lists brought to the positions where a stage reads them before the rows do.
  void follow(const Points& position);
  // u of an unlimited model (rows, -K r, gyroscopic steering); returns the pair terms.
  long long unlimited(const Points& position, const Points& velocity, Points& u);
  void rows(const Points& x, Points& out, int begin, int end, double sign);
  // The local L's rows of sorted positions [begin, end): their sums into sortedRows_.
  void localRows(int begin, int end, double sign, Scratch& scratch);
  // -dL/dx (with sign for the last sum), minus K r where velocity is given; returns the terms.
  long long compute(const Points& x, Points& out, double sign, const Points* velocity);
  // The construction of limits.hpp over the rows (a top speed alone).
  Evaluation limited(const Points& x, const Points& r, Points& u);
  // braking.hpp's L and controller (some acceleration limited), in braking.cpp.
  Evaluation braking(const Points& x, const Points& r, Points& u);
  // The bounded attraction's weights w_i of this call (null where no acceleration is limited).
  const double* weights() const { return model_.accelerationLimited() ? weight_.data() : nullptr; }

  const Model& model_;
  NeighbourLists* lists_;
  ThreadPool* pool_;
  Eigen::VectorXd g_;        // G_j of every object at the current call
  Eigen::VectorXd low_;      // per row: the smallest W or V of an avoided pair at the last call
  Eigen::VectorXd f_;        // per row: F_i = sum alpha/W + sum beta/V at the last call
  bool equalRadii_ = false;  // every object has the same radius
  struct SortedRow {         // a row's avoidance sums (eq. 4-6), low and F_i, at its position
    double sums[3], low, f;
  };
  std::vector<SortedRow> sortedRows_;
  std::vector<Scratch> scratch_;
  Points gyro_;                    // the part gyroscopic steering adds
  Eigen::VectorXd weight_;         // w_i of the bounded attraction at the current call
  Points rows_;                    // -dL/dx_i, where objects have limits
  // braking.cpp's buffers: the braking vectors, each pair's solve, each object's shares.
  std::unique_ptr<BrakingWork> braking_;
  Points shares_;  // per object, under top speeds alone: K_i, its dissipation, its speed room
};

// Gyroscopic steering's part of u at (x, r), into out, from the neighbour lists as of x (rows
// split among the pool's threads by their grain). The rule (Chang, Shadden, Marsden and
// Olfati-Saber, 2003): u_i += omega_i x r_i, that is S_i(x) r_i with S_i = [omega_i]_x
// skew-symmetric, so r_i . (omega_i x r_i) = 0: the force does no work, dL/dt = -sum r_i^T K_i r_i
// still holds exactly, and L is unchanged (the term is not a gradient and does not enter L). It
// turns an object aside instead of braking it head-on into a saddle of L. With d_i the unit
// vector to i's target, n_i the unit vector to its nearest avoided neighbour (object or fixed
// antitarget) at surface gap s_i:
//   omega_i = g w_i tau_i a_i,   w_i = (1 - s_i / rho_i)^2 for s_i < rho_i, else 0,
//   tau_i = e_i^2 / (e_i^2 + (2 rp_i)^2)   (e_i: distance to the target; 0 at the target),
//   a_i = unit(n_i x d_i + (1 - |n_i x d_i|) k_i),  k_i = -unit(z - (z . d_i) d_i),
// rho_i = 2 (rap_i + rp_i), z the vertical (x where d_i is nearly vertical). n_i x d_i turns
// i away from its neighbour; k_i, which takes over as the two line up head-on (n_i x d_i ->
// 0), turns every object to its own right about the vertical, so that a crowd circulates
// one way instead of jamming. omega_i depends on positions only.
void gyroscopicSteering(const Model& model, const NeighbourLists& lists, ThreadPool* pool,
                        const Points& x, const Points& r, Points& out);

// -dL/dx_i for object i alone at positions x, at O(n) and without any run's lists (for L's
// Hessian where an object stalls).
Eigen::Vector3d minusGradientRow(const Model& model, const Points& x, int i);

}  // namespace findpath

// The one implementation of the feedback controllers of eq. (4)-(6), shared by every engine.
#pragma once

#include <Eigen/Core>

#include "findpath/core/model.hpp"

namespace findpath {

class Controller {
 public:
  // threads: rows are split among this many threads when the scene is large enough to pay for
  // it (0 = the machine's cores). The result is bit-identical for any thread count, since each
  // object's row is computed by one thread in one fixed order.
  explicit Controller(const Model& model, int threads = 0);

  // u_i = (u_i, v_i, w_i) for every object at state (x, r):
  //   gradient: u_i = -dL/dx_i - K_i r_i, with L of eq. (3), so dL/dt = -sum r_i^T K_i r_i;
  //   paper:    eq. (4)-(6) as printed (the last sum, over beta_ji, with the opposite sign).
  void accelerations(const Points& position, const Points& velocity, Points& u);

  // -dL/dx_i for every object (the gradient controller without its damping term).
  void minusGradient(const Points& position, Points& out);

  // Pair terms evaluated per call: one per (object, other object) and (object, fixed antitarget)
  // pair whose parameter may be > 0; the unit of the controller benchmark.
  long long pairTermsPerCall() const;

  const Model& model() const { return model_; }

 private:
  void rows(const Points& x, Points& out, int begin, int end, double sign) const;
  void compute(const Points& x, Points& out, double sign);

  const Model& model_;
  int threads_;
  Eigen::VectorXd g_;  // G_j of every object at the current call
};

}  // namespace findpath

// The Liapunov function L of eq. (3), written once from its definition for any scalar type, so
// that tests can differentiate it automatically and compare with the hand-derived controller.
#pragma once

#include <Eigen/Core>

#include "findpath/core/model.hpp"

namespace findpath {

template <class S>
using PointsOf = Eigen::Matrix<S, Eigen::Dynamic, 3>;

// L(x) = sum_i V_i + sum_i sum_j (alpha_ij / W_ij + beta_ij / V_ij) G_i   (eq. 3), with
//   V_i  = (|x_i - p_i|^2 + |r_i|^2) / 2,   G_i = |x_i - p_i|^2 / 2,
//   W_ik = (|x_i - c_k|^2 - R_ik^2) / 2 over the fixed antitargets k (other targets, obstacles),
//   V_ij = (|x_i - x_j|^2 - S_ij^2) / 2 over the other objects j,
// where R_ik, S_ij are the avoided radii of the model's avoidance mode. Pairs with a zero
// parameter contribute nothing.
template <class S>
S liapunov(const Model& m, const PointsOf<S>& x, const PointsOf<S>& r) {
  const int n = m.objectCount();
  S total(0.0);
  for (int i = 0; i < n; ++i) {
    const auto toTarget = (x.row(i) - m.targetCenter().row(i).template cast<S>()).eval();
    const S g = S(0.5) * toTarget.squaredNorm();
    S f(0.0);
    for (int k = 0; k < m.fixedCount(); ++k) {
      const double a = m.alpha(i, k);
      if (a <= 0.0) continue;
      const double rad = m.fixedAvoidRadius(i, k);
      const S w = S(0.5) * ((x.row(i) - m.fixedCenter().row(k).template cast<S>()).squaredNorm() -
                            S(rad * rad));
      f += S(a) / w;
    }
    for (int j = 0; j < n; ++j) {
      const double b = m.beta(i, j);
      if (b <= 0.0) continue;
      const double rad = m.movingAvoidRadius(i, j);
      const S v = S(0.5) * ((x.row(i) - x.row(j)).squaredNorm() - S(rad * rad));
      f += S(b) / v;
    }
    total += g + S(0.5) * r.row(i).squaredNorm() + f * g;
  }
  return total;
}

inline double liapunov(const Model& m, const Points& x, const Points& r) {
  return liapunov<double>(m, x, r);
}

}  // namespace findpath

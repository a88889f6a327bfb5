// The Liapunov function L of eq. (3), written once from its definition for any scalar type, so
// that tests can differentiate it automatically and compare with the hand-derived controller.
#pragma once

#include <Eigen/Core>

#include "findpath/core/limits.hpp"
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
//
// The local L (a scenario's interaction_range R > 0) replaces each 1/W of an avoidance term by
//   psi(W) = (1 - W/W_R)^3 / W  for W < W_R,  0 beyond,  W_R = R (2 rho + R) / 2,
// where rho is the avoided radius: W_R is the W at which the two surfaces are R apart. Near the
// avoided sphere psi(W) ~ 1/W, so D(L) and the barrier are those of eq. (3); psi, psi' and psi''
// vanish at W_R, so the terms and the controller (its gradient) are continuous, with a
// continuous derivative, where pairs come into range; and as R grows psi(W) -> 1/W, eq. (3).
// Its derivative, which the controller uses, is
//   -psi'(W) = (1 - W/W_R)^2 (1 + 2 W/W_R) / W^2.
//
// Where objects have limits (limits.hpp), G_i becomes the bounded attraction A_i for an object
// whose acceleration is limited, and |r_i|^2 / 2 the velocity barrier K_i for one whose speed is.
template <class S>
S barrierOf(const S& w, double rho, double range) {
  if (range <= 0.0) return S(1.0) / w;
  const double wr = 0.5 * range * (2.0 * rho + range);
  // Zero, with derivatives of w's size (automatic differentiation needs them coherent).
  if (!(w < S(wr))) return w * 0.0;
  const S t = S(1.0) - w / S(wr);
  return t * t * t / w;
}

template <class S>
S liapunov(const Model& m, const PointsOf<S>& x, const PointsOf<S>& r) {
  const int n = m.objectCount();
  const double range = m.interactionRange();
  S total(0.0);
  for (int i = 0; i < n; ++i) {
    const auto toTarget = (x.row(i) - m.targetCenter().row(i).template cast<S>()).eval();
    // G_i, or the bounded attraction A_i where the object's acceleration is limited.
    const S g = attractionTerm(toTarget.squaredNorm(), m.attractionKnee()(i));
    S f(0.0);
    for (int k = 0; k < m.fixedCount(); ++k) {
      const double a = m.alpha(i, k);
      if (a <= 0.0) continue;
      const double rad = m.fixedAvoidRadius(i, k);
      const S w = S(0.5) * ((x.row(i) - m.fixedCenter().row(k).template cast<S>()).squaredNorm() -
                            S(rad * rad));
      f += S(a) * barrierOf(w, rad, range);
    }
    for (int j = 0; j < n; ++j) {
      const double b = m.beta(i, j);
      if (b <= 0.0) continue;
      const double rad = m.movingAvoidRadius(i, j);
      const S v = S(0.5) * ((x.row(i) - x.row(j)).squaredNorm() - S(rad * rad));
      f += S(b) * barrierOf(v, rad, range);
    }
    total += g + kineticTerm(r.row(i).squaredNorm(), m.maxSpeed()(i), m.speedBarrier()(i)) + f * g;
  }
  return total;
}

inline double liapunov(const Model& m, const Points& x, const Points& r) {
  return liapunov<double>(m, x, r);
}

}  // namespace findpath

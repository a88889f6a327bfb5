// Top speeds and largest accelerations of the objects' vehicles, held by construction: a barrier
// in velocity space inside L, a bounded attraction, and, under an acceleration limit, barriers
// that count each object's braking distance (braking.hpp), so that a control within the limit
// that keeps L falling always exists; never a clip that breaks dL/dt <= 0.
//
// Object i may have a top speed V_i and a largest acceleration a_i. L holds
//   K_i(r) = |r|^2 / 2 + eta_i t^3 / (V_i^2 - |r|^2),  t = max(0, |r|^2 - s0) / (V_i^2 - s0),
//   s0 = (kSpeedKnee V_i)^2,  eta_i = kSpeedBarrier V_i^4,
// a barrier in velocity space that is exactly |r|^2 / 2 below the knee kSpeedKnee V_i (a run whose
// speeds stay below it is the run without the limit, bit for bit) and -> inf as |r| -> V_i. Its
// gradient in r is c_i r with
//   c_i = 1 + 2 eta_i (3 t^2 / ((V_i^2 - s0) (V_i^2 - |r|^2)) + t^3 / (V_i^2 - |r|^2)^2) >= 1,
// continuous with its derivative at the knee. And
//   A_i = delta_i^2 (sqrt(1 + |e_i|^2 / delta_i^2) - 1),  e_i = x_i - p_i,  delta_i =
//   kAttractionKnee a_i,
// the pseudo-Huber attraction: |e|^2 / 2 near the target, delta_i |e| far from it; its gradient is
// w_i e_i with w_i = 1 / sqrt(1 + |e_i|^2 / delta_i^2), shorter than delta_i.
// With a top speed alone, L = sum_i G_i (1 + F_i) + K_i(r_i) (eq. 3 with K_i for |r_i|^2 / 2) and
// the gradient controller u_i = -q_i / c_i - K_i r_i (q_i = dL/dx_i, the controller's rows) gives
//   dL/dt = sum_i q_i . r_i + c_i r_i . u_i = -sum_i c_i r_i^T K_i r_i <= 0,
// so L never rises and, since K_i(r_i) <= L, |r_i| stays below V_i. Under an acceleration limit
// L and the controller are braking.hpp's. Either way the identity the report checks along a run
// is dL/dt = -sum_i Delta_i, Delta_i = -(object i's share), which the controller returns
// (Evaluation::dissipation).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace findpath {

// eta_i = kSpeedBarrier V_i^4: c_i is 1 up to 0.8 V_i, 1.25 at 0.9 V_i and 2.7 at 0.95 V_i, so
// that a vehicle cruises near its top speed while the barrier keeps it below.
constexpr double kSpeedBarrier = 0.01;
// The speed below which K_i is |r|^2 / 2 exactly, as a share of V_i.
constexpr double kSpeedKnee = 0.8;
// The share of the gradient controller's dissipation a limited control keeps.
constexpr double kTheta = 0.1;
// delta_i = kAttractionKnee a_i: the attraction pulls with less than the braking rate b_i that the
// braking distances assume (braking.hpp), so that braking always beats it.
constexpr double kAttractionKnee = 0.75;

// K_i(r) with s = |r|^2 (eta = 0: |r|^2 / 2); +inf at and beyond the top speed. Below the knee
// the barrier adds nothing at all (no difference of nearly equal numbers, whatever V_i).
template <class S>
S kineticTerm(const S& s, double topSpeed, double eta) {
  if (!(eta > 0.0)) return S(0.5) * s;
  const double v2 = topSpeed * topSpeed, s0 = kSpeedKnee * kSpeedKnee * v2;
  if (!(s > S(s0))) return S(0.5) * s;
  if (!(s < S(v2))) return S(std::numeric_limits<double>::infinity());
  const S t = (s - S(s0)) / S(v2 - s0);
  return S(0.5) * s + S(eta) * t * t * t / (S(v2) - s);
}

// c_i = 2 dK_i/ds at s = |r|^2 (1 below the knee; +inf at and beyond the top speed).
inline double speedSlope(double s, double topSpeed, double eta) {
  if (!(eta > 0.0)) return 1.0;
  const double v2 = topSpeed * topSpeed, s0 = kSpeedKnee * kSpeedKnee * v2;
  if (!(s > s0)) return 1.0;
  if (!(s < v2)) return std::numeric_limits<double>::infinity();
  const double span = v2 - s0, room = v2 - s, t = (s - s0) / span;
  return 1.0 + 2.0 * eta * (3.0 * t * t / (span * room) + t * t * t / (room * room));
}

// A_i with e2 = |e_i|^2 (delta = inf: e2 / 2), written without cancellation near the target.
template <class S>
S attractionTerm(const S& e2, double knee) {
  using std::sqrt;
  if (!std::isfinite(knee)) return S(0.5) * e2;
  return e2 / (sqrt(S(1.0) + e2 / S(knee * knee)) + S(1.0));
}

// u where rounding left it longer than a (the clip (a / |u|) u, or a point of the circle, may
// come out an ulp or two beyond the ball): shortened by a few ulps until |u| <= a (1 - 2^-50),
// so that no reported acceleration exceeds the limit the user set, even by 1e-16. The margin
// of four ulps covers any order of summing |u|'s squares (a row of the trajectory, NumPy's
// norm), which can differ from this one by an ulp or two.
inline void holdLength(Eigen::Vector3d& u, double a) {
  const double inside = a * (1.0 - 0x1p-50);
  for (int k = 0; k < 16 && u.norm() > inside; ++k) u *= 1.0 - 0x1p-51;
}

// The point of { u : |u| <= a, p . u <= bound } nearest uWanted, where that set is not empty
// (bound >= -a |p|); else the point of the ball that lowers p . u most, -a p / |p|, and saturated.
// Only u's component along p meets the halfspace, so the nearest point is exact: uWanted itself,
// the radial clip, the plane, or the circle where they meet.
struct Admissible {
  Eigen::Vector3d u;
  bool projected = false;  // uWanted was not admissible
  bool saturated = false;  // the set was empty
};

inline Admissible nearestAdmissible(const Eigen::Vector3d& uWanted, const Eigen::Vector3d& p,
                                    double bound, double a) {
  Admissible out;
  out.u = uWanted;
  const double pn = p.norm();
  const bool inBall = !(uWanted.squaredNorm() > a * a);
  if (!(pn > 0.0)) {
    // Nothing of u enters the share (at rest): only |u| <= a binds, and bound >= 0 holds.
    if (!inBall) {
      out.u = (a / uWanted.norm()) * uWanted;
      out.projected = true;
    }
    if (std::isfinite(a)) holdLength(out.u, a);
    return out;
  }
  const Eigen::Vector3d n = p / pn;
  const double beta = bound / pn;  // n . u <= beta
  if (inBall && n.dot(uWanted) <= beta) {
    // Admissible, but maybe within an ulp of the ball's edge: kept inside as a projected one is.
    if (std::isfinite(a) && uWanted.squaredNorm() > a * a * (1.0 - 0x1p-48)) holdLength(out.u, a);
    return out;
  }
  out.projected = true;
  if (beta < -a) {
    out.saturated = true;
    out.u = -a * n;
  } else if (!std::isfinite(a)) {
    out.u = uWanted - (n.dot(uWanted) - beta) * n;
  } else {
    const Eigen::Vector3d clipped = inBall ? uWanted : ((a / uWanted.norm()) * uWanted).eval();
    if (n.dot(clipped) <= beta) {
      out.u = clipped;
    } else {
      const Eigen::Vector3d onPlane = uWanted - (n.dot(uWanted) - beta) * n;
      if (onPlane.squaredNorm() <= a * a) {
        out.u = onPlane;
      } else {
        Eigen::Vector3d across = uWanted - n.dot(uWanted) * n;
        if (!(across.squaredNorm() > 0.0)) across = n.unitOrthogonal();
        out.u = beta * n + std::sqrt(std::max(0.0, a * a - beta * beta)) * across.normalized();
      }
    }
  }
  if (std::isfinite(a)) holdLength(out.u, a);
  return out;
}

}  // namespace findpath

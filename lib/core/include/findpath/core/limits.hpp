// Top speeds and largest accelerations of the objects' vehicles, held by construction: a barrier
// in velocity space inside L, a bounded attraction, and the nearest admissible control where the
// gradient controller asks for more than a vehicle has, never a clip that breaks dL/dt <= 0.
//
// The construction. Object i may have a top speed V_i and a largest acceleration a_i. L becomes
//   L = sum_i A_i (1 + F_i) + K_i(r_i),
//   K_i(r) = |r|^2 / 2 + eta_i (1 / (V_i^2 - |r|^2) - 1 / V_i^2),  eta_i = kSpeedBarrier V_i^4,
// a barrier in velocity space: K_i(0) = 0 and K_i -> inf as |r| -> V_i (|r|^2 / 2 where V_i is
// unbounded). Its gradient in r is c_i r with c_i = 1 + 2 eta_i / (V_i^2 - |r|^2)^2 >= 1.
//   A_i = delta_i^2 (sqrt(1 + |e_i|^2 / delta_i^2) - 1),  e_i = x_i - p_i,  delta_i = a_i / 2,
// the pseudo-Huber attraction: |e|^2 / 2 near the target, delta_i |e| far from it; its gradient is
// w_i e_i with w_i = 1 / sqrt(1 + |e_i|^2 / delta_i^2), shorter than delta_i (G_i of eq. 3 where
// a_i is unbounded, whose gradient grows with the distance and multiplies every repulsion). F_i is
// that of eq. (3) (or the local L), weighted by A_i where eq. (3) weights by G_i.
// With q_i = dL/dx_i (the controller's rows, with A for G) the gradient controller is
//   u°_i = -q_i / c_i - w_i K_i r_i  (+ gyroscopic steering's omega_i x r_i, which does no work),
// and along it
//   dL/dt = sum_i q_i . r_i + c_i r_i . u_i = -sum_i c_i w_i r_i^T K_i r_i <= 0.
// The damping is K_i w_i (w_i = 1 where a_i is unbounded): any positive damping keeps the
// certificate, and this one lets a vehicle far from its target cruise near its top speed, where
// K_i alone would hold it to |dA_i/dx| / K_i <= a_i / K_i; near the target w_i -> 1, the paper's.
// So L never rises, and since K_i(r_i) <= L, |r_i| stays below V_i by construction: V_i^2 - |r_i|^2
// >= eta_i / (L(0) + eta_i / V_i^2) > 0.
// The acceleration: where |u°_i| > a_i, u_i is the point of
//   U_i = { u : |u| <= a_i, q_i . r_i + c_i r_i . u <= -kTheta D_i }, D_i = c_i w_i r_i^T K_i r_i,
// nearest u°_i: the ball of the limit cut by the halfspace where object i's own share of dL/dt
// still dissipates kTheta of what u° did. Only u's component along r_i enters dL/dt, so the
// nearest point is exact: the radial clip, or the plane, or the circle where they meet. Then
// dL/dt <= -kTheta sum D_i: the certificate holds, and |u_i| <= a_i.
// U_i is empty where q_i . r_i + kTheta D_i > c_i a_i |r_i|: the object climbs L faster than its
// hardest braking can undo (a crowd pressed together at speed). There both cannot hold, and the
// vehicle's limit wins: u_i = -a_i r_i / |r_i|, its share of dL/dt is q_i . r_i - c_i a_i |r_i|,
// which may be > 0, and the run says so (Evaluation::saturated, report.json's limits.saturated).
// The identity the report checks along a run is dL/dt = -sum_i Delta_i with
// Delta_i = -(q_i . r_i + c_i r_i . u_i), which the controller returns (Evaluation::dissipation).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace findpath {

// eta_i = kSpeedBarrier V_i^4: c_i is 1.02 at rest, 1.55 at 0.9 V_i and 3.1 at 0.95 V_i, so that
// a vehicle cruises near its top speed while the barrier keeps it below.
constexpr double kSpeedBarrier = 0.01;
// The share of the gradient controller's dissipation a limited control keeps.
constexpr double kTheta = 0.1;
// delta_i = kAttractionKnee a_i: the attraction pulls with at most half of what a vehicle can
// brake with, so that one carried away from its target (overshooting, or pushed by a crowd) can
// still brake against it with room for its neighbours' barriers.
constexpr double kAttractionKnee = 0.75;

// K_i(r) with s = |r|^2 (eta = 0: |r|^2 / 2); +inf at and beyond the top speed.
template <class S>
S kineticTerm(const S& s, double topSpeed, double eta) {
  if (!(eta > 0.0)) return S(0.5) * s;
  const double v2 = topSpeed * topSpeed;
  if (!(s < S(v2))) return S(std::numeric_limits<double>::infinity());
  return S(0.5) * s + S(eta) / (S(v2) - s) - S(eta / v2);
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

// What the limits made of one object's control.
struct LimitedControl {
  Eigen::Vector3d u;         // the control
  double dissipation = 0.0;  // Delta_i = -(q_i . r_i + c_i r_i . u_i)
  bool projected = false;    // u°_i asked for more than a_i
  bool saturated = false;    // U_i was empty: the hardest braking, the certificate not held
};

// u_i from u°_i (gyroscopic steering included) at velocity r with c_i, -q_i (`minusQ`, the rows),
// the damping w_i K_i (`damping`, per axis) and the largest acceleration a (inf: none).
inline LimitedControl limitControl(const Eigen::Vector3d& uNominal, const Eigen::Vector3d& r,
                                   const Eigen::Vector3d& minusQ, const Eigen::Vector3d& damping,
                                   double c, double a) {
  LimitedControl out;
  out.u = uNominal;
  const double nominal = c * (r.array().square() * damping.array()).sum();  // D_i
  out.dissipation = nominal;
  if (!(uNominal.squaredNorm() > a * a)) {
    // Within the ball, but maybe within an ulp of its edge: kept inside as a projected one is.
    if (std::isfinite(a) && uNominal.squaredNorm() > a * a * (1.0 - 0x1p-48)) {
      holdLength(out.u, a);
      out.dissipation = minusQ.dot(r) - c * r.dot(out.u);
    }
    return out;
  }
  out.projected = true;
  const double speed = r.norm();
  const double length = uNominal.norm();
  if (!(speed > 0.0)) {
    // At rest only |u| <= a binds: nothing of u enters dL/dt.
    out.u = (a / length) * uNominal;
    holdLength(out.u, a);
    out.dissipation = 0.0;
    return out;
  }
  const Eigen::Vector3d n = r / speed;
  // n . u <= beta keeps the share of dL/dt at -kTheta D_i.
  const double beta = (minusQ.dot(r) - kTheta * nominal) / (c * speed);
  if (beta < -a) {
    out.saturated = true;
    out.u = -a * n;
  } else {
    const Eigen::Vector3d clipped = (a / length) * uNominal;
    if (n.dot(clipped) <= beta) {
      out.u = clipped;
    } else {
      const Eigen::Vector3d onPlane = uNominal - (n.dot(uNominal) - beta) * n;
      if (onPlane.squaredNorm() <= a * a) {
        out.u = onPlane;
      } else {
        Eigen::Vector3d across = uNominal - n.dot(uNominal) * n;
        if (!(across.squaredNorm() > 0.0)) across = n.unitOrthogonal();
        out.u = beta * n + std::sqrt(std::max(0.0, a * a - beta * beta)) * across.normalized();
      }
    }
  }
  holdLength(out.u, a);
  out.dissipation = minusQ.dot(r) - c * r.dot(out.u);
  return out;
}

}  // namespace findpath

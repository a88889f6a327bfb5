// Safety by construction under an acceleration limit: the avoidance of L counts where each object
// would go if it braked from now on, so that braking, one direction per object, lowers every one
// of its barriers at once, and a control within the limit that keeps L falling always exists.
//
// Object i with largest acceleration a_i brakes at b_i = kBrakeShare a_i. Braking from velocity
// r_i it slides along the segment from x_i to x_i + w_i, w_i = |r_i| r_i / (2 b_i) (its stopping
// distance |r_i|^2 / (2 b_i) along r_i; w_i = 0 where a_i is unbounded: it stops at once). The
// segment lies in the spheroid E_i(x_i, w_i) whose support function (relative to x_i) is
//   sigma(m; w) = (m.w + sqrt((m.w)^2 + k^2 |w|^2 |m|^2)) / 2,   k = kBrakingWidth:
// the segment's axis, a little longer, and k |w| / 2 across (a point where w = 0). Two objects'
// braking clearance is the distance between their spheroids less the avoided radius R_ij,
//   h_ij = max_{|m| = 1} f_ij(m) - R_ij,   f_ij(m) = m.(x_i - x_j) - sigma(-m; w_i) - sigma(m;
//   w_j),
// (f_ij(m): how far apart E_i and E_j are along m; its maximum is their distance, at the unique m*
// of two strictly convex sets), and an object's and a fixed sphere's
//   h_ik = max_{|m| = 1} m.(x_i - c_k) - sigma(-m; w_i) - R_ik.
// h > 0: the objects' braking paths, grown by their radii, do not touch; h <= 0 at the start is a
// start that cannot brake, refused.
//
// Why braking keeps h: under u_i = -lambda r_i / |r_i| with lambda >= b_i, r_i keeps its direction
// and dw_i/dt = -lambda r_i / b_i, so the segment's start moves forward along it and its end moves
// back: the rest of the braking path is a piece of the old one, and so is its spheroid (a spheroid
// on a sub-segment, with width in proportion, lies inside the spheroid on the segment). For a fixed
// m, f_ij(m) is the separation along m of two sets one of which shrinks: it cannot fall. The
// maximum over m of functions that cannot fall cannot fall either. So object i's part of dh/dt
// (j's state held) is >= 0 under its own braking, for every one of its pairs at once, whatever
// its neighbours do: the one direction -r_i / |r_i| serves them all. By Danskin's theorem
// (m* unique), dh/dt = grad h . (state's motion) with grad h that of f at m*:
//   dh/dx_i = m*,  dh/dx_j = -m*,  dh/dw_i = -d sigma(-m*; w_i)/dw,  dh/dw_j = -d sigma(m*;
//   w_j)/dw,
// and dh/dr = J^T dh/dw, J = (|r| I + r r^T / |r|) / (2 b) (0 at rest).
//
// L (with the bounded attraction A_i and the speed barrier K_i of limits.hpp) is
//   L = sum_i A_i + K_i(r_i) + sum_i sum_{j != i} beta_ij psi(h_ij) + sum_i sum_k alpha_ik
//   psi(h_ik)
// with psi the local barrier of liapunov.hpp in h, psi(h) = (1 - h / rho)^3 / h below rho (rho the
// scenario's interaction_range; for the global L the pair's avoided radius), so that L is 0 with
// every object home where the homes are farther apart than that. Its derivative along system (2) is
// a sum of shares, one per object, each with object i's control alone in it:
//   dL/dt = sum_i q_i . r_i + p_i . u_i,   q_i = dL/dx_i,  p_i = dL/dr_i.
// Under u_i = -b_i r_i / |r_i| object i's share is at most |r_i| (delta_i - c_i b_i) <= 0: A_i's
// gradient is shorter than its knee del_i = kAttractionKnee a_i < b_i, K_i's is c_i r_i with
// c_i >= 1, and every barrier's part is psi' (<= 0) times a part of dh/dt that is >= 0. So the most
// dissipation within the limit, M_i = a_i |p_i| - q_i . r_i, is >= |r_i| (c_i a_i - delta_i) > 0
// for a moving object, and the admissible controls
//   U_i = { u : |u| <= a_i,  q_i . r_i + p_i . u <= -kTheta min(D_i, M_i) },
// D_i = c_i w_i r_i^T K_i r_i (the damping of limits.hpp), are never empty: no object saturates,
// and dL/dt <= -kTheta sum_i min(D_i, M_i) <= 0 from every start with every h > 0. Since L then
// never rises, no h reaches 0 (psi -> inf) and no top speed is reached (K_i -> inf): no two
// solids touch, the limits hold, and L is a certificate all the way.
//
// The control is the point of U_i nearest a desired one (a safety filter whose feasibility is
// proved, not hoped for): toward the target at the cruising speed, slowing to arrive, turned
// about the vertical by the neighbours ahead (a roundabout), pushed away from them by the
// barriers, plus gyroscopic steering where the scenario asks.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "findpath/core/points.hpp"

namespace findpath {

// b_i = kBrakeShare a_i: the rate every braking distance assumes. Above the attraction's knee
// (kAttractionKnee, limits.hpp), so that braking beats the pull of the target; below 1, so that
// braking at a_i dissipates with room to spare.
constexpr double kBrakeShare = 0.9;
// k: the braking spheroid's half-width across its axis, as a share of the braking distance. Two
// neighbours flying side by side lose only k |w| between them; k > 0 keeps the spheroids strictly
// convex, so that m* is unique and h smooth.
constexpr double kBrakingWidth = 0.1;
// The cruising speed as a share of the top speed: above the speed barrier's knee (kSpeedKnee),
// where c_i is 2.7, and below the top speed.
constexpr double kCruise = 0.95;
// The desired control's time constant, in units of V_i / a_i (the time to reach the top speed).
constexpr double kTrackTime = 0.5;
// How much of the cruising speed the neighbours within kSteerReach turn the desired velocity by,
// about the vertical (a roundabout).
constexpr double kRoundabout = 1.0;
// How far past the braking paths (in avoided radii) a neighbour turns the roundabout.
constexpr double kSteerReach = 1.0 / 3.0;
// The deceleration the desired speed plans to arrive with, as a share of a_i.
constexpr double kArrivalShare = 0.5;

// w = |r| r / (2 b) (0 where b is +inf).
inline Eigen::Vector3d brakingVector(const Eigen::Vector3d& r, double b) {
  if (!std::isfinite(b)) return Eigen::Vector3d::Zero();
  return (r.norm() / (2.0 * b)) * r;
}

// The largest sigma(m; w) over unit m for |w| = length: how far the spheroid reaches from x_i.
inline double supportBound(double length) {
  return 0.5 * length * (1.0 + std::sqrt(1.0 + kBrakingWidth * kBrakingWidth));
}

// sigma(n; w) of a unit n, and its gradient and Hessian (of the homogeneous extension) read on
// the plane tangent to n in an orthonormal basis (e1, e2) of it: with t = n.w, k2 = k^2 |w|^2,
// nu = sqrt(t^2 + k2) and w_a = e_a.w (e_a.n = 0),
//   sigma = (t + nu) / 2,   g_a = w_a (1 + t / nu) / 2,   H_ab = k2 (w_a w_b / nu^3 + delta_ab / nu) / 2
// (all 0 where w = 0).
struct TangentSupport {
  double value = 0.0, g1 = 0.0, g2 = 0.0, h11 = 0.0, h12 = 0.0, h22 = 0.0;
};

// sigma(n; w) alone, of a unit n, with k2 = k^2 |w|^2.
inline double supportValue(const Eigen::Vector3d& n, const Eigen::Vector3d& w, double k2) {
  const double t = n.dot(w);
  return 0.5 * (t + std::sqrt(t * t + k2));
}
inline double supportValue(const Eigen::Vector3d& n, const Eigen::Vector3d& w) {
  return supportValue(n, w, kBrakingWidth * kBrakingWidth * w.squaredNorm());
}

inline TangentSupport tangentSupport(const Eigen::Vector3d& n, const Eigen::Vector3d& e1,
                                     const Eigen::Vector3d& e2, const Eigen::Vector3d& w,
                                     double k2) {
  TangentSupport s;
  if (!(k2 > 0.0)) return s;
  const double t = n.dot(w), nu = std::sqrt(t * t + k2);
  const double w1 = e1.dot(w), w2 = e2.dot(w);
  s.value = 0.5 * (t + nu);
  const double slope = 0.5 * (1.0 + t / nu);
  s.g1 = slope * w1;
  s.g2 = slope * w2;
  const double across = 0.5 * k2 / nu, along = across / (nu * nu);
  s.h11 = along * w1 * w1 + across;
  s.h12 = along * w1 * w2;
  s.h22 = along * w2 * w2 + across;
  return s;
}

// d sigma(m; w) / dw at a unit m (0 at w = 0, where sigma is 0 and J is 0 beside it).
inline Eigen::Vector3d supportByW(const Eigen::Vector3d& m, const Eigen::Vector3d& w) {
  const double w2 = w.squaredNorm();
  if (!(w2 > 0.0)) return Eigen::Vector3d::Zero();
  const double k2 = kBrakingWidth * kBrakingWidth;
  const double t = m.dot(w);
  const double nu = std::sqrt(t * t + k2 * w2);
  return 0.5 * (m + (t * m + k2 * w) / nu);
}

// dh/dr = J^T dh/dw with J = (|r| I + r r^T / |r|) / (2 b) (0 at rest or where b is +inf).
inline Eigen::Vector3d byVelocity(const Eigen::Vector3d& r, double b, const Eigen::Vector3d& byW) {
  const double speed = r.norm();
  if (!std::isfinite(b) || !(speed > 0.0)) return Eigen::Vector3d::Zero();
  return (speed * byW + r * (r.dot(byW) / speed)) / (2.0 * b);
}

// The braking clearance of a pair before its avoided radius is taken off, max_m f(m), with m*
// and the gradients of the maximum in both objects' states (j's w = 0: a fixed sphere).
struct Separation {
  double value = 0.0;                           // max_m f(m): h + R
  Eigen::Vector3d m = Eigen::Vector3d::Zero();  // m*, from j's side toward i's
  Eigen::Vector3d byWi = Eigen::Vector3d::Zero(), byWj = Eigen::Vector3d::Zero();
  int iterations = 0;
};

// f(m) along the line of the objects' centres, m = d / |d|, and along that of the spheroids'
// centres (x + w / 2): each at most the maximum, so a pair whose f there already clears the
// range needs no solve.
struct CentreLines {
  double objects, spheroids;
};
inline CentreLines separationAlongCentres(const Eigen::Vector3d& d, const Eigen::Vector3d& wi,
                                          const Eigen::Vector3d& wj) {
  const double dist = d.norm();
  if (!(dist > 0.0)) {
    const double none = -std::numeric_limits<double>::infinity();
    return {none, none};
  }
  const Eigen::Vector3d m = d / dist;
  CentreLines out;
  out.objects = dist - supportValue(-m, wi) - supportValue(m, wj);
  out.spheroids = out.objects;
  const Eigen::Vector3d centres = d + 0.5 * (wi - wj);
  if (centres.squaredNorm() > 0.0) {
    const Eigen::Vector3d c = centres.normalized();
    out.spheroids = c.dot(d) - supportValue(-c, wi) - supportValue(c, wj);
  }
  return out;
}

// max over unit m of f(m) = m.d - sigma(-m; wi) - sigma(m; wj), d = x_i - x_j, by Newton's
// method on the sphere from the line of centres. f is concave in m and 1-homogeneous, so where the
// spheroids are apart (f(m*) > 0) its Hessian on the sphere, P f'' P - f P, is negative definite:
// each step is an ascent, kept so by halving. On the plane tangent to m (basis e1, e2) f's
// gradient is e_a.d + g_a(sigma_i at -m) - g_a(sigma_j at m) and its Hessian -H_i - H_j - f
// (tangentSupport; the two sign changes of sigma(-m) cancel in H). It stops where that gradient
// is within rounding of 0 (kSeparationTolerance of the scene's lengths), where a full Newton step
// was below kConverged (the next gradient, quadratic in it, would be below that tolerance), or
// where a step no longer moves m. Where the braking paths already meet (f <= 0 along the line of
// centres and every step), the value returned is at most the maximum: the caller then finds
// h <= 0, outside D(L).
inline Separation separation(const Eigen::Vector3d& d, const Eigen::Vector3d& wi,
                             const Eigen::Vector3d& wj) {
  constexpr double kSeparationTolerance = 1e-12;
  constexpr double kConverged = 1e-7;
  Separation out;
  const double dist = d.norm();
  if (!(dist > 0.0)) {
    out.value = -std::numeric_limits<double>::infinity();
    return out;
  }
  const double k2i = kBrakingWidth * kBrakingWidth * wi.squaredNorm();
  const double k2j = kBrakingWidth * kBrakingWidth * wj.squaredNorm();
  auto value = [&](const Eigen::Vector3d& m) {
    return m.dot(d) - supportValue(-m, wi, k2i) - supportValue(m, wj, k2j);
  };
  // From the line of the spheroids' centres (x + w / 2), nearer m* than the line of the objects'
  // where the braking vectors differ, if it is as good a start.
  Eigen::Vector3d m = d / dist;
  double f = value(m);
  const Eigen::Vector3d centres = d + 0.5 * (wi - wj);
  if (centres.squaredNorm() > 0.0) {
    const Eigen::Vector3d c = centres.normalized();
    const double fc = value(c);
    if (fc > f) m = c, f = fc;
  }
  const double scale = dist + wi.norm() + wj.norm();
  const bool still = !(k2i > 0.0) && !(k2j > 0.0);
  for (int it = 0; !still && it < 16; ++it) {
    const Eigen::Vector3d e1 = m.unitOrthogonal(), e2 = m.cross(e1);
    const TangentSupport si = tangentSupport(-m, e1, e2, wi, k2i);
    const TangentSupport sj = tangentSupport(m, e1, e2, wj, k2j);
    const Eigen::Vector2d g(e1.dot(d) + si.g1 - sj.g1, e2.dot(d) + si.g2 - sj.g2);
    out.iterations = it + 1;
    if (g.norm() <= kSeparationTolerance * scale) break;
    // The Hessian on the sphere, [[a, b], [b, c]], and the Newton step -H^-1 g.
    const double ha = -si.h11 - sj.h11 - f, hb = -si.h12 - sj.h12, hc = -si.h22 - sj.h22 - f;
    const double det = ha * hc - hb * hb;
    Eigen::Vector2d step(-(hc * g(0) - hb * g(1)) / det, -(ha * g(1) - hb * g(0)) / det);
    // Where the Hessian is not negative definite (f <= 0), or the solve failed: a gradient step.
    const bool newton = ha < 0.0 && det > 0.0 && step.allFinite();
    if (!newton) step = g / std::max(scale, g.norm());
    bool moved = false, converged = false;
    for (int half = 0; half < 12 && !moved; ++half, step *= 0.5) {
      const Eigen::Vector3d next = (m + step(0) * e1 + step(1) * e2).normalized();
      const double fn = value(next);
      // Within rounding of f is no worse: near m* f is flat to second order.
      if (fn >= f - 1e-15 * scale) {
        moved = (next - m).squaredNorm() > 1e-30;
        converged = newton && half == 0 && step.norm() <= kConverged;
        m = next;
        f = std::max(f, fn);
      }
    }
    if (!moved || converged) break;
  }
  out.value = f;
  out.m = m;
  out.byWi = -supportByW(-m, wi);
  out.byWj = -supportByW(m, wj);
  return out;
}

// One pair of neighbours as braking.cpp solves it, once for both: from the side of the object of
// the lower index ("first"), d = x_first - x_second.
struct PairSolve {
  double dist = 0.0;   // |d|
  double along = 0.0;  // f along the line of the objects' centres (where the pair is surely out
                       // of every reach, a lower bound of it: |d| less both spheroids' reach)
  bool solved = false; // the pair's barrier may be > 0: separation() was run
  Separation sep;      // its maximum, m* (from second toward first) and the gradients in w
};

// braking.cpp's buffers between calls (Controller::braking): each object's braking vector and
// reach, each list entry's solve, each object's shares of the evaluation.
struct BrakingWork {
  Points w;                 // w_i
  Eigen::VectorXd reach;    // supportBound(|w_i|)
  // Per list entry from a first object to a second: where its PairSolve is, part << 32 | index
  // into solves[part] (-1: the pair is surely out of every reach, neither avoids the other, or
  // the entry is a second's).
  std::vector<long long> slot;
  std::vector<std::vector<PairSolve>> solves;  // per part of the lists' work
  // Per object: its share of L, of the dissipation and of the rise where saturated; its least
  // braking clearance and speed room; its pair terms; whether its control was projected and
  // whether it saturated.
  Eigen::VectorXd value, dissipation, rise, low, speedRoom;
  std::vector<long long> terms;
  std::vector<unsigned char> projected, saturated;
};

}  // namespace findpath

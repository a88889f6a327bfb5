// braking.hpp's L and its controller: each object's barriers against its neighbours' and the
// fixed spheres' braking spheroids, then the admissible control nearest the desired one.
#include "findpath/core/braking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "findpath/core/controller.hpp"
#include "findpath/core/limits.hpp"
#include "findpath/core/model.hpp"
#include "findpath/core/spatial.hpp"

namespace findpath {

namespace {

// Objects worth a thread of their own (each a few Newton solves per neighbour).
constexpr long long kBrakingGrain = 250;
// Objects of a refresh of the lists worth a thread: the grain of the controller's rows and of
// Data's refresh, so that the lists keep the parts they were built in.
constexpr long long kListGrain = 1000;

// psi(h) and psi'(h) of the local barrier in h, of range rho.
inline void brakingBarrier(double h, double rho, double& psi, double& slope) {
  if (!(h < rho)) {
    psi = slope = 0.0;
    return;
  }
  const double t = 1.0 - h / rho;
  psi = t * t * t / h;
  slope = -t * t * (1.0 + 2.0 * h / rho) / (h * h);
}

// One object's barriers: their sum in L, their gradients in x_i and r_i, the least h.
struct BarrierSums {
  double value = 0.0;
  Eigen::Vector3d byX = Eigen::Vector3d::Zero(), byR = Eigen::Vector3d::Zero();
  double low = std::numeric_limits<double>::infinity();
  long long terms = 0;
  // sum of (1 - h_c / (kSteerReach R))^2 d / |d| over i's neighbours whose clearance along the
  // line of centres, h_c, is within kSteerReach of their avoided radius R: what the roundabout
  // turns about.
  Eigen::Vector3d steer = Eigen::Vector3d::Zero();
};

// Adds the pair (i, other) with separation inputs d = x_i - x_other and the other's w: the terms
// weight * psi(h) of L that are i's own (ownWeight, radius ownR) and the derivative in i's state
// of both (ownWeight at ownR, otherWeight at otherR: the other's term about i).
void addPair(const Eigen::Vector3d& d, const Eigen::Vector3d& wi, const Eigen::Vector3d& wo,
             const Eigen::Vector3d& ri, double bi, double ownWeight, double ownR,
             double otherWeight, double otherR, double rho, BarrierSums& sums) {
  double nearR = -1.0;  // the larger avoided radius of the pair's terms: its smaller h
  if (ownWeight > 0.0) nearR = ownR;
  if (otherWeight > 0.0) nearR = std::max(nearR, otherR);
  const CentreLines lines = separationAlongCentres(d, wi, wo);
  const double along = lines.objects;
  // The roundabout's steering, from the line of centres (smooth, and no solve): within one
  // avoided radius of the pair's braking paths.
  const double steerReach = kSteerReach * ownR;
  if (ownWeight > 0.0 && along - ownR < steerReach && along > ownR) {
    const double near = 1.0 - (along - ownR) / steerReach;
    sums.steer += (near * near / d.norm()) * d;
  }
  // f along either line of centres is at most the separation: a pair surely at h >= rho costs no
  // solve.
  if (!(std::max(along, lines.spheroids) - nearR < rho)) return;
  ++sums.terms;
  const Separation sep = separation(d, wi, wo);
  const Eigen::Vector3d byRi = byVelocity(ri, bi, sep.byWi);
  auto term = [&](double weight, double radius, bool own) {
    if (!(weight > 0.0)) return;
    const double h = sep.value - radius;
    sums.low = std::min(sums.low, h);
    if (!(h > 0.0)) {
      if (own) sums.value = std::numeric_limits<double>::infinity();
      return;
    }
    double psi = 0.0, slope = 0.0;
    // The global L's barrier reaches one avoided radius past the braking paths.
    brakingBarrier(h, std::isfinite(rho) ? rho : radius, psi, slope);
    if (own) sums.value += weight * psi;
    sums.byX += (weight * slope) * sep.m;
    sums.byR += (weight * slope) * byRi;
  };
  term(ownWeight, ownR, true);
  term(otherWeight, otherR, false);
}

}  // namespace

Evaluation Controller::braking(const Points& x, const Points& r, Points& u) {
  const Model& m = model_;
  const int n = m.objectCount();
  const double rho = m.local() ? m.interactionRange() : std::numeric_limits<double>::infinity();
  if (m.local()) lists_->update(x, m.objectRadius(), pool_, partsFor(pool_, n, kListGrain));
  const bool turned = m.gyroscopic() > 0.0;
  if (turned) gyroscopicSteering(m, *lists_, pool_, x, r, gyro_);
  u.resize(n, 3);
  brakingVectors_.resize(n, 3);
  for (int i = 0; i < n; ++i) {
    brakingVectors_.row(i) = brakingVector(r.row(i).transpose(), m.brakingRate()(i)).transpose();
  }
  const Partition parts = Partition::uniform(n, partsFor(pool_, n, kBrakingGrain));
  limitParts_.assign(parts.parts(), LimitPart{});
  parallelFor(pool_, parts, [&](int begin, int end, int part) {
    LimitPart& acc = limitParts_[part];
    for (int i = begin; i < end; ++i) {
      const Eigen::Vector3d xi = x.row(i).transpose(), ri = r.row(i).transpose();
      const Eigen::Vector3d wi = brakingVectors_.row(i).transpose();
      const double bi = m.brakingRate()(i);
      BarrierSums bs;
      auto moving = [&](int j) {
        const double bij = m.beta(i, j), bji = m.beta(j, i);
        if (!(bij > 0.0) && !(bji > 0.0)) return;
        addPair(xi - x.row(j).transpose(), wi, brakingVectors_.row(j).transpose(), ri, bi, bij,
                m.movingAvoidRadius(i, j), bji, m.movingAvoidRadius(j, i), rho, bs);
      };
      auto fixed = [&](int k) {
        const double a = m.alpha(i, k);
        if (!(a > 0.0)) return;
        addPair(xi - m.fixedCenter().row(k).transpose(), wi, Eigen::Vector3d::Zero(), ri, bi, a,
                m.fixedAvoidRadius(i, k), 0.0, 0.0, rho, bs);
      };
      if (m.local()) {
        int len = 0;
        const int* list = lists_->row(lists_->rank()[i], len);
        for (int e = 0; e < len; ++e) moving(lists_->order()[list[e]]);
        int count = 0;
        const int* cand = m.fixedGrid().candidates(xi, count);
        for (int c = 0; c < count; ++c) fixed(cand[c]);
      } else {
        for (int j = 0; j < n; ++j) {
          if (j != i) moving(j);
        }
        for (int k = 0; k < m.fixedCount(); ++k) fixed(k);
      }
      acc.terms += bs.terms;
      acc.low = std::min(acc.low, bs.low);
      // The attraction A_i (G_i where a_i is unbounded) and its gradient w_i e_i.
      const Eigen::Vector3d e = xi - m.targetCenter().row(i).transpose();
      const double e2 = e.squaredNorm(), knee = m.attractionKnee()(i);
      const double weight = std::isfinite(knee) ? 1.0 / std::sqrt(1.0 + e2 / (knee * knee)) : 1.0;
      // The speed barrier K_i and its slope c_i.
      const double s = ri.squaredNorm();
      const double top = m.maxSpeed()(i), eta = m.speedBarrier()(i);
      if (eta > 0.0) acc.speedRoom = std::min(acc.speedRoom, (top * top - s) / (top * top));
      const double c = speedSlope(s, top, eta);
      acc.value += attractionTerm(e2, knee) + kineticTerm(s, top, eta) + bs.value;
      const Eigen::Vector3d q = weight * e + bs.byX;  // dL/dx_i
      const Eigen::Vector3d p = c * ri + bs.byR;      // dL/dr_i
      const double drift = q.dot(ri);                 // the share without u
      const Eigen::Vector3d k = m.convergence().row(i).transpose();
      const double damping = c * weight * (ri.array().square() * k.array()).sum();  // D_i
      const double a = m.maxAcceleration()(i);
      const double most = std::isfinite(a) ? a * p.norm() - drift : damping;  // M_i
      const double required = kTheta * std::max(0.0, std::min(damping, most));
      // The desired control: under a top speed and an acceleration limit, toward the target at
      // the cruising speed, slowing to arrive, with the barriers' push; else the gradient's.
      Eigen::Vector3d wanted;
      if (std::isfinite(a) && std::isfinite(top)) {
        const double dist = std::sqrt(e2);
        // The cruising speed, the speed that stops at the target braking at kArrivalShare a_i,
        // and near the target a speed in proportion to the distance (critically damped with the
        // tracking's time constant: the square root's slope is unbounded at the target).
        const double track = kTrackTime * top / a;
        const double speed = std::min(
            {kCruise * top, std::sqrt(2.0 * kArrivalShare * a * dist), dist / (4.0 * track)});
        const Eigen::Vector3d preferred =
            dist > 0.0 ? (-(speed / dist) * e).eval() : Eigen::Vector3d::Zero();
        // Turned about the vertical by the neighbours within the range (smooth and bounded): a
        // pair turns about itself one way, a roundabout instead of a jam head-on. Plus the
        // barriers' push away from the neighbours.
        // The roundabout fades at the target, as gyroscopic steering does.
        const double rp = 2.0 * m.targetRadius()(i);
        const double fade = e2 / (e2 + rp * rp);
        Eigen::Vector3d desired = preferred + (kRoundabout * fade * kCruise * top) *
                                                  bs.steer.cross(Eigen::Vector3d::UnitZ());
        const double most = kCruise * top;
        if (desired.squaredNorm() > most * most) desired *= most / desired.norm();
        wanted = (desired - ri) / track - bs.byX / c;
      } else {
        wanted = -q / c - weight * k.cwiseProduct(ri);
      }
      if (turned) wanted += gyro_.row(i).transpose();
      const Admissible ad = nearestAdmissible(wanted, p, -drift - required, a);
      u.row(i) = ad.u.transpose();
      acc.dissipation += -(drift + p.dot(ad.u));
      acc.projected += ad.projected;
      if (ad.saturated) {
        if (acc.saturated < static_cast<int>(Evaluation::kSaturatedNamed))
          acc.first[acc.saturated] = i;
        ++acc.saturated;
        acc.rise += std::max(0.0, drift + p.dot(ad.u));
      }
    }
  });
  Evaluation e;
  double total = 0.0, room = 1.0, low = std::numeric_limits<double>::infinity();
  for (const LimitPart& acc : limitParts_) {
    total += acc.value;
    room = std::min(room, acc.speedRoom);
    low = std::min(low, acc.low);
    e.pairTerms += acc.terms;
    e.dissipation += acc.dissipation;
    e.projected += acc.projected;
    constexpr int named = static_cast<int>(Evaluation::kSaturatedNamed);
    for (int k = 0; k < std::min(acc.saturated, named) && e.saturated + k < named; ++k)
      e.saturatedObjects[e.saturated + k] = acc.first[k];
    e.saturated += acc.saturated;
    e.saturationRise += acc.rise;
  }
  e.liapunov = total;
  // D(L): every braking clearance positive, every object below its top speed.
  e.inDomain = low > 0.0 && room > 0.0;
  return e;
}

BrakingViolation findBrakingViolation(const Model& m, const Points& x, const Points& r) {
  const int n = m.objectCount();
  if (!m.braking() || !x.allFinite() || !r.allFinite()) return {};
  Points w(n, 3);
  Eigen::VectorXd stop(n);
  double reach = 0.0;
  for (int i = 0; i < n; ++i) {
    w.row(i) = brakingVector(r.row(i).transpose(), m.brakingRate()(i)).transpose();
    stop(i) = w.row(i).norm();
    reach = std::max(reach, supportBound(stop(i)));
  }
  // Pairs whose spheroids may meet: centres within both radii and both reaches.
  CellGrid grid;
  grid.build(x, 2.0 * m.objectRadius().maxCoeff() + 2.0 * reach);
  std::vector<std::pair<int, int>> runs;
  auto clearance = [&](const Eigen::Vector3d& d, const Eigen::Vector3d& wi,
                       const Eigen::Vector3d& wo,
                       double radius) { return separation(d, wi, wo).value - radius; };
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d xi = x.row(i).transpose(), wi = w.row(i).transpose();
    auto fixed = [&](int k) -> BrakingViolation {
      if (!(m.alpha(i, k) > 0.0)) return {};
      const double radius = m.fixedAvoidRadius(i, k);
      const Eigen::Vector3d d = xi - m.fixedCenter().row(k).transpose();
      const double h = clearance(d, wi, Eigen::Vector3d::Zero(), radius);
      if (h > 0.0) return {};
      return {i, k, false, h, d.norm() - radius, stop(i), 0.0};
    };
    if (m.local()) {
      int count = 0;
      const int* cand = m.fixedGrid().candidates(xi, count);
      for (int c = 0; c < count; ++c) {
        if (const BrakingViolation v = fixed(cand[c]); v.object >= 0) return v;
      }
    } else {
      for (int k = 0; k < m.fixedCount(); ++k) {
        if (const BrakingViolation v = fixed(k); v.object >= 0) return v;
      }
    }
    BrakingViolation first;
    grid.neighbourRuns(i, runs);
    for (const auto& [b, e] : runs) {
      for (int s = b; s < e; ++s) {
        const int j = grid.order()[s];
        if (j == i || (first.object >= 0 && j > first.other) || !(m.beta(i, j) > 0.0)) continue;
        const double radius = m.movingAvoidRadius(i, j);
        const Eigen::Vector3d d = xi - x.row(j).transpose();
        const double h = clearance(d, wi, w.row(j).transpose(), radius);
        if (h <= 0.0) first = {i, j, true, h, d.norm() - radius, stop(i), stop(j)};
      }
    }
    if (first.object >= 0) return first;
  }
  return {};
}

}  // namespace findpath

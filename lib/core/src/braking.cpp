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

// The pair of objects (or object and fixed sphere) first and second, d = x_first - x_second,
// solved for both: whether either side's terms may be > 0, and then the separation. Each side's
// reach is the largest of its steering's (kSteerReach past its avoided radius R, where its weight
// is > 0) and its barrier's (rho past the larger R of the pair): f along the line of centres
// (and first |d| less both spheroids' reach, a lower bound of it) at or past every reach costs
// nothing more.
PairSolve solvePair(const Eigen::Vector3d& d, const Eigen::Vector3d& wf, double reachF,
                    const Eigen::Vector3d& ws, double reachS, double nearR, double steerTo,
                    double rho) {
  PairSolve out;
  out.dist = d.norm();
  const double beyond = std::max(steerTo, nearR + rho);
  if (!(out.dist - reachF - reachS < beyond)) {
    out.along = out.dist - reachF - reachS;
    return out;
  }
  const CentreLines lines = separationAlongCentres(d, wf, ws);
  out.along = lines.objects;
  // f along either line of centres is at most the separation: a pair surely at h >= rho costs no
  // solve.
  if (!(std::max(lines.objects, lines.spheroids) - nearR < rho)) return out;
  out.solved = true;
  out.sep = separation(d, wf, ws);
  return out;
}

// Adds to i's sums the pair solved as `p` (from i's side where `first`, else from the other's):
// the terms weight * psi(h) of L that are i's own (ownWeight, radius ownR) and the derivative in
// i's state of both (ownWeight at ownR, otherWeight at otherR: the other's term about i), and the
// roundabout's steering.
void applyPair(const PairSolve& p, bool first, const Eigen::Vector3d& d, const Eigen::Vector3d& ri,
               double bi, double ownWeight, double ownR, double otherWeight, double rho,
               double otherR, BarrierSums& sums) {
  // The roundabout's steering, from the line of centres (smooth, and no solve): within one
  // avoided radius of the pair's braking paths.
  const double steerReach = kSteerReach * ownR;
  if (ownWeight > 0.0 && p.along - ownR < steerReach && p.along > ownR) {
    const double near = 1.0 - (p.along - ownR) / steerReach;
    sums.steer += (near * near / p.dist) * d;
  }
  if (!p.solved) return;
  ++sums.terms;
  const Eigen::Vector3d m = first ? p.sep.m : (-p.sep.m).eval();
  const Eigen::Vector3d byRi = byVelocity(ri, bi, first ? p.sep.byWi : p.sep.byWj);
  auto term = [&](double weight, double radius, bool own) {
    if (!(weight > 0.0)) return;
    const double h = p.sep.value - radius;
    sums.low = std::min(sums.low, h);
    if (!(h > 0.0)) {
      if (own) sums.value = std::numeric_limits<double>::infinity();
      return;
    }
    double psi = 0.0, slope = 0.0;
    // The global L's barrier reaches one avoided radius past the braking paths.
    brakingBarrier(h, std::isfinite(rho) ? rho : radius, psi, slope);
    if (own) sums.value += weight * psi;
    sums.byX += (weight * slope) * m;
    sums.byR += (weight * slope) * byRi;
  };
  term(ownWeight, ownR, true);
  term(otherWeight, otherR, false);
}

// The larger avoided radius of a pair's terms (its smaller h), and how far its steering looks
// (the larger of both sides'), from both sides' weights and radii.
struct PairReach {
  double nearR = -1.0, steerTo = -std::numeric_limits<double>::infinity();
};
inline PairReach pairReach(double wIJ, double rIJ, double wJI, double rJI) {
  PairReach out;
  if (wIJ > 0.0) out.nearR = rIJ, out.steerTo = (1.0 + kSteerReach) * rIJ;
  if (wJI > 0.0) {
    out.nearR = std::max(out.nearR, rJI);
    out.steerTo = std::max(out.steerTo, (1.0 + kSteerReach) * rJI);
  }
  return out;
}

}  // namespace

Evaluation Controller::braking(const Points& x, const Points& r, Points& u) {
  const Model& m = model_;
  const int n = m.objectCount();
  const double rho = m.local() ? m.interactionRange() : std::numeric_limits<double>::infinity();
  if (m.local()) lists_->update(x, m.objectRadius(), pool_, partsFor(pool_, n, kListGrain));
  const bool turned = m.gyroscopic() > 0.0;
  if (turned) gyroscopicSteering(m, *lists_, pool_, x, r, gyro_);
  if (!braking_) braking_ = std::make_unique<BrakingWork>();
  BrakingWork& bw = *braking_;
  u.resize(n, 3);
  bw.w.resize(n, 3);
  bw.reach.resize(n);
  for (Eigen::VectorXd* v : {&bw.value, &bw.dissipation, &bw.rise, &bw.low, &bw.speedRoom})
    v->resize(n);
  bw.terms.resize(n);
  bw.projected.resize(n);
  bw.saturated.resize(n);
  for (int i = 0; i < n; ++i) {
    bw.w.row(i) = brakingVector(r.row(i).transpose(), m.brakingRate()(i)).transpose();
    bw.reach(i) = supportBound(bw.w.row(i).norm());
  }
  // The local L: each pair of neighbours solved once, from its first object's row (the lower
  // index), in parts of equal work by the lists; then each object's sums from its row, the
  // other side of a pair read from the first's entry (rows are ascending: found by bisection).
  const Partition* parts = nullptr;
  Partition partition;
  if (m.local()) {
    // Parts of the sorted positions of about equal work (entries, plus kRowCost a row).
    partition = lists_->balanced(partsFor(pool_, n, kBrakingGrain));
    parts = &partition;
    const std::vector<int>& order = lists_->order();
    bw.slot.assign(static_cast<size_t>(lists_->entries()), -1);
    bw.solves.resize(parts->parts());
    parallelFor(pool_, *parts, [&](int begin, int end, int part) {
      std::vector<PairSolve>& out = bw.solves[part];
      out.clear();
      for (int s = begin; s < end; ++s) {
        const int i = order[s];
        int len = 0;
        const int* list = lists_->row(s, len);
        const long long at = lists_->rowStart(s);
        const Eigen::Vector3d xi = x.row(i).transpose(), wi = bw.w.row(i).transpose();
        for (int e = 0; e < len; ++e) {
          const int j = order[list[e]];
          if (j < i) continue;
          const double bij = m.beta(i, j), bji = m.beta(j, i);
          if (!(bij > 0.0) && !(bji > 0.0)) continue;
          const PairReach pr =
              pairReach(bij, m.movingAvoidRadius(i, j), bji, m.movingAvoidRadius(j, i));
          const PairSolve p = solvePair(xi - x.row(j).transpose(), wi, bw.reach(i),
                                        bw.w.row(j).transpose(), bw.reach(j), pr.nearR,
                                        pr.steerTo, rho);
          if (!p.solved && !(p.along < pr.steerTo)) continue;
          bw.slot[at + e] = (static_cast<long long>(part) << 32) | out.size();
          out.push_back(p);
        }
      }
    });
  } else {
    partition = Partition::uniform(n, partsFor(pool_, n, kBrakingGrain));
    parts = &partition;
  }
  auto one = [&](int i) {
    const Eigen::Vector3d xi = x.row(i).transpose(), ri = r.row(i).transpose();
    const Eigen::Vector3d wi = bw.w.row(i).transpose();
    const double bi = m.brakingRate()(i);
    BarrierSums bs;
    auto fixed = [&](int k) {
      const double a = m.alpha(i, k);
      if (!(a > 0.0)) return;
      const double radius = m.fixedAvoidRadius(i, k);
      const Eigen::Vector3d d = xi - m.fixedCenter().row(k).transpose();
      const PairReach pr = pairReach(a, radius, 0.0, 0.0);
      const PairSolve p = solvePair(d, wi, bw.reach(i), Eigen::Vector3d::Zero(), 0.0, pr.nearR,
                                    pr.steerTo, rho);
      applyPair(p, true, d, ri, bi, a, radius, 0.0, rho, 0.0, bs);
    };
    if (m.local()) {
      const std::vector<int>& order = lists_->order();
      const int s = lists_->rank()[i];
      int len = 0;
      const int* list = lists_->row(s, len);
      const long long at = lists_->rowStart(s);
      for (int e = 0; e < len; ++e) {
        const int j = order[list[e]];
        long long slot = -1;
        if (j > i) {
          slot = bw.slot[at + e];
        } else {
          int otherLen = 0;
          const int* other = lists_->row(list[e], otherLen);
          const int* found = std::lower_bound(other, other + otherLen, s);
          if (found != other + otherLen && *found == s)
            slot = bw.slot[lists_->rowStart(list[e]) + (found - other)];
          // (A row without i's entry: the lists' reach rounded the other way there; the pair
          // is then at the edge of every reach and adds nothing.)
        }
        if (slot < 0) continue;
        const PairSolve& p = bw.solves[slot >> 32][slot & 0xffffffffLL];
        const Eigen::Vector3d d = xi - x.row(j).transpose();
        applyPair(p, j > i, d, ri, bi, m.beta(i, j), m.movingAvoidRadius(i, j), m.beta(j, i),
                  rho, m.movingAvoidRadius(j, i), bs);
      }
      int count = 0;
      const int* cand = m.fixedGrid().candidates(xi, count);
      for (int c = 0; c < count; ++c) fixed(cand[c]);
    } else {
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const double bij = m.beta(i, j), bji = m.beta(j, i);
        if (!(bij > 0.0) && !(bji > 0.0)) continue;
        const double rij = m.movingAvoidRadius(i, j), rji = m.movingAvoidRadius(j, i);
        const PairReach pr = pairReach(bij, rij, bji, rji);
        const Eigen::Vector3d d = xi - x.row(j).transpose();
        const PairSolve p = solvePair(d, wi, bw.reach(i), bw.w.row(j).transpose(), bw.reach(j),
                                      pr.nearR, pr.steerTo, rho);
        applyPair(p, true, d, ri, bi, bij, rij, bji, rho, rji, bs);
      }
      for (int k = 0; k < m.fixedCount(); ++k) fixed(k);
    }
    bw.terms[i] = bs.terms;
    bw.low(i) = bs.low;
    // The attraction A_i (G_i where a_i is unbounded) and its gradient w_i e_i.
    const Eigen::Vector3d e = xi - m.targetCenter().row(i).transpose();
    const double e2 = e.squaredNorm(), knee = m.attractionKnee()(i);
    const double weight = std::isfinite(knee) ? 1.0 / std::sqrt(1.0 + e2 / (knee * knee)) : 1.0;
    // The speed barrier K_i and its slope c_i.
    const double s = ri.squaredNorm();
    const double top = m.maxSpeed()(i), eta = m.speedBarrier()(i);
    bw.speedRoom(i) = eta > 0.0 ? (top * top - s) / (top * top) : 1.0;
    const double c = speedSlope(s, top, eta);
    bw.value(i) = attractionTerm(e2, knee) + kineticTerm(s, top, eta) + bs.value;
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
      const double cap = kCruise * top;
      if (desired.squaredNorm() > cap * cap) desired *= cap / desired.norm();
      wanted = (desired - ri) / track - bs.byX / c;
    } else {
      wanted = -q / c - weight * k.cwiseProduct(ri);
    }
    if (turned) wanted += gyro_.row(i).transpose();
    const Admissible ad = nearestAdmissible(wanted, p, -drift - required, a);
    u.row(i) = ad.u.transpose();
    bw.dissipation(i) = -(drift + p.dot(ad.u));
    bw.projected[i] = ad.projected;
    bw.saturated[i] = ad.saturated;
    bw.rise(i) = ad.saturated ? std::max(0.0, drift + p.dot(ad.u)) : 0.0;
  };
  if (m.local()) {
    const std::vector<int>& order = lists_->order();
    parallelFor(pool_, *parts, [&](int begin, int end, int) {
      for (int s = begin; s < end; ++s) one(order[s]);
    });
  } else {
    parallelFor(pool_, *parts, [&](int begin, int end, int) {
      for (int i = begin; i < end; ++i) one(i);
    });
  }
  // The sums in the objects' order: the same bits for any pool and any partition.
  Evaluation e;
  double total = 0.0, room = 1.0, low = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    total += bw.value(i);
    room = std::min(room, bw.speedRoom(i));
    low = std::min(low, bw.low(i));
    e.pairTerms += bw.terms[i];
    e.dissipation += bw.dissipation(i);
    e.projected += bw.projected[i];
    if (bw.saturated[i]) {
      if (e.saturated < static_cast<int>(Evaluation::kSaturatedNamed))
        e.saturatedObjects[e.saturated] = i;
      ++e.saturated;
      e.saturationRise += bw.rise(i);
    }
  }
  e.liapunov = total;
  // D(L): every braking clearance positive, every object below its top speed.
  e.inDomain = low > 0.0 && room > 0.0;
  e.leastClearance = low;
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

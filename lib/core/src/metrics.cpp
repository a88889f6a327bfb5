#include "findpath/core/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "findpath/core/liapunov.hpp"

namespace findpath {

namespace {

// L is a sum of terms of either sign's rounding; rises below this fraction of L(0) are rounding.
constexpr double kRoundingRise = 1e-12;

void consider(Clearance& best, double value, const std::string& a, const std::string& b, double t) {
  if (value < best.value) best = {value, a, b, t};
}

}  // namespace

Report analyse(const Model& m, const Trajectory& tr) {
  const int n = m.objectCount();
  const int samples = tr.samples();
  Report rep;
  constexpr double inf = std::numeric_limits<double>::infinity();
  rep.pointClearance.value = inf;
  rep.solidClearance.value = inf;
  rep.objects.resize(n);
  for (int i = 0; i < n; ++i) rep.objects[i].name = m.objectName(i);

  rep.solidClearanceSamples.assign(samples, inf);
  for (int s = 0; s < samples; ++s) {
    const Trajectory::View x = tr.position(s);
    const double t = tr.time[s];
    double here = inf;  // this sample's smallest solid clearance
    for (int i = 0; i < n; ++i) {
      const double toTarget = (x.row(i) - m.targetCenter().row(i)).norm();
      if (!rep.objects[i].timeToTarget && toTarget <= m.targetRadius()(i)) {
        rep.objects[i].timeToTarget = t;
      }
      const double ri = m.objectRadius()(i);
      for (int j = i + 1; j < n; ++j) {
        const double d = (x.row(i) - x.row(j)).norm();
        const double rj = m.objectRadius()(j);
        // The point sense is asymmetric: the larger sphere's surface is nearer the other centre.
        if (rj >= ri) {
          consider(rep.pointClearance, d - rj, m.objectName(i), m.objectName(j), t);
        } else {
          consider(rep.pointClearance, d - ri, m.objectName(j), m.objectName(i), t);
        }
        consider(rep.solidClearance, d - ri - rj, m.objectName(i), m.objectName(j), t);
        here = std::min(here, d - ri - rj);
      }
      for (int k = 0; k < m.fixedCount(); ++k) {
        if (k == i) continue;
        const double d = (x.row(i) - m.fixedCenter().row(k)).norm() - m.fixedRadius()(k);
        consider(rep.pointClearance, d, m.objectName(i), m.fixedName(k), t);
        consider(rep.solidClearance, d - ri, m.objectName(i), m.fixedName(k), t);
        here = std::min(here, d - ri);
      }
    }
    rep.solidClearanceSamples[s] = here;
  }

  for (int s = 0; s < samples; ++s) {
    const Trajectory::View u = tr.control(s);
    for (int i = 0; i < n; ++i) {
      rep.objects[i].maxControl = std::max(rep.objects[i].maxControl, u.row(i).norm());
      if (s > 0)
        rep.objects[i].pathLength += (tr.position(s).row(i) - tr.position(s - 1).row(i)).norm();
    }
  }
  for (int i = 0; i < n && samples > 0; ++i) {
    ObjectResult& o = rep.objects[i];
    o.finalPosition = tr.position(tr.samples() - 1).row(i).transpose();
    o.finalDistanceToTarget = (o.finalPosition - m.targetCenter().row(i).transpose()).norm();
  }

  std::vector<double>& L = rep.liapunovSamples;
  L.resize(samples);
  for (int s = 0; s < samples; ++s) L[s] = liapunov(m, tr.position(s), tr.velocity(s));
  if (samples == 0) return rep;
  LiapunovSummary& ls = rep.liapunov;
  ls.initial = L.front();
  ls.final = L.back();
  for (int s = 1; s < samples; ++s) ls.maxIncrease = std::max(ls.maxIncrease, L[s] - L[s - 1]);
  ls.monotone = ls.maxIncrease <= kRoundingRise * std::abs(ls.initial);

  // dL/dt along the samples against the certificate -sum r^T K r at the same instant.
  double worst = 0.0, scale = 0.0;
  for (int s = 1; s + 1 < samples; ++s) {
    const double dldt = (L[s + 1] - L[s - 1]) / (tr.time[s + 1] - tr.time[s - 1]);
    const double dissipation = (tr.velocity(s).array().square() * m.convergence().array()).sum();
    worst = std::max(worst, std::abs(dldt + dissipation));
    scale = std::max(scale, dissipation);
  }
  ls.certificateResidual = scale > 0.0 ? worst / scale : 0.0;
  return rep;
}

}  // namespace findpath

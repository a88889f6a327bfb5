#include "verdict.hpp"

#include <algorithm>
#include <cmath>

#include "findpath/core/format.hpp"

namespace findpath {

namespace {

// Objects named one by one in a verdict; the rest are counted.
constexpr int kNamed = 3;

std::string closest(const Clearance& c, const char* apart, double reach) {
  if (!c.known()) {
    return reach > 0.0 ? "closest: no pair came within " + formatNumber(reach) +
                             " (the reach of the search)"
                       : "closest: no pairs";
  }
  return std::string("closest: ") + c.a + "\u2013" + c.b + ", " + formatNumber(c.value, 3) + " " +
         apart + " at t = " + formatNumber(c.t) + " s";
}

std::string stallLine(const ObjectResult& o) {
  return o.name + " at rest " + formatNumber(o.stalled->distanceToTarget, 3) +
         " from its target since t = " + formatNumber(o.stalled->since) + " s (" +
         (o.stalled->saddle ? "a saddle of L" : "a local minimum of L") + ")";
}

}  // namespace

int worseExit(int a, int b) {
  auto rank = [](int c) {
    return c == kExitBadInput ? 4 : c == kExitFailed ? 3 : c == kExitNotArrived ? 2 : c ? 1 : 0;
  };
  return rank(a) >= rank(b) ? a : b;
}

std::string arrivalLine(const Model& m, const Report& rep, double end) {
  std::vector<const ObjectResult*> stalled, moving;
  for (const ObjectResult& o : rep.objects) {
    if (o.arrived) continue;
    (o.stalled ? stalled : moving).push_back(&o);
  }
  auto byDistance = [](const ObjectResult* a, const ObjectResult* b) {
    return a->finalDistanceToTarget > b->finalDistanceToTarget;
  };
  std::sort(stalled.begin(), stalled.end(), byDistance);
  std::sort(moving.begin(), moving.end(), byDistance);
  const int n = m.objectCount();
  std::string line;
  if (!stalled.empty()) {
    line = "STALLED: ";
    if (stalled.size() > 1) {
      line += std::to_string(stalled.size()) + " of " + std::to_string(n) +
              " objects at rest outside their targets, ";
    }
    for (size_t k = 0; k < stalled.size() && k < kNamed; ++k)
      line += (k ? "; " : "") + stallLine(*stalled[k]);
    if (stalled.size() > kNamed) line += "; ...";
  }
  if (!moving.empty()) {
    line += std::string(line.empty() ? "" : "; ") + "not arrived in " + formatNumber(end) + " s: ";
    if (moving.size() > 1)
      line += std::to_string(moving.size()) + " of " + std::to_string(n) + " still moving, ";
    for (size_t k = 0; k < moving.size() && k < kNamed; ++k) {
      line += (k ? ", " : "") + moving[k]->name + " (" +
              (moving.size() > 1 ? "" : "still moving, ") +
              formatNumber(moving[k]->finalDistanceToTarget, 3) + " from its target)";
    }
    if (moving.size() > kNamed) line += ", ...";
  }
  return line;
}

std::string vehicleLine(const Model& m, const Report& rep, std::optional<double> failedAt) {
  const ObjectResult* fastest = nullptr;
  const ObjectResult* hardest = nullptr;
  // The path ratio of the objects that arrived: one still on its way has covered less than the
  // straight line, and its ratio below 1 says nothing of the path it takes. One that started at
  // its target centre has no ratio (the straight line is 0 long).
  double ratio = 0.0;
  size_t arrived = 0, counted = 0;
  for (const ObjectResult& o : rep.objects) {
    if (!fastest || o.maxSpeed > fastest->maxSpeed) fastest = &o;
    if (!hardest || o.maxControl > hardest->maxControl) hardest = &o;
    if (!o.arrived) continue;
    ++arrived;
    if (o.pathRatio) ratio += *o.pathRatio, ++counted;
  }
  std::string paths;
  if (counted == 0) {
    paths = std::string("no path to compare with the straight line (") +
            (arrived == 0 ? "no object arrived"
                          : "every object that arrived started at its target centre") +
            ")";
  } else {
    paths = "paths " + formatNumber(ratio / static_cast<double>(counted), 3) +
            " times the straight line on average";
    if (counted < rep.objects.size()) {
      const size_t home = arrived - counted;
      paths += " (of the " + std::to_string(arrived) + " that arrived" +
               (home == 0 ? std::string()
                          : ", leaving out " + std::to_string(home) +
                                (home == 1 ? " that started at its target centre"
                                           : " that started at their target centres")) +
               ")";
    }
  }
  std::string line = "vehicles: top speed " + formatNumber(fastest->maxSpeed, 4) + " (" +
                     fastest->name + "), largest |u| " + formatNumber(hardest->maxControl, 4) +
                     " (" + hardest->name + "), " + paths;
  if (rep.makespan) {
    line += "; makespan " + formatNumber(*rep.makespan) + " s, flowtime " +
            formatNumber(*rep.flowtime, 6) + " s";
  }
  if (!m.limited()) return line;
  const LimitsSummary& ls = rep.limits;
  auto limitText = [](const Eigen::VectorXd& v, const char* name) {
    if (!std::isfinite(v.maxCoeff()) && !std::isfinite(v.minCoeff())) return std::string();
    return std::string(name) + " " +
           (v.minCoeff() == v.maxCoeff() ? formatNumber(v(0)) : std::string("per object"));
  };
  const std::string speed = limitText(m.maxSpeed(), "max_speed");
  const std::string push = limitText(m.maxAcceleration(), "max_acceleration");
  line += "\n  limits: " + speed + (speed.empty() || push.empty() ? "" : ", ") + push + ": " +
          (!ls.held   ? std::string("BROKEN")
           : failedAt ? "held up to t = " + formatNumber(*failedAt) +
                            " s, where the run failed (the state it failed in is no sample)"
                      : std::string("held"));
  if (ls.acceleration.limit > 0.0) {
    line +=
        "; the acceleration limit acted in " + countOf(ls.projected, "object-step", "object-steps");
  }
  if (ls.saturatedSteps > 0) {
    line += "; saturated (no control within the limit kept the object's share of dL/dt) in " +
            countOf(ls.saturatedSteps, "step", "steps") + ", " +
            countOf(ls.saturatedObjectCount, "object", "objects") +
            ", t = " + formatNumber(ls.firstSaturated) + " to " + formatNumber(ls.lastSaturated) +
            " s: L " +
            (ls.roseWhileSaturated ? "ROSE by up to " + formatNumber(ls.maxRiseWhileSaturated, 3)
                                   : std::string("did not rise"));
  }
  return line;
}

Verdict verdictOf(const Model& m, const RunResult& run) {
  const Report& rep = run.report;
  const double end = run.end;
  const bool judged = run.engine == EngineKind::Bullet;
  Verdict v;
  std::string contact;
  if (judged && !run.validation->collisionFree()) {
    const std::vector<ContactEvent>& all = run.validation->contacts;
    const ContactEvent& c = all.front();
    contact = "CONTACT: " + c.a + " touches " + c.b + " from t = " + formatNumber(c.tStart) +
              " to " + formatNumber(c.tEnd) + " s, up to " + formatNumber(c.maxDepth, 3) + " deep";
    if (all.size() > 1) {
      contact += " (and " + std::to_string(all.size() - 1) + " more contact" +
                 (all.size() > 2 ? "s" : "") + ")";
    }
  } else if (!judged && rep.overlap()) {
    const Clearance& c = rep.solidClearance;
    contact = "OVERLAP: " + c.a + " and " + c.b + " overlap by " + formatNumber(-c.value, 3) +
              " at t = " + formatNumber(c.t) + " s (surface to surface)";
  }
  const std::string arrival = arrivalLine(m, rep, end);
  if (!run.failure.empty()) {
    v.line = "RUN FAILED: " + run.failure;
    if (!contact.empty()) v.line += "; " + contact;
    v.code = kExitFailed;
    v.outcome = "failed";
    v.tone = Tone::Bad;
  } else if (!contact.empty()) {
    v.line = contact;
    if (!arrival.empty()) v.line += "; " + arrival;
    v.code = kExitFailed;
    v.outcome = "contact";
    v.tone = Tone::Bad;
  } else {
    const std::string none = judged ? "collision-free: no contact in " + formatNumber(end) + " s"
                                    : "no overlap in " + formatNumber(end) + " s";
    if (arrival.empty()) {
      double last = 0.0;
      for (const ObjectResult& o : rep.objects) last = std::max(last, o.timeToTarget.value_or(0));
      const int n = m.objectCount();
      v.line = none + ", and " +
               (n == 1   ? std::string("the object arrived (at t = ")
                : n == 2 ? std::string("both objects arrived (the last at t = ")
                         : "all " + std::to_string(n) + " objects arrived (the last at t = ") +
               formatNumber(last) + " s)";
    } else {
      v.line = arrival + "; " + none;
      v.code = kExitNotArrived;
      v.outcome = "not_arrived";
      v.tone = Tone::Bad;
    }
    v.line += "; " + closest(judged ? run.validation->bulletMinClearance : rep.solidClearance,
                             judged ? "apart" : "apart, surface to surface,", rep.clearanceReach);
  }
  if (m.limited()) {
    const LimitsSummary& ls = rep.limits;
    if (!ls.held) {
      // Never by construction: a discrete step that carried an object past it.
      const bool speed = !(ls.speed.object.empty()) && !(ls.speed.value < ls.speed.limit);
      const LimitsSummary::Worst& w = speed ? ls.speed : ls.acceleration;
      v.line += "; LIMIT BROKEN: " + w.object + (speed ? "'s speed " : "'s |u| ") +
                formatNumber(w.value, 4) + " against its " +
                (speed ? "max_speed " : "max_acceleration ") + formatNumber(w.limit, 4) +
                " at t = " + formatNumber(w.t) + " s";
      v.code = kExitFailed;
      if (v.outcome != "contact") v.outcome = "failed";
      v.tone = Tone::Bad;
    }
    if (ls.roseWhileSaturated) {
      v.line += "; WARNING: L rose by up to " + formatNumber(ls.maxRiseWhileSaturated, 3) +
                " where no control within the limits could keep it falling (saturated, " +
                countOf(ls.saturatedObjectCount, "object", "objects") +
                " from t = " + formatNumber(ls.firstSaturated) +
                " s): the certificate does not hold there";
      if (v.tone == Tone::Good) v.tone = Tone::Warning;
    }
  }
  if (!run.judgeFailure.empty()) {
    // The engine beside the reported one stopped: what compares the two covers only that far.
    v.line += std::string("; WARNING: the ") + (judged ? "RK4 reference" : "Bullet judge") +
              " failed at t = " + formatNumber(run.judgeEnd) + " s (" + run.judgeFailure +
              (judged ? "): the deviation from RK4 covers only its first "
                      : "): Bullet judged only the first ") +
              formatNumber(run.judgeEnd) + " s";
    if (v.tone == Tone::Good) v.tone = Tone::Warning;
  }
  const LiapunovSummary& l = rep.liapunov;
  if (!judged && l.suggestedStep > 0.0) {
    v.line += "; WARNING: L ROSE by up to " + formatNumber(l.maxIncrease, 3) +
              " at t = " + formatNumber(l.maxIncreaseAt) +
              " s under the gradient controller: the step " + formatNumber(m.step()) +
              " s is too large for RK4 here; " + formatNumber(l.suggestedStep, 3) +
              " s would likely hold";
    if (v.tone == Tone::Good) v.tone = Tone::Warning;
  }
  if (judged && run.validation->speedGuardedSubsteps > 0) {
    v.line += "; WARNING: in " + std::to_string(run.validation->speedGuardedSubsteps) +
              " substeps a control was shortened to keep a top speed (the substep " +
              formatNumber(run.validation->bound.physicsStep, 3) +
              " s is too long there, and the certificate does not hold in them): expected the "
              "automatic --physics-step";
    if (v.tone == Tone::Good) v.tone = Tone::Warning;
  }
  if (judged && !run.validation->bound.held) {
    const StepBound& b = run.validation->bound;
    v.line += "; WARNING: a body moved " + formatNumber(b.maxMove, 3) + " in one substep (limit " +
              formatNumber(b.limit, 3) + "): contacts may slip between substeps";
    if (v.tone == Tone::Good) v.tone = Tone::Warning;
  }
  return v;
}

}  // namespace findpath

#include "verdict.hpp"

#include <algorithm>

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
    v.tone = Tone::Bad;
  } else if (!contact.empty()) {
    v.line = contact;
    if (!arrival.empty()) v.line += "; " + arrival;
    v.code = kExitFailed;
    v.tone = Tone::Bad;
  } else {
    const std::string none = judged ? "collision-free: no contact in " + formatNumber(end) + " s"
                                    : "no overlap in " + formatNumber(end) + " s";
    if (arrival.empty()) {
      double last = 0.0;
      for (const ObjectResult& o : rep.objects) last = std::max(last, o.timeToTarget.value_or(0));
      v.line = none + ", and all " + std::to_string(m.objectCount()) + " object" +
               (m.objectCount() > 1 ? "s" : "") +
               " arrived (the last at t = " + formatNumber(last) + " s)";
    } else {
      v.line = arrival + "; " + none;
      v.code = kExitNotArrived;
      v.tone = Tone::Bad;
    }
    v.line += "; " + closest(judged ? run.validation->bulletMinClearance : rep.solidClearance,
                             judged ? "apart" : "apart, surface to surface,", rep.clearanceReach);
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
  if (judged && !run.validation->bound.held) {
    const StepBound& b = run.validation->bound;
    v.line += "; WARNING: a body moved " + formatNumber(b.maxMove, 3) + " in one substep (limit " +
              formatNumber(b.limit, 3) + "): contacts may slip between substeps";
    if (v.tone == Tone::Good) v.tone = Tone::Warning;
  }
  return v;
}

}  // namespace findpath

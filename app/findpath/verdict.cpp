#include "verdict.hpp"

#include "findpath/core/format.hpp"

namespace findpath {

std::string rk4Verdict(const RunResult& run) {
  const Report& rep = run.report;
  if (!run.trajectory.failure.empty()) return "RUN FAILED: " + run.trajectory.failure;
  int arrived = 0;
  for (const ObjectResult& o : rep.objects) arrived += o.timeToTarget.has_value();
  return std::to_string(arrived) + " of " + std::to_string(rep.objects.size()) +
         " objects reached their targets; closest, surface to surface: " + rep.solidClearance.a +
         "\u2013" + rep.solidClearance.b + " " + formatNumber(rep.solidClearance.value, 3) +
         " at t = " + formatNumber(rep.solidClearance.t) + " s";
}

std::string judgedVerdict(const RunResult& run) {
  const Validation& v = *run.validation;
  const Trajectory& tr = run.trajectory;
  std::string line;
  if (v.collisionFree()) {
    const Clearance& c = v.bulletMinClearance;
    line = "collision-free: no contact in " + formatNumber(tr.time.back()) + " s; closest: " + c.a +
           "\u2013" + c.b + ", " + formatNumber(c.value, 3) + " apart at t = " + formatNumber(c.t) +
           " s";
  } else {
    const ContactEvent& c = v.contacts.front();
    line = "CONTACT: " + c.a + " touches " + c.b + " from t = " + formatNumber(c.tStart) + " to " +
           formatNumber(c.tEnd) + " s, up to " + formatNumber(c.maxDepth, 3) + " deep";
    if (v.contacts.size() > 1) {
      line += " (and " + std::to_string(v.contacts.size() - 1) + " more contact" +
              (v.contacts.size() > 2 ? "s" : "") + ")";
    }
  }
  if (!tr.failure.empty()) line += "; RUN FAILED: " + tr.failure;
  if (!v.bound.held) {
    line += "; WARNING: a body moved " + formatNumber(v.bound.maxMove, 3) +
            " in one substep (limit " + formatNumber(v.bound.limit, 3) +
            "): contacts may slip between substeps";
  }
  return line;
}

std::string verdictOf(const RunResult& run) {
  return run.engine == Engine::Bullet ? judgedVerdict(run) : rk4Verdict(run);
}

bool goodRun(const RunResult& run) {
  return run.trajectory.failure.empty() &&
         (run.engine != Engine::Bullet || run.validation->collisionFree());
}

}  // namespace findpath

// The verdict of a run, as the console, the page, the tables and the exit code say it: no contact
// and every object home is good news (exit 0); a contact or a failed run is not (1); no contact
// but some object not home is not either (3). L rising under the gradient controller means the
// step is too large for RK4: said, and amber, whatever the rest.
#pragma once

#include <optional>
#include <string>

#include "pipeline.hpp"

namespace findpath {

constexpr int kExitNotArrived = 3;

enum class Tone { Good, Warning, Bad };

struct Verdict {
  std::string line;
  int code = kExitOk;
  Tone tone = Tone::Good;
  // The exit code in a word (the Python module's run.verdict): "ok" (0), "contact" (1: a contact
  // or an overlap), "failed" (1: the run failed, or broke a limit), "not_arrived" (3).
  std::string outcome = "ok";
};

Verdict verdictOf(const Model& model, const RunResult& run);

// Of two exit codes of several runs, the one to give: bad input (2), then contact or failure (1),
// then not arrived (3), then success.
int worseExit(int a, int b);

// Who did not arrive, shortest first: "STALLED: A1 at rest 55.3 from its target since t = 12.4 s
// (a saddle of L); not arrived in 40 s: A2 (still moving, 3.2 from its target)"; empty if every
// object arrived. Many objects are summarised with the worst few named.
std::string arrivalLine(const Model& model, const Report& report, double end);

// What the run asked of the vehicles: "vehicles: top speed 1.999 (A492), largest |u| 2 (A19),
// path 1.37 times the straight line on average; makespan 196 s, flowtime 99740.5 s", and under
// limits whether they held and where the construction saturated. `failedAt`: where a failed run
// stopped (its last sample), so that limits held up to there do not read as held by the run.
std::string vehicleLine(const Model& model, const Report& report,
                        std::optional<double> failedAt = std::nullopt);

}  // namespace findpath

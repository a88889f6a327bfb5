#include "findpath/core/engine.hpp"
#include "findpath/core/rk4.hpp"

namespace findpath {

LoopResult runSamples(const Model& model, Engine& reported, Engine* judge, StepObserver& observer,
                      const LoopOptions& options) {
  LoopResult out;
  int steps = stepCount(model);
  if (options.until > 0.0 && options.until < model.duration()) {
    steps = std::min(steps, std::max(1, static_cast<int>(std::ceil(options.until / model.step()))));
  }
  reported.watch(options.stop, options.tick);
  if (judge) judge->watch(options.stop, nullptr);
  for (int s = 0; s <= steps; ++s) {
    const double t = s == 0 ? 0.0 : gridTime(model, s);
    if (s > 0) {
      out.failed = reported.advanceTo(t);
      out.failure = out.failed.what;
    }
    if (reported.interrupted()) {
      out.failure.clear();
      out.failed = {};
      out.interrupted = true;
      break;
    }
    if (!out.failure.empty()) break;
    if (judge && out.judgeFailure.empty()) {
      if (s > 0) {
        out.judgeFailed = judge->advanceTo(t);
        out.judgeFailure = out.judgeFailed.what;
      }
      if (judge->interrupted()) {
        out.judgeFailure.clear();
        out.judgeFailed = {};
        out.interrupted = true;
        break;
      }
      // The deviation between the two runs while both go on.
      if (!out.judgeFailure.empty()) {
        out.judgeEnd = judge->data().t;
      } else {
        out.deviation = std::max(out.deviation,
                                 (reported.data().x - judge->data().x).rowwise().norm().maxCoeff());
      }
    }
    observer.observe(reported.data());
    out.end = reported.data().t;
    ++out.samples;
    if (options.progress) options.progress(reported.data());
    if (options.stop && options.stop->load()) {
      out.interrupted = s < steps;
      break;
    }
  }
  return out;
}

}  // namespace findpath

// findpath tune: the paper's "trial-and-error" of section VII done by an optimiser. Each
// candidate is a run through the same pipeline as a sweep's (findpath's integration, Bullet
// judging collision_free); NLopt's Subplex searches from the best points of a seeded Latin
// hypercube, several restarts at once. The best is validated again in Bullet, with its page.
//
// Method, deterministic for a given --seed and the same for any --jobs:
//   1. design: half the budget (at least one point): the scenario's own values (clamped into
//      the box) and a Latin hypercube of the rest, evaluated in parallel;
//   2. restarts: the other half split among R = min(4, design points) local searches
//      (NLOPT_LN_SBPLX, derivative-free, robust to the kinks of a run's outcomes) started from the
//      R best design points, run in parallel with one another. They minimise the merit
//      objective / |objective of the first point| + 1000 x (the constraints' violation), so a
//      feasible point always beats an infeasible one.
// The best: the feasible evaluation with the least objective; if none is feasible, the closest
// (least violation), named, and exit 1.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <optional>
#include <random>
#include <thread>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/io/csv.hpp"
#include "findpath/io/output.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/plot.hpp"
#include "findpath/media/png.hpp"
#include "findpath/media/report_page.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "study.hpp"
#include "tune.hpp"
#include "verdict.hpp"

namespace findpath {

namespace {

using json = nlohmann::ordered_json;

struct Interval {
  std::string name;
  double lo = 0.0, hi = 0.0;
};

const std::vector<std::string> kObjectives = {"max_time_to_target", "makespan",    "flowtime",
                                              "total_path_length",  "max_control", "max_speed",
                                              "max_acceleration"};
const std::vector<std::string> kMetrics = {
    "max_time_to_target", "makespan",  "flowtime",         "total_path_length",
    "max_control",        "max_speed", "max_acceleration", "min_clearance_solid",
    "min_clearance_point"};

struct Constraint {
  enum Kind { AtLeast, AtMost, AllArrived, CollisionFree, LimitsHeld, Certificate } kind = AtLeast;
  std::string text, metric;
  double bound = 0.0;
};

struct Evaluation {
  std::string phase;  // "design" or "restart R"
  std::vector<double> values;
  StudyRow row;
  double objective = 0.0;
  std::vector<double> violation;  // per constraint, >= 0
  double totalViolation = 0.0;
  bool feasible() const { return totalViolation == 0.0; }
};

// A whole text read as a finite number, or a UsageError naming `option` and `where`.
double finiteNumber(const std::string& s, const std::string& option, const std::string& where) {
  const std::optional<double> v = decimalNumber(s);
  if (!v) throw UsageError(option, "expected a finite number " + where + ", got \"" + s + "\"");
  return *v;
}

Interval parseInterval(const std::string& text, const Scenario& sc) {
  const std::string option = "--vary " + text;
  // Values never hold '=', names may: NAME ends at the last one.
  const size_t eq = text.rfind('=');
  const size_t colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos) {
    throw UsageError(option, "expected NAME=LOW:HIGH, such as alpha=1:20");
  }
  Interval iv;
  iv.name = text.substr(0, eq);
  const auto [least, excluded] = parameterDomain(iv.name, sc, option);
  iv.lo = finiteNumber(text.substr(eq + 1, colon - eq - 1), option, "for LOW");
  iv.hi = finiteNumber(text.substr(colon + 1), option, "for HIGH");
  if (!(iv.lo < iv.hi)) {
    throw UsageError(
        option, "expected LOW < HIGH, got " + shortestNumber(iv.lo) + ":" + shortestNumber(iv.hi));
  }
  if (excluded ? !(iv.lo > least) : !(iv.lo >= least)) {
    throw UsageError(option, iv.name + " must be " + (excluded ? "> " : ">= ") +
                                 shortestNumber(least) + "; expected LOW " +
                                 (excluded ? "> " : ">= ") + shortestNumber(least) + ", got " +
                                 shortestNumber(iv.lo));
  }
  return iv;
}

Constraint parseConstraint(const std::string& text) {
  const std::string option = "--require " + text;
  Constraint c;
  c.text = text;
  if (text == "all_arrived") return c.kind = Constraint::AllArrived, c;
  if (text == "collision_free") return c.kind = Constraint::CollisionFree, c;
  if (text == "limits_held") return c.kind = Constraint::LimitsHeld, c;
  if (text == "certificate" || text == "liapunov_monotone") return c.kind = Constraint::Certificate, c;
  const size_t ge = text.find(">="), le = text.find("<=");
  const size_t op = ge != std::string::npos ? ge : le;
  auto expected = [&] {
    std::string metrics;
    for (const std::string& m : kMetrics) metrics += (metrics.empty() ? "" : ", ") + m;
    return UsageError(option,
                      "expected all_arrived, collision_free, limits_held, certificate (L never "
                      "rose; also liapunov_monotone), or METRIC>=VALUE or "
                      "METRIC<=VALUE with METRIC one of " +
                          metrics);
  };
  if (op == std::string::npos) throw expected();
  c.kind = ge != std::string::npos ? Constraint::AtLeast : Constraint::AtMost;
  c.metric = text.substr(0, op);
  if (std::find(kMetrics.begin(), kMetrics.end(), c.metric) == kMetrics.end()) throw expected();
  const std::string v = text.substr(op + 2);
  c.bound = finiteNumber(v, option, "after " + text.substr(op, 2));
  return c;
}

// A metric of a run. A run in which some object never arrived has no time to target: it counts
// the duration, plus one duration per share of the objects missing, so that arriving pays.
// Likewise the flowtime: the duration for every object, plus as much again per share missing.
double metric(const std::string& name, const StudyRow& r, const Scenario& sc) {
  const double n = static_cast<double>(sc.objects.size());
  const double missing = 1.0 + (n - r.arrived) / n;
  if (name == "max_time_to_target") return r.maxTimeToTarget.value_or(sc.duration * missing);
  if (name == "makespan") return r.makespan.value_or(sc.duration * missing);
  if (name == "flowtime") return r.flowtime.value_or(n * sc.duration * missing);
  if (name == "total_path_length") return r.pathLength;
  if (name == "max_control") return r.maxControl;
  if (name == "max_speed") return r.maxSpeed;
  if (name == "max_acceleration") return r.maxControl;
  if (name == "min_clearance_solid") return r.clearanceSolid;
  return r.clearancePoint;
}

double violationOf(const Constraint& c, const StudyRow& r, const Scenario& sc) {
  switch (c.kind) {
    case Constraint::AllArrived:
      return static_cast<double>(sc.objects.size() - r.arrived) / sc.objects.size();
    case Constraint::CollisionFree:
      // Bullet's verdict; how deep the analytic overlap went says how far from it.
      return r.collisionFree ? 0.0 : std::max(1e-3, -r.clearanceSolid);
    case Constraint::LimitsHeld:
      // How far beyond: the largest speed over the top speed (the acceleration is held by
      // construction), at least a little where only a saturation says so.
      if (r.limitsHeld) return 0.0;
      return std::max(1e-3, sc.maxSpeed > 0.0 ? r.maxSpeed / sc.maxSpeed - 1.0 : 0.0);
    case Constraint::Certificate:
      return r.monotone ? 0.0 : 1.0;
    case Constraint::AtLeast:
      return std::max(0.0, c.bound - metric(c.metric, r, sc));
    case Constraint::AtMost:
      return std::max(0.0, metric(c.metric, r, sc) - c.bound);
  }
  return 0.0;
}

// How a plot's axis names an objective.
std::string objectiveLabel(const std::string& objective) {
  if (objective == "max_time_to_target") return "largest time to target (s)";
  if (objective == "makespan") return "makespan: the last arrival (s)";
  if (objective == "flowtime") return "flowtime: the sum of the arrival times (s)";
  if (objective == "total_path_length") return "total path length";
  if (objective == "max_speed") return "largest speed";
  return "largest |u|";
}

// a before b: feasible first, then the least objective (or violation), then the earlier.
bool better(const Evaluation& a, const Evaluation& b) {
  if (a.feasible() != b.feasible()) return a.feasible();
  if (!a.feasible() && a.totalViolation != b.totalViolation)
    return a.totalViolation < b.totalViolation;
  return a.objective < b.objective;
}

class Tuner {
 public:
  Tuner(const Scenario& base, std::vector<Interval> box, std::vector<Constraint> constraints,
        std::string objective, EngineKind engine, std::string file)
      : base_(base),
        box_(std::move(box)),
        constraints_(std::move(constraints)),
        objective_(std::move(objective)),
        engine_(engine),
        file_(std::move(file)) {}

  std::vector<double> toValues(const std::vector<double>& unit) const {
    std::vector<double> v(box_.size());
    for (size_t q = 0; q < box_.size(); ++q) {
      const double u = std::clamp(unit[q], 0.0, 1.0);
      v[q] = box_[q].lo + u * (box_[q].hi - box_[q].lo);
    }
    return v;
  }

  Scenario scenarioAt(const std::vector<double>& values) const {
    Scenario sc = base_;
    for (size_t q = 0; q < box_.size(); ++q) applyParameter(sc, box_[q].name, values[q]);
    return sc;
  }

  // The one-run grid of these values (a sweep's row says what the run achieved).
  StudyGrid gridAt(const std::vector<double>& values) const {
    std::vector<SweepVariable> vars;
    for (size_t q = 0; q < box_.size(); ++q) vars.push_back({box_[q].name, {values[q]}});
    return StudyGrid(base_, std::move(vars));
  }
  // The run, as the line of sweep.csv it gives (what an MPI rank sends back); none where `stop`
  // ended it.
  std::optional<std::string> runLine(const std::vector<double>& values,
                                     const std::atomic<bool>* stop) const {
    try {
      return studyLine(0, runStudy(gridAt(values), 0, file_, engine_, stop));
    } catch (const RunInterrupted&) {
      return std::nullopt;
    }
  }

  // Throws RunInterrupted once `stop` ends the run (the evaluation is then not made).
  Evaluation evaluate(const std::vector<double>& values, const std::string& phase,
                      const std::atomic<bool>* stop) const {
    return score(values, runStudy(gridAt(values), 0, file_, engine_, stop), phase);
  }
  Evaluation score(const std::vector<double>& values, const StudyRow& row,
                   const std::string& phase) const {
    Evaluation e;
    e.phase = phase;
    e.values = values;
    e.row = row;
    e.objective = metric(objective_, e.row, base_);
    for (const Constraint& c : constraints_) {
      e.violation.push_back(violationOf(c, e.row, base_));
      e.totalViolation += e.violation.back();
    }
    // A run that failed (diverged, left D(L)) is never the answer.
    if (!e.row.completed) e.totalViolation += 1e6;
    return e;
  }

  const std::vector<Interval>& box() const { return box_; }
  const std::vector<Constraint>& constraints() const { return constraints_; }
  const std::string& objective() const { return objective_; }

 private:
  Scenario base_;
  std::vector<Interval> box_;
  std::vector<Constraint> constraints_;
  std::string objective_;
  EngineKind engine_;
  std::string file_;
};

std::string header(const Tuner& t) {
  std::string h = "evaluation,phase";
  for (const Interval& iv : t.box()) h += "," + csvField(parameterColumn(iv.name));
  h += ",objective:" + t.objective();
  for (const Constraint& c : t.constraints()) h += "," + csvField("violation:" + c.text);
  h += ",feasible,max_time_to_target,min_clearance_point,min_clearance_solid,collision_free,"
       "total_path_length,max_control,all_arrived,arrived,stalled,makespan,flowtime,max_speed,"
       "max_acceleration,liapunov_monotone,limits_held,saturated\n";
  return h;
}

std::string line(size_t k, const Evaluation& e) {
  auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  auto optional = [](const std::optional<double>& v) {
    return v ? shortestNumber(*v) : std::string();
  };
  std::string s = std::to_string(k) + "," + e.phase;
  for (double v : e.values) s += "," + shortestNumber(v);
  s += "," + shortestNumber(e.objective);
  for (double v : e.violation) s += "," + shortestNumber(v);
  const StudyRow& r = e.row;
  s += "," + flag(e.feasible()) + "," +
       (r.maxTimeToTarget ? shortestNumber(*r.maxTimeToTarget) : std::string()) + "," +
       shortestNumber(r.clearancePoint) + "," + shortestNumber(r.clearanceSolid) + "," +
       flag(r.collisionFree) + "," + shortestNumber(r.pathLength) + "," +
       shortestNumber(r.maxControl) + "," + flag(r.allArrived) + "," + std::to_string(r.arrived) +
       "," + std::to_string(r.stalled) + "," + optional(r.makespan) + "," + optional(r.flowtime) +
       "," + shortestNumber(r.maxSpeed) + "," + shortestNumber(r.maxControl) + "," +
       flag(r.monotone) + "," + flag(r.limitsHeld) + "," + std::to_string(r.saturated);
  return s + "\n";
}

std::string describe(const Tuner& t, const Evaluation& e) {
  std::string s;
  for (size_t q = 0; q < t.box().size(); ++q)
    s += (q ? ", " : "") + t.box()[q].name + " = " + formatNumber(e.values[q], 4);
  return s;
}

// Every evaluation counted once, whichever thread or phase made it.
struct Tally {
  std::mutex m;
  Progress progress;
  long long evaluated = 0;
  Tally(long long budget, bool quiet) : progress("tune", budget, "evaluations", quiet) {}
  void tick() {
    std::lock_guard lock(m);
    progress.update(++evaluated);
  }
};

// Runs work(k) for k in [0, count) on `jobs` threads, the first exception rethrown; `stop`
// ends the handing out.
void runParallel(size_t count, int jobs, const std::atomic<bool>& stop,
                 const std::function<void(size_t)>& work) {
  std::mutex m;
  size_t next = 0;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      size_t k;
      {
        std::lock_guard lock(m);
        if (next >= count || failure || stop) return;
        k = next++;
      }
      try {
        work(k);
      } catch (...) {
        std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int j = 1; j < std::min<int>(jobs, static_cast<int>(count)); ++j)
      pool.emplace_back(worker);
    worker();
  }
  if (failure) std::rethrow_exception(failure);
}

// 0. Every corner of the box must be a run that can start (in D(L)): checked before any run.
void requireStartableBox(const Tuner& tuner, const Scenario& base, const TuneArgs& a) {
  const Model model = compileModel(base, a.run.scenario);
  EngineOptions eo;
  eo.judge = true;
  checkRun(model, eo, a.run.scenario, MemoryRemedy::Jobs, resolveThreads(a.jobs));
  const size_t dims = tuner.box().size();
  for (int corner = 0; corner < (1 << std::min<size_t>(dims, 10)); ++corner) {
    std::vector<double> unit(dims);
    for (size_t q = 0; q < dims; ++q) unit[q] = (corner >> q) & 1;
    try {
      const Scenario sc = tuner.scenarioAt(tuner.toValues(unit));
      checkScenarioRanges(sc, "");
      Model check(sc);
    } catch (const ScenarioError& e) {
      throw UsageError("--vary",
                       "the run at " +
                           describe(tuner, Evaluation{"", tuner.toValues(unit), {}, 0.0, {}, 0.0}) +
                           " cannot start: " + e.inFile(a.run.scenario).what());
    }
  }
}

// 1a. The design, in the unit cube: the scenario's own values (where a parameter is one number,
// else the box's middle), then a Latin hypercube of the rest.
std::vector<std::vector<double>> designPoints(const Scenario& base,
                                              const std::vector<Interval>& box, long long count,
                                              unsigned long long seed) {
  std::vector<std::vector<double>> design;
  std::vector<double> own(box.size());
  for (size_t q = 0; q < box.size(); ++q) {
    const ParameterRef p = resolveParameter(box[q].name, base, "--vary " + box[q].name);
    const double v = parameterValue(base, p).value_or(0.5 * (box[q].lo + box[q].hi));
    own[q] = std::clamp((v - box[q].lo) / (box[q].hi - box[q].lo), 0.0, 1.0);
  }
  design.push_back(own);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const long long rest = count - 1;
  std::vector<std::vector<double>> strata(box.size());
  for (size_t q = 0; q < box.size(); ++q) {
    for (long long k = 0; k < rest; ++k) strata[q].push_back((k + u01(rng)) / rest);
    std::shuffle(strata[q].begin(), strata[q].end(), rng);
  }
  for (long long k = 0; k < rest; ++k) {
    std::vector<double> p(box.size());
    for (size_t q = 0; q < box.size(); ++q) p[q] = strata[q][k];
    design.push_back(p);
  }
  return design;
}

// The design points evaluated (all of them, unless a signal came), in design order.
struct Designed {
  std::vector<Evaluation> evaluations;
  std::vector<size_t> point;  // of each evaluation, its design point
};

// 1b. The design's runs: on this machine's threads, or handed to the other ranks as they ask.
Designed evaluateDesign(const Tuner& tuner, const std::vector<std::vector<double>>& design,
                        Ranks& ranks, int jobs, Tally& tally, const std::atomic<bool>& stop) {
  std::vector<Evaluation> designed(design.size());
  std::vector<bool> done(design.size(), false);
  if (ranks.distributed()) {
    std::vector<long long> todo(design.size());
    for (size_t k = 0; k < design.size(); ++k) todo[k] = static_cast<long long>(k);
    try {
      ranks.serve(
          todo,
          [&](long long k, const std::string& line) {
            const std::vector<double> values = tuner.toValues(design[k]);
            designed[k] = tuner.score(values, parseStudyLine(line, tuner.gridAt(values)), "design");
            done[k] = true;
            tally.tick();
          },
          [&] { return stop.load(); });
    } catch (...) {
      ranks.abort(reportError(std::current_exception()));
    }
  } else {
    runParallel(design.size(), jobs, stop, [&](size_t k) {
      Evaluation e;
      try {
        e = tuner.evaluate(tuner.toValues(design[k]), "design", &stop);
      } catch (const RunInterrupted&) {
        return;  // the point is not evaluated; the handing out stops with the flag
      }
      std::lock_guard lock(tally.m);
      designed[k] = std::move(e);
      done[k] = true;
      tally.progress.update(++tally.evaluated);
    });
  }
  Designed out;
  for (size_t k = 0; k < design.size(); ++k) {
    if (done[k]) out.evaluations.push_back(designed[k]), out.point.push_back(k);
  }
  return out;
}

// 2. The restarts: local searches from the best design points, `left` evaluations among them,
// run in parallel with one another. Returns their evaluations, restart by restart.
std::vector<Evaluation> restartSearches(const Tuner& tuner, const Designed& designed,
                                        const std::vector<std::vector<double>>& design,
                                        long long left, int jobs, Tally& tally,
                                        const std::atomic<bool>& stop) {
  const std::vector<Evaluation>& all = designed.evaluations;
  const int restarts = static_cast<int>(std::min<long long>({4, left, (long long)all.size()}));
  std::vector<std::vector<Evaluation>> searched(std::max(0, restarts));
  if (restarts > 0 && !stop) {
    const size_t dims = tuner.box().size();
    std::vector<size_t> order(all.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t x, size_t y) { return better(all[x], all[y]); });
    const double scale = std::max(1e-12, std::abs(all.front().objective));
    auto search = [&](int r) {
      const long long slice = left / restarts + (r < left % restarts ? 1 : 0);
      nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(dims));
      opt.set_lower_bounds(std::vector<double>(dims, 0.0));
      opt.set_upper_bounds(std::vector<double>(dims, 1.0));
      // One more for the start, a design point already run: it is not run again (below).
      opt.set_maxeval(
          static_cast<int>(std::min<long long>(slice + 1, std::numeric_limits<int>::max())));
      opt.set_xtol_rel(1e-4);
      opt.set_initial_step(std::vector<double>(dims, 0.1));
      struct Context {
        const Tuner* tuner;
        std::vector<Evaluation>* out;
        std::string phase;
        double scale;
        const std::atomic<bool>* stop;
        Tally* tally;
        std::vector<double> start;  // the design point it starts from, and its evaluation
        const Evaluation* started;
      };
      Context ctx{&tuner, &searched[r], "restart " + std::to_string(r + 1), scale,
                  &stop,  &tally,       design[designed.point[order[r]]],   &all[order[r]]};
      opt.set_min_objective(
          [](const std::vector<double>& x, std::vector<double>&, void* data) {
            auto& c = *static_cast<Context*>(data);
            if (*c.stop) throw nlopt::forced_stop();
            if (x == c.start) {
              return c.started->objective / c.scale + 1000.0 * c.started->totalViolation;
            }
            Evaluation e;
            try {
              e = c.tuner->evaluate(c.tuner->toValues(x), c.phase, c.stop);
            } catch (const RunInterrupted&) {
              throw nlopt::forced_stop();
            }
            const double merit = e.objective / c.scale + 1000.0 * e.totalViolation;
            c.out->push_back(std::move(e));
            c.tally->tick();
            return merit;
          },
          &ctx);
      std::vector<double> x = design[designed.point[order[r]]];
      double best = 0.0;
      try {
        opt.optimize(x, best);
      } catch (const nlopt::forced_stop&) {
      } catch (const nlopt::roundoff_limited&) {
      }
    };
    // Every restart runs to its end once started (a signal ends each at the evaluation under way).
    static const std::atomic<bool> never{false};
    runParallel(static_cast<size_t>(restarts), jobs, never,
                [&](size_t r) { search(static_cast<int>(r)); });
  }
  std::vector<Evaluation> out;
  for (auto& s : searched) {
    for (auto& e : s) out.push_back(std::move(e));
  }
  return out;
}

// The tuned scenario's plot of every evaluation's objective, for the page.
void writeObjectivePlot(const std::filesystem::path& dir, const std::string& scenarioName,
                        const std::string& objective, const std::vector<Evaluation>& all) {
  const std::string label = objectiveLabel(objective);
  PlotSpec spec{
      "objective", scenarioName + ": " + label + " of each evaluation", "evaluation", {}, 900, 540};
  PlotPanel panel(label);
  PlotSeries ok{"feasible", "#2a7f3f", {}, {}, false, false, false, true};
  PlotSeries no{"infeasible", "#c0392b", {}, {}, false, false, false, true};
  PlotSeries front{"best feasible so far", "#1f4e9c", {}, {}, false, false};
  double bestSoFar = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < all.size(); ++k) {
    (all[k].feasible() ? ok : no).x.push_back(static_cast<double>(k));
    (all[k].feasible() ? ok : no).y.push_back(all[k].objective);
    if (all[k].feasible()) bestSoFar = std::min(bestSoFar, all[k].objective);
    if (std::isfinite(bestSoFar))
      front.x.push_back(static_cast<double>(k)), front.y.push_back(bestSoFar);
  }
  for (PlotSeries* s : {&ok, &no, &front}) {
    if (!s->x.empty()) panel.series.push_back(*s);
  }
  spec.panels.push_back(panel);
  std::filesystem::create_directories(dir / "plots");
  writePlot(dir / "plots", spec);
}

// An earlier tune's files in dir that this one might not write again (tuned.json, best/, the page
// and its plot, where it is interrupted early or skips its plots): removed, so that the folder
// never shows one tune's best beside another's table. Only where dir's tune.csv is findpath's.
void clearEarlierTune(const std::filesystem::path& dir) {
  std::ifstream in(dir / "tune.csv");
  std::string first;
  if (!std::getline(in, first) || first.rfind("evaluation,phase,", 0) != 0) return;
  std::error_code ec;
  for (const char* name : {"tuned.json", "index.html", "plots/objective.png", "plots/objective.dat",
                           "plots/objective.gp"})
    std::filesystem::remove(dir / name, ec);
  std::filesystem::remove_all(dir / "best", ec);
  if (std::filesystem::is_directory(dir / "plots", ec)) std::filesystem::remove(dir / "plots", ec);
}

// 3. The files: tune.csv, report.json, tuned.json, the best validated again in Bullet with its
// own page (best/), the page and the console's summary. Returns the exit code.
int writeTuneResults(const TuneArgs& a, const Tuner& tuner, const Scenario& base,
                     const std::vector<Evaluation>& all, const std::filesystem::path& dir,
                     const std::atomic<bool>& stop, double seconds) {
  bool interrupted = stop.load();
  const std::vector<Interval>& box = tuner.box();
  const std::vector<Constraint>& constraints = tuner.constraints();
  size_t bestIndex = 0;
  for (size_t k = 1; k < all.size(); ++k) {
    if (better(all[k], all[bestIndex])) bestIndex = k;
  }
  std::string csv = header(tuner);
  for (size_t k = 0; k < all.size(); ++k) csv += line(k, all[k]);
  writeFileAtomic(dir / "tune.csv", csv);
  json report = {{"scenario", base.name},
                 {"objective", a.minimize},
                 {"constraints", json::array()},
                 {"vary", json::array()},
                 {"engine", a.engine},
                 {"method", "a Latin hypercube, then NLopt LN_SBPLX restarts from its best points"},
                 {"seed", a.seed},
                 {"budget", a.budget},
                 {"evaluations", all.size()},
                 {"interrupted", interrupted},
                 {"seconds", seconds}};
  for (const Constraint& c : constraints) report["constraints"].push_back(c.text);
  for (const Interval& iv : box)
    report["vary"].push_back({{"name", iv.name}, {"low", iv.lo}, {"high", iv.hi}});
  if (all.empty()) {
    report["best"] = nullptr;
    report["validate"] = nullptr;
    writeFileAtomic(dir / "report.json", report.dump(2) + "\n");
    std::cerr << "findpath: tune interrupted before any evaluation finished\n";
    return kExitInterrupted;
  }
  const Evaluation& best = all[bestIndex];
  json b = {{"evaluation", bestIndex},
            {"parameters", json::object()},
            {"objective", best.objective},
            {"feasible", best.feasible()},
            {"violations", json::object()}};
  for (size_t q = 0; q < box.size(); ++q) b["parameters"][box[q].name] = best.values[q];
  for (size_t c = 0; c < constraints.size(); ++c)
    b["violations"][constraints[c].text] = best.violation[c];
  report[best.feasible() ? "best" : "closest"] = b;
  if (!best.feasible()) report["best"] = nullptr;

  Scenario tuned = tuner.scenarioAt(best.values);
  absolutePaths(tuned, std::filesystem::path(a.run.scenario).parent_path());
  writeFileAtomic(dir / "tuned.json", scenarioToJson(tuned));

  // The best, validated again in Bullet with its own page; not after a signal, which asked for
  // the command to end (that run may be as long as any evaluation), and a signal during it ends
  // it: best/ then holds nothing.
  std::optional<Verdict> verdict;
  const std::filesystem::path bestDir = dir / "best";
  if (!interrupted) {
    const Model model = compileModel(tuned, (dir / "tuned.json").string());
    EngineOptions eo;
    eo.engine = EngineKind::Bullet;
    eo.loop.stop = &stop;
    prepareRunFolder(bestDir, !a.run.noPlots);
    ThreadPool pool(a.run.threads);
    const TrajectoryFormat format = trajectoryFormat("auto", model, 1, bestDir);
    const RunResult run = runRecorded(model, eo, &pool, bestDir, format);
    if (run.interrupted || stop.load()) {
      interrupted = true;
      report["interrupted"] = true;
    } else {
      writeRunFiles(bestDir, model, run, format);
      verdict = verdictOf(model, run);
      if (!a.run.noPlots) writeRunPage(bestDir, model, run, *verdict);
    }
  }
  if (!verdict) {
    std::error_code ignored;
    std::filesystem::remove_all(bestDir, ignored);  // findpath's own folder: no half run in it
  }
  const std::string validated =
      verdict ? verdict->line : "not run (interrupted; run findpath validate on tuned.json)";
  report["validate"] =
      verdict ? json{{"verdict", verdict->line}, {"exit_code", verdict->code}} : json(nullptr);
  writeFileAtomic(dir / "report.json", report.dump(2) + "\n");

  if (!a.run.noPlots) {
    PageContent page;
    page.title = base.name + " tune";
    try {
      writeObjectivePlot(dir, base.name, a.minimize, all);
      page.plots.push_back(dir / "plots" / "objective.png");
    } catch (const MediaError& e) {
      page.notes.push_back(std::string("The plots were skipped: ") + e.what());
    }
    page.verdict = (best.feasible() ? "best: " : "NO FEASIBLE POINT; closest: ") +
                   describe(tuner, best) + ", " + a.minimize + " " +
                   formatNumber(best.objective, 4) + "; validate: " + validated;
    page.tone =
        best.feasible() && verdict && verdict->code == kExitOk ? PageTone::Good : PageTone::Bad;
    page.facts = {
        {"evaluations", std::to_string(all.size()) + " of a budget of " + std::to_string(a.budget)},
        {"method", report["method"].get<std::string>()},
        {"seed", std::to_string(a.seed)},
        {"time", formatNumber(seconds, 3) + " s"}};
    if (verdict) page.facts.push_back({"best run", "best/index.html"});
    page.header = splitCells(header(tuner));
    for (size_t k = 0; k < all.size() && k < 200; ++k)
      page.rows.push_back(splitCells(line(k, all[k])));
    page.tableTitle = "Evaluations";
    writeReportPage(dir / "index.html", page);
  }

  if (!a.run.quiet && a.run.summary) {
    std::cout << base.name << ": " << all.size() << " evaluations in " << formatNumber(seconds, 3)
              << " s; " << (best.feasible() ? "best" : "no evaluation met the constraints; closest")
              << ": " << describe(tuner, best) << ", " << a.minimize << " "
              << formatNumber(best.objective, 4);
    if (!best.feasible()) {
      std::cout << " (";
      bool first = true;
      for (size_t c = 0; c < constraints.size(); ++c) {
        if (best.violation[c] > 0.0) {
          std::cout << (first ? "" : ", ") << constraints[c].text << " missed by "
                    << formatNumber(best.violation[c], 3);
          first = false;
        }
      }
      if (!best.row.completed) std::cout << (first ? "" : ", ") << "the run failed";
      std::cout << ")";
    }
    std::cout << "\n  validate (Bullet) of tuned.json: " << validated << "\n  wrote "
              << (dir / "tuned.json").string() << ", tune.csv, report.json"
              << (a.run.noPlots ? "" : ", plots/, index.html") << (verdict ? " and best/" : "")
              << "\n";
  }
  if (interrupted) {
    std::cerr << "findpath: tune interrupted after " << all.size()
              << " evaluations; the best so far is in tuned.json\n";
    return kExitInterrupted;
  }
  return best.feasible() ? kExitOk : kExitFailed;
}

int tune(const TuneArgs& a, const Scenario* given, const std::atomic<bool>* stopGiven) {
  const auto start = std::chrono::steady_clock::now();
  const Scenario base = given ? *given : loadScenarioWith(a.run);
  std::vector<Interval> box;
  for (const std::string& v : a.vary) {
    box.push_back(parseInterval(v, base));
    for (size_t q = 0; q + 1 < box.size(); ++q) {
      if (box[q].name == box.back().name)
        throw UsageError("--vary " + v, box.back().name + " is varied twice");
    }
  }
  std::vector<Constraint> constraints;
  for (const std::string& c : a.require) {
    constraints.push_back(parseConstraint(c));
    for (size_t q = 0; q + 1 < constraints.size(); ++q) {
      if (constraints[q].text == c) throw UsageError("--require " + c, c + " is required twice");
    }
  }
  // Every evaluation is kept until the files are written: its design point, its Evaluation (its
  // values, row and violations) twice over, and its line of tune.csv; about 2 KB.
  requireMemory("--budget", static_cast<double>(a.budget), "evaluations",
                2048.0 + 64.0 * static_cast<double>(box.size() + constraints.size()) +
                    32.0 * static_cast<double>(base.objects.size()),
                "a smaller --budget");
  const EngineKind engine = a.engine == "bullet" ? EngineKind::Bullet : EngineKind::Rk4;
  const Tuner tuner(base, box, constraints, a.minimize, engine, a.run.scenario);
  requireStartableBox(tuner, base, a);
  const std::filesystem::path dir = outputDir(a.run.out, base.name, "-tune");
  if (!stopGiven) catchStopSignals();
  // Under mpirun or srun: rank 0 hands the design's runs to the other ranks as they ask (the
  // restarts, each a chain of single runs, stay on rank 0's threads) and writes everything.
  Ranks ranks;
  if (ranks.rank() == 0) {
    prepareOutputDir(dir);
    clearEarlierTune(dir);
  }
  const std::atomic<bool>& stop = stopGiven ? *stopGiven : stopFlag();
  const int jobs = std::max(1, resolveThreads(a.jobs));

  const long long designCount = std::max(1LL, a.budget / 2);
  const std::vector<std::vector<double>> design = designPoints(base, box, designCount, a.seed);
  if (ranks.rank() > 0) {
    ranks.work([&](long long k) { return tuner.runLine(tuner.toValues(design[k]), &stop); });
    return kExitOk;
  }
  Tally tally(a.budget, a.run.quiet);
  const Designed designed = evaluateDesign(tuner, design, ranks, jobs, tally, stop);
  std::vector<Evaluation> all = designed.evaluations;
  for (Evaluation& e :
       restartSearches(tuner, designed, design, a.budget - designCount, jobs, tally, stop))
    all.push_back(std::move(e));
  tally.progress.finish();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return writeTuneResults(a, tuner, base, all, dir, stop, seconds);
}

}  // namespace

int tuneRun(const TuneArgs& a, const Scenario* scenario, const std::atomic<bool>* stop) {
  return tune(a, scenario, stop);
}

Command addTune(CLI::App& app) {
  auto args = std::make_shared<TuneArgs>();
  TuneArgs& a = *args;
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Find the parameters that minimise an objective under constraints (NLopt, derivative-free, "
      "seeded): each evaluation is a run with Bullet judging collision_free. Writes tuned.json, "
      "tune.csv, report.json, plots/, index.html and best/ (tuned.json validated again)");
  exitCodes(cmd,
            "0 a feasible point found; 1 no evaluation met the constraints (the closest is "
            "named); 2 bad input or usage; 130 interrupted (Ctrl-C, SIGTERM: what was evaluated "
            "is kept, the best so far in tuned.json).");
  addRunOptions(cmd, a.run, nullptr, "-tune");
  cmd->add_option(
         "--vary", a.vary,
         "NAME=LOW:HIGH with NAME " + parameterForms(true) + "; repeat for more parameters")
      ->required();
  cmd->add_option("--minimize", a.minimize,
                  "max_time_to_target (default; a run where some object never arrives counts "
                  "its duration and more), makespan (the last arrival; likewise), flowtime (the "
                  "sum of the arrival times; likewise), total_path_length, max_control, "
                  "max_speed or max_acceleration (|u|, as max_control)")
      ->check(oneOf(kObjectives));
  cmd->add_option("--require", a.require,
                  "all_arrived, collision_free (judged by Bullet), limits_held (no step broke "
                  "max_speed or max_acceleration), certificate (L never rose; also "
                  "liapunov_monotone), or METRIC>=V / METRIC<=V with "
                  "METRIC min_clearance_solid, min_clearance_point, max_time_to_target, "
                  "makespan, flowtime, total_path_length, max_control, max_speed or "
                  "max_acceleration; repeat for several (quote it: a shell reads > "
                  "and < as redirections)");
  cmd->add_option("--engine", a.engine,
                  "rk4 (default) or bullet for the metrics; collision_free is always Bullet's")
      ->check(oneOf({"rk4", "bullet"}));
  cmd->add_option("--budget", a.budget, "Evaluations in all (default 40; at least 1)")
      ->check(wholeWithin(1, std::numeric_limits<long long>::max()));
  cmd->add_option("--seed", a.seed,
                  "Seed of the design (default 1): the same seed, the same result")
      ->check(wholeWithin(0, std::numeric_limits<unsigned long long>::max()));
  cmd->add_option("--jobs", a.jobs,
                  "Evaluations in parallel (default 0: all cores); the result is the same for "
                  "any value")
      ->check(threadCount());
  return {cmd, [args] { return tuneRun(*args, nullptr, nullptr); }};
}

}  // namespace findpath

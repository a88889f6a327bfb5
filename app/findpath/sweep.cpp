// findpath sweep: the parameter study of the paper's section VII. Every combination of the
// varied parameters runs through the same pipeline as a single validate, in parallel; the rows
// go to sweep.csv as they come, so that an interrupted sweep resumes.
#include "sweep.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "findpath/core/format.hpp"
#include "findpath/core/palette.hpp"
#include "findpath/io/results.hpp"
#include "findpath/media/plot.hpp"
#include "pipeline.hpp"
#include "progress.hpp"

namespace findpath {

namespace {

std::string number(double v) {
  return shortestNumber(v);
}

int objectIndex(const Scenario& sc, const std::string& name) {
  for (size_t i = 0; i < sc.objects.size(); ++i) {
    if (sc.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

// The outcomes of one run, in the order of the CSV's columns after the parameters.
struct Row {
  std::vector<double> values;  // the varied parameters
  std::vector<std::optional<double>> timeToTarget;
  std::optional<double> maxTimeToTarget;
  double clearancePoint = 0, clearanceSolid = 0, pathLength = 0, maxControl = 0;
  bool collisionFree = false, monotone = false, completed = false;
};

std::vector<std::string> header(const Scenario& sc, const std::vector<SweepVariable>& vars) {
  std::vector<std::string> h = {"run"};
  for (const SweepVariable& v : vars) h.push_back(v.name);
  for (const ObjectSpec& o : sc.objects) h.push_back("time_to_target:" + o.name);
  for (const char* c :
       {"max_time_to_target", "min_clearance_point", "min_clearance_solid", "collision_free",
        "path_length", "max_control", "liapunov_monotone", "completed"}) {
    h.push_back(c);
  }
  return h;
}

std::string csvLine(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t k = 0; k < cells.size(); ++k) line += (k ? "," : "") + cells[k];
  return line + "\n";
}

std::vector<std::string> cells(long long run, const Row& r) {
  auto opt = [](const std::optional<double>& v) { return v ? number(*v) : std::string(); };
  std::vector<std::string> c = {std::to_string(run)};
  for (double v : r.values) c.push_back(number(v));
  for (const auto& t : r.timeToTarget) c.push_back(opt(t));
  c.push_back(opt(r.maxTimeToTarget));
  c.push_back(number(r.clearancePoint));
  c.push_back(number(r.clearanceSolid));
  c.push_back(r.collisionFree ? "true" : "false");
  c.push_back(number(r.pathLength));
  c.push_back(number(r.maxControl));
  c.push_back(r.monotone ? "true" : "false");
  c.push_back(r.completed ? "true" : "false");
  return c;
}

Row runOne(const Scenario& sc, const std::string& file, const std::vector<double>& values,
           bool bulletEngine) {
  const Model model = compileModel(sc, file);
  EngineOptions eo;
  eo.engine = bulletEngine ? Engine::Bullet : Engine::Rk4;
  eo.judge = true;  // collision_free is always Bullet's
  eo.clearanceQueries = false;
  const RunResult run = runEngines(model, eo, nullptr);
  const Report& rep = run.report;
  Row r;
  r.values = values;
  r.maxTimeToTarget = 0.0;
  for (const ObjectResult& o : rep.objects) {
    r.timeToTarget.push_back(o.timeToTarget);
    if (!o.timeToTarget) r.maxTimeToTarget.reset();
    if (r.maxTimeToTarget) r.maxTimeToTarget = std::max(*r.maxTimeToTarget, *o.timeToTarget);
    r.pathLength += o.pathLength;
    r.maxControl = std::max(r.maxControl, o.maxControl);
  }
  r.clearancePoint = rep.pointClearance.value;
  r.clearanceSolid = rep.solidClearance.value;
  r.collisionFree = run.validation->collisionFree();
  r.monotone = rep.liapunov.monotone;
  r.completed = run.trajectory.failure.empty() && run.validation->failure.empty();
  return r;
}

// Rows of an earlier sweep.csv of this same sweep, by run; empty if there is none.
std::map<long long, std::string> previousRows(const std::filesystem::path& file,
                                              const std::string& expectedHeader,
                                              const Scenario& base,
                                              const std::vector<SweepVariable>& vars) {
  std::map<long long, std::string> rows;
  std::ifstream in(file);
  if (!in) return rows;
  std::string line;
  std::getline(in, line);
  if (line + "\n" != expectedHeader) {
    throw OutputError(file.string() +
                      ": holds another sweep (its columns differ); use another --out or delete it");
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const long long run = std::stoll(line.substr(0, line.find(',')));
    std::vector<double> values;
    sweepScenario(base, vars, run, &values);
    std::vector<std::string> expect = {std::to_string(run)};
    for (double v : values) expect.push_back(number(v));
    if (line.rfind(csvLine(expect).substr(0, csvLine(expect).size() - 1) + ",", 0) != 0) {
      throw OutputError(file.string() + ": the row of run " + std::to_string(run) +
                        " has other parameter values than this sweep; use another --out or "
                        "delete it");
    }
    rows[run] = line + "\n";
  }
  return rows;
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

void writeSweepPlots(const std::filesystem::path& dir, const Scenario& base,
                     const std::vector<SweepVariable>& vars, const std::map<long long, Row>& rows) {
  std::filesystem::create_directories(dir);
  const int n = static_cast<int>(base.objects.size());
  for (size_t p = 0; p < vars.size(); ++p) {
    // One line per combination of the other parameters (points where there are many).
    auto others = [&](const Row& r) {
      std::string key;
      for (size_t q = 0; q < vars.size(); ++q) {
        if (q != p) key += (key.empty() ? "" : ", ") + vars[q].name + " = " + number(r.values[q]);
      }
      return key;
    };
    struct Outcome {
      std::string name, label;
      std::function<std::optional<double>(const Row&)> get;
    };
    const std::vector<Outcome> outcomes = {
        {"max_time_to_target", "largest time to target (s)",
         [](const Row& r) { return r.maxTimeToTarget; }},
        {"min_clearance_solid", "smallest clearance, surface to surface",
         [](const Row& r) { return std::optional(r.clearanceSolid); }},
        {"path_length", "total path length",
         [](const Row& r) { return std::optional(r.pathLength); }},
        {"max_control", "largest |u|", [](const Row& r) { return std::optional(r.maxControl); }}};
    for (const Outcome& o : outcomes) {
      PlotSpec spec{o.name + "_vs_" + slug(vars[p].name),
                    base.name + ": " + o.label + " against " + vars[p].name,
                    vars[p].name,
                    {},
                    900,
                    540};
      PlotPanel panel(o.label, false);
      if (o.name == "min_clearance_solid") panel.hlines.emplace_back(0.0, "contact");
      std::map<std::string, PlotSeries> series;
      for (const auto& [run, r] : rows) {
        const auto v = o.get(r);
        if (!v) continue;
        PlotSeries& s = series[others(r)];
        s.x.push_back(r.values[p]);
        s.y.push_back(*v);
      }
      int k = 0;
      for (auto& [key, s] : series) {
        s.title = key.empty() ? o.label : key;
        s.colour = objectHex(k++);
        s.points = true;
        panel.series.push_back(std::move(s));
      }
      if (panel.series.empty() || panel.series.size() > 8) continue;
      spec.panels.push_back(std::move(panel));
      writePlot(dir, spec);
    }
    // Each object's time to target: the paper's point about the convergence parameters.
    if (vars.size() == 1) {
      PlotSpec spec{"time_to_target_vs_" + slug(vars[p].name),
                    base.name + ": time to target against " + vars[p].name,
                    vars[p].name,
                    {},
                    900,
                    540};
      PlotPanel panel("time to target (s)", false);
      for (int i = 0; i < n; ++i) {
        PlotSeries s{base.objects[i].name, objectHex(i), {}, {}, false, true};
        for (const auto& [run, r] : rows) {
          if (r.timeToTarget[i]) s.x.push_back(r.values[p]), s.y.push_back(*r.timeToTarget[i]);
        }
        panel.series.push_back(std::move(s));
      }
      spec.panels.push_back(std::move(panel));
      writePlot(dir, spec);
    }
  }
}

// Parses a row of sweep.csv back into outcomes, for the plots of a resumed sweep.
Row parseRow(const std::string& line, size_t vars, size_t objects) {
  std::vector<std::string> f;
  std::stringstream ss(line.substr(0, line.size() - 1));
  std::string cell;
  while (std::getline(ss, cell, ',')) f.push_back(cell);
  while (f.size() < 1 + vars + objects + 8) f.push_back("");
  auto opt = [](const std::string& s) {
    return s.empty() ? std::nullopt : std::optional(std::stod(s));
  };
  Row r;
  size_t k = 1;
  for (size_t q = 0; q < vars; ++q) r.values.push_back(std::stod(f[k++]));
  for (size_t i = 0; i < objects; ++i) r.timeToTarget.push_back(opt(f[k++]));
  r.maxTimeToTarget = opt(f[k++]);
  r.clearancePoint = std::stod(f[k++]);
  r.clearanceSolid = std::stod(f[k++]);
  r.collisionFree = f[k++] == "true";
  r.pathLength = std::stod(f[k++]);
  r.maxControl = std::stod(f[k++]);
  r.monotone = f[k++] == "true";
  r.completed = f[k++] == "true";
  return r;
}

}  // namespace

SweepVariable parseVary(const std::string& text, const Scenario& sc) {
  const size_t eq = text.find('=');
  auto bad = [&](const std::string& why) { return UsageError("--vary " + text, why); };
  if (eq == std::string::npos || eq == 0) throw bad("expected NAME=V1,V2,...");
  SweepVariable v{text.substr(0, eq), {}};
  const std::string& name = v.name;
  bool convergence = false;
  if (name == "alpha" || name == "beta") {
  } else if (name.rfind("convergence:", 0) == 0) {
    convergence = true;
    if (objectIndex(sc, name.substr(12)) < 0)
      throw bad("\"" + name.substr(12) + "\" names no object");
  } else if (name.rfind("alpha:", 0) == 0 || name.rfind("beta:", 0) == 0) {
    const std::string pair = name.substr(name.find(':') + 1);
    const size_t slash = pair.find('/');
    if (slash == std::string::npos)
      throw bad("expected " + name.substr(0, name.find(':')) + ":OBJECT/AVOID");
    if (objectIndex(sc, pair.substr(0, slash)) < 0)
      throw bad("\"" + pair.substr(0, slash) + "\" names no object");
  } else {
    throw bad("expected alpha, beta, convergence:OBJECT, alpha:OBJECT/AVOID or beta:OBJECT/OBJECT");
  }
  std::stringstream list(text.substr(eq + 1));
  std::string item;
  while (std::getline(list, item, ',')) {
    double x = 0;
    const auto res = std::from_chars(item.data(), item.data() + item.size(), x);
    if (res.ec != std::errc() || res.ptr != item.data() + item.size() || !std::isfinite(x)) {
      throw bad("expected numbers separated by commas, got \"" + item + "\"");
    }
    if (convergence ? !(x > 0) : !(x >= 0)) {
      throw bad(std::string("expected values ") + (convergence ? "> 0" : ">= 0") + ", got " + item);
    }
    v.values.push_back(x);
  }
  if (v.values.empty()) throw bad("expected at least one value");
  return v;
}

Scenario sweepScenario(const Scenario& base, const std::vector<SweepVariable>& vars,
                       long long index, std::vector<double>* values) {
  Scenario sc = base;
  std::vector<long long> digit(vars.size());
  for (size_t q = vars.size(); q-- > 0;) {
    const long long size = static_cast<long long>(vars[q].values.size());
    digit[q] = index % size;
    index /= size;
  }
  if (values) values->clear();
  for (size_t q = 0; q < vars.size(); ++q) {
    const double x = vars[q].values[digit[q]];
    if (values) values->push_back(x);
    const std::string& name = vars[q].name;
    if (name == "alpha") {
      sc.alpha = x;
    } else if (name == "beta") {
      sc.beta = x;
    } else if (name.rfind("convergence:", 0) == 0) {
      sc.objects[objectIndex(sc, name.substr(12))].convergence = Eigen::Vector3d::Constant(x);
    } else {
      const bool alpha = name.rfind("alpha:", 0) == 0;
      const std::string pair = name.substr(name.find(':') + 1);
      const size_t slash = pair.find('/');
      PairOverride po{alpha ? PairOverride::Parameter::Alpha : PairOverride::Parameter::Beta,
                      pair.substr(0, slash), pair.substr(slash + 1), x};
      sc.pairs.push_back(po);
    }
  }
  return sc;
}

SweepResult runSweep(const Scenario& base, const SweepOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  SweepResult res;
  res.runs = 1;
  for (const SweepVariable& v : opt.vars) res.runs *= static_cast<long long>(v.values.size());
  // Every combination must compile (names, D(L)) before any runs.
  for (long long k = 0; k < res.runs; ++k) {
    std::vector<double> values;
    const Scenario sc = sweepScenario(base, opt.vars, k, &values);
    try {
      Model check(sc);
    } catch (const ScenarioError& e) {
      std::string combo;
      for (size_t q = 0; q < values.size(); ++q)
        combo += (q ? ", " : "") + opt.vars[q].name + " = " + number(values[q]);
      throw UsageError("--vary",
                       "the run with " + combo + " cannot start: " + e.inFile(opt.file).what());
    }
  }
  prepareOutputDir(opt.out);
  const std::filesystem::path csv = opt.out / "sweep.csv";
  const std::string head = csvLine(header(base, opt.vars));
  std::map<long long, std::string> lines = previousRows(csv, head, base, opt.vars);
  res.resumed = static_cast<long long>(lines.size());
  std::map<long long, Row> rows;
  for (const auto& [run, line] : lines)
    rows[run] = parseRow(line, opt.vars.size(), base.objects.size());

  std::vector<long long> todo;
  for (long long k = 0; k < res.runs; ++k) {
    if (!lines.count(k)) todo.push_back(k);
  }
  std::mutex m;
  size_t next = 0;
  std::exception_ptr failure;  // the first error of any run or write: the sweep stops on it
  Progress progress("sweep", res.runs, "runs", opt.quiet);
  auto write = [&] {
    std::string text = head;
    for (const auto& [run, line] : lines) text += line;
    writeFileAtomic(csv, text);
  };
  auto worker = [&] {
    for (;;) {
      long long k;
      {
        std::lock_guard lock(m);
        if (next >= todo.size() || failure || (opt.stop && *opt.stop)) return;
        k = todo[next++];
      }
      try {
        std::vector<double> values;
        const Scenario sc = sweepScenario(base, opt.vars, k, &values);
        Row r = runOne(sc, opt.file, values, opt.bulletEngine);
        std::lock_guard lock(m);
        lines[k] = csvLine(cells(k, r));
        rows[k] = std::move(r);
        ++res.done;
        write();
        progress.update(static_cast<long long>(lines.size()));
      } catch (...) {
        std::lock_guard lock(m);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(resolveThreads(opt.jobs),
                                             static_cast<int>(std::max<size_t>(1, todo.size()))));
  {
    std::vector<std::jthread> pool;
    for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
    worker();
  }
  progress.finish();
  if (failure) std::rethrow_exception(failure);
  write();
  res.interrupted = static_cast<long long>(lines.size()) < res.runs;
  if (opt.plots && !res.interrupted) writeSweepPlots(opt.out / "plots", base, opt.vars, rows);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // What this sweep holds and whether it is whole; an interrupted one says so, and is resumed by
  // the same command.
  SweepSummary summary{base.name,
                       opt.bulletEngine ? "bullet" : "rk4",
                       {},
                       res.runs,
                       static_cast<long long>(lines.size()),
                       res.done,
                       res.resumed,
                       res.interrupted,
                       res.seconds};
  for (const SweepVariable& v : opt.vars) summary.vary.emplace_back(v.name, v.values);
  writeFileAtomic(opt.out / "report.json", sweepReportJson(summary));
  return res;
}

}  // namespace findpath
namespace findpath {

namespace {

struct SweepArgs {
  RunOptions run;
  std::vector<std::string> vary;
  std::string engine = "rk4";
  int jobs = 0;
};

int sweep(const SweepArgs& a) {
  const Scenario sc = loadScenarioWith(a.run);
  SweepOptions opt;
  opt.file = a.run.scenario;
  for (const std::string& v : a.vary) opt.vars.push_back(parseVary(v, sc));
  const Model model = compileModel(sc, a.run.scenario);
  EngineOptions eo;
  eo.judge = true;  // each run keeps its RK4 reference and its Bullet trajectory
  checkRun(model, eo, a.run.scenario, MemoryRemedy::Jobs, resolveThreads(a.jobs));
  opt.bulletEngine = a.engine == "bullet";
  opt.jobs = a.jobs;
  opt.out = outputDir(a.run.out, sc.name, "-sweep");
  opt.quiet = a.run.quiet;
  opt.plots = !a.run.noPlots;
  opt.stop = &stopFlag();
  catchStopSignals();
  const SweepResult r = runSweep(sc, opt);
  if (!a.run.quiet) {
    std::cout << sc.name << ": " << r.done << " runs in " << formatNumber(r.seconds, 3) << " s"
              << (r.resumed ? " (" + std::to_string(r.resumed) + " kept from before)"
                            : std::string())
              << ", " << r.runs << " in all; wrote " << (opt.out / "sweep.csv").string()
              << (opt.plots && !r.interrupted ? " and " + (opt.out / "plots").string() + "/"
                                              : std::string())
              << "\n";
  }
  if (r.interrupted) {
    std::cerr << "findpath: sweep interrupted: " << (r.resumed + r.done) << " of " << r.runs
              << " runs are in sweep.csv; run the same command again to resume\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

Command addSweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  SweepArgs& a = *args;
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "The parameter study of section VII: run every combination of the varied parameters, in "
      "parallel, and write sweep.csv and plots of each outcome against each parameter");
  addRunOptions(cmd, a.run);
  cmd->add_option(
         "--vary", a.vary,
         "NAME=V1,V2,... with NAME alpha, beta, convergence:OBJECT (rho = gamma = upsilon), "
         "alpha:OBJECT/AVOID or beta:OBJECT/OBJECT; repeat for a grid (the first varies slowest)")
      ->required();
  cmd->add_option("--engine", a.engine,
                  "rk4 (default) or bullet for the metrics; collision_free is always Bullet's")
      ->check(oneOf({"rk4", "bullet"}));
  cmd->add_option("--jobs", a.jobs,
                  "Runs in parallel (default 0: all cores); the CSV is the same for any value")
      ->check(atLeast(0.0));
  return {cmd, [args] { return sweep(*args); }};
}

}  // namespace findpath

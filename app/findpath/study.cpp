#include "study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include "findpath/core/format.hpp"
#include "findpath/core/palette.hpp"
#include "findpath/io/csv.hpp"
#include "findpath/io/results.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/media/plot.hpp"
#include "findpath/media/report_page.hpp"

namespace findpath {

namespace {

std::string number(double v) {
  return shortestNumber(v);
}

// One varied parameter appended to an identity's vary: "name=v1,v2,..." after a space.
void addVaried(std::string& vary, const std::string& name, const std::vector<double>& values) {
  vary += (vary.empty() ? "" : " ") + name + "=";
  for (size_t k = 0; k < values.size(); ++k) vary += (k ? "," : "") + number(values[k]);
}

int objectIndex(const Scenario& sc, const std::string& name) {
  for (size_t i = 0; i < sc.objects.size(); ++i) {
    if (sc.objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool perObject(const Scenario& sc) {
  return static_cast<int>(sc.objects.size()) <= kObjectsShownOneByOne;
}

// The study's rows, columns after the parameters and the per-object times.
const char* kOutcomes[] = {"max_time_to_target",
                           "min_clearance_point",
                           "min_clearance_solid",
                           "collision_free",
                           "path_length",
                           "max_control",
                           "liapunov_monotone",
                           "completed",
                           "all_arrived",
                           "arrived",
                           "stalled",
                           "makespan",
                           "flowtime",
                           "max_speed",
                           "max_acceleration",
                           "limits_held",
                           "saturated"};
constexpr size_t kOutcomeCount = sizeof(kOutcomes) / sizeof(kOutcomes[0]);

std::uint64_t fnv1a(const void* data, size_t size, std::uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < size; ++k) h = (h ^ p[k]) * 0x100000001b3ULL;
  return h;
}

std::string hex(std::uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

std::vector<std::string> splitCells(const std::string& line) {
  return csvCells(!line.empty() && line.back() == '\n' ? line.substr(0, line.size() - 1) : line);
}

namespace {

// A name as --vary writes it: itself, or in double quotes with "" for a quote (for a name that
// holds a '/' where it would be ambiguous).
std::string unquoted(const std::string& s) {
  if (s.size() < 2 || s.front() != '"' || s.back() != '"') return s;
  std::string out;
  for (size_t k = 1; k + 1 < s.size(); ++k) {
    out += s[k];
    if (s[k] == '"' && s[k + 1] == '"') ++k;
  }
  return out;
}

// What a pair's AVOID is to OBJECT i: empty if it may be avoided with this parameter, else why
// not.
std::string pairProblem(const Scenario& sc, int i, const std::string& avoid, bool alpha) {
  const int j = objectIndex(sc, avoid);
  int target = -1;
  for (size_t k = 0; k < sc.objects.size(); ++k) {
    if (sc.objects[k].target.name == avoid) target = static_cast<int>(k);
  }
  const bool obstacle = std::any_of(sc.obstacles.begin(), sc.obstacles.end(),
                                    [&](const ObstacleSpec& o) { return o.name == avoid; });
  const std::string& object = sc.objects[i].name;
  if (alpha) {
    if (target == i) {
      return "\"" + avoid + "\" is " + object +
             "'s own target, which attracts it and cannot repel it";
    }
    if (target >= 0 || obstacle) return {};
    if (j >= 0) {
      return "\"" + avoid +
             "\" is an object: alpha:OBJECT/AVOID takes a target or an obstacle "
             "(beta:" +
             object + "/" + avoid + " for an object)";
    }
    return "\"" + avoid + "\" names no target or obstacle of the scenario";
  }
  if (j == i) return "an object cannot avoid itself";
  if (j >= 0) return {};
  if (target >= 0 || obstacle) {
    return "\"" + avoid + "\" is " + (obstacle ? "an obstacle" : "a target") +
           ": beta:OBJECT/OBJECT takes two objects (alpha:" + object + "/" + avoid +
           " for a target or an obstacle)";
  }
  return "\"" + avoid + "\" names no object of the scenario";
}

}  // namespace

const std::vector<TunableParameter>& tunableParameters() {
  static const std::vector<TunableParameter> table = {
      {ParameterRef::Alpha, "alpha",
       "alpha_ij of eq. 3 for every object and obstacle or other target"},
      {ParameterRef::Beta, "beta", "beta_ij of eq. 3 for every pair of objects"},
      {ParameterRef::Gyroscopic, "gyroscopic", "the gain of gyroscopic steering"},
      {ParameterRef::Convergence, "convergence:OBJECT", "rho = gamma = upsilon of one object"},
      {ParameterRef::PairAlpha, "alpha:OBJECT/AVOID",
       "alpha_ij of one object for one target or obstacle"},
      {ParameterRef::PairBeta, "beta:OBJECT/OBJECT", "beta_ij of one pair of objects"},
      {ParameterRef::MaxSpeed, "max_speed",
       "the scenario's top speed of every object without one of its own"},
      {ParameterRef::MaxAcceleration, "max_acceleration",
       "the scenario's largest acceleration of every object without one of its own"},
  };
  return table;
}

std::string parameterForms(bool withMeanings) {
  const auto& table = tunableParameters();
  std::string out;
  for (size_t k = 0; k < table.size(); ++k) {
    if (k > 0) out += k + 1 == table.size() ? " or " : ", ";
    out += table[k].form;
    if (withMeanings) out += std::string(" (") + table[k].meaning + ")";
  }
  return out;
}

std::optional<double> parameterValue(const Scenario& sc, const ParameterRef& p) {
  switch (p.kind) {
    case ParameterRef::Alpha:
      return sc.alpha;
    case ParameterRef::Beta:
      return sc.beta;
    case ParameterRef::Gyroscopic:
      return sc.gyroscopic;
    case ParameterRef::Convergence: {
      const Eigen::Vector3d& c = sc.objects[p.object].convergence;
      if (c.minCoeff() == c.maxCoeff()) return c(0);
      return std::nullopt;
    }
    case ParameterRef::MaxSpeed:
      return sc.maxSpeed > 0.0 ? std::optional(sc.maxSpeed) : std::nullopt;
    case ParameterRef::MaxAcceleration:
      return sc.maxAcceleration > 0.0 ? std::optional(sc.maxAcceleration) : std::nullopt;
    case ParameterRef::PairAlpha:
    case ParameterRef::PairBeta:
      break;
  }
  return std::nullopt;
}

ParameterRef resolveParameter(const std::string& name, const Scenario& sc,
                              const std::string& option) {
  // The table's form whose word before ':' is the name's, with a ':' where the name has one.
  const size_t colon = name.find(':');
  const std::string word = name.substr(0, colon),
                    rest = colon == std::string::npos ? std::string() : name.substr(colon + 1);
  const TunableParameter* entry = nullptr;
  for (const TunableParameter& t : tunableParameters()) {
    const std::string form = t.form;
    const size_t c = form.find(':');
    if ((c == std::string::npos) == (colon == std::string::npos) && form.substr(0, c) == word) {
      entry = &t;
    }
  }
  if (entry == nullptr) throw UsageError(option, "expected " + parameterForms());
  ParameterRef p;
  p.kind = entry->kind;
  if (colon == std::string::npos) return p;
  if (p.kind == ParameterRef::Convergence) {
    p.object = objectIndex(sc, unquoted(rest));
    if (p.object < 0) {
      throw UsageError(option, "\"" + unquoted(rest) + "\" names no object of the scenario");
    }
    return p;
  }
  // A pair: alpha:OBJECT/AVOID or beta:OBJECT/OBJECT.
  const bool alpha = p.kind == ParameterRef::PairAlpha;
  // Names may hold '/' too: the pair is the split at a '/' that leaves an object on the left
  // and what it may avoid on the right.
  std::vector<std::pair<int, std::string>> fits;
  std::string problem;
  for (size_t slash = rest.find('/'); slash != std::string::npos;
       slash = rest.find('/', slash + 1)) {
    const int i = objectIndex(sc, unquoted(rest.substr(0, slash)));
    if (i < 0) continue;
    const std::string avoid = unquoted(rest.substr(slash + 1));
    const std::string why = pairProblem(sc, i, avoid, alpha);
    if (why.empty()) {
      fits.emplace_back(i, avoid);
    } else if (problem.empty()) {
      problem = why;
    }
  }
  if (fits.size() == 1) {
    p.object = fits[0].first;
    p.avoid = fits[0].second;
    return p;
  }
  const std::string form = entry->form;
  if (fits.size() > 1) {
    std::string pairs;
    for (const auto& [i, avoid] : fits) {
      pairs += (pairs.empty() ? "" : " or ") +
               ("\"" + sc.objects[i].name + "\" avoiding \"" + avoid + "\"");
    }
    throw UsageError(option, "names " + pairs + "; expected " + form +
                                 " with the names in double quotes where a name holds '/'");
  }
  if (!problem.empty()) throw UsageError(option, problem);
  if (rest.find('/') == std::string::npos) throw UsageError(option, "expected " + form);
  throw UsageError(option, "\"" + unquoted(rest.substr(0, rest.find('/'))) +
                               "\" names no object of the scenario (expected " + form + ")");
}

std::pair<double, bool> parameterDomain(const std::string& name, const Scenario& sc,
                                        const std::string& option) {
  const ParameterRef p = resolveParameter(name, sc, option);
  if (p.kind == ParameterRef::MaxAcceleration) {
    const bool everyTop =
        sc.maxSpeed > 0.0 || (!sc.objects.empty() &&
                              std::all_of(sc.objects.begin(), sc.objects.end(),
                                          [](const ObjectSpec& o) { return o.maxSpeed > 0.0; }));
    if (!everyTop) {
      throw UsageError(option,
                       "the scenario sets no max_speed, and an acceleration limit needs a top "
                       "speed (docs/vehicle-limits.md): set max_speed in the scenario");
    }
  }
  const bool positive = p.kind == ParameterRef::Convergence || p.kind == ParameterRef::MaxSpeed ||
                        p.kind == ParameterRef::MaxAcceleration;
  return {0.0, positive};
}

std::string parameterColumn(const std::string& name) {
  const bool outcome = std::any_of(std::begin(kOutcomes), std::end(kOutcomes),
                                   [&](const char* c) { return name == c; });
  return outcome ? "limit:" + name : name;
}

void applyParameter(Scenario& sc, const std::string& name, double x) {
  const ParameterRef p = resolveParameter(name, sc, "--vary " + name);
  switch (p.kind) {
    case ParameterRef::Alpha:
      sc.alpha = x;
      break;
    case ParameterRef::Beta:
      sc.beta = x;
      break;
    case ParameterRef::Gyroscopic:
      sc.gyroscopic = x;
      break;
    case ParameterRef::MaxSpeed:
      sc.maxSpeed = x;
      break;
    case ParameterRef::MaxAcceleration:
      sc.maxAcceleration = x;
      break;
    case ParameterRef::Convergence:
      sc.objects[p.object].convergence = Eigen::Vector3d::Constant(x);
      break;
    case ParameterRef::PairAlpha:
    case ParameterRef::PairBeta:
      sc.pairs.push_back({p.kind == ParameterRef::PairAlpha ? PairOverride::Parameter::Alpha
                                                            : PairOverride::Parameter::Beta,
                          sc.objects[p.object].name, p.avoid, x});
      break;
  }
}

SweepVariable parseVary(const std::string& text, const Scenario& sc) {
  // Values never hold '=', names may: NAME ends at the last one.
  const size_t eq = text.rfind('=');
  const std::string option = "--vary " + text;
  if (eq == std::string::npos || eq == 0) {
    throw UsageError(option, "expected NAME=V1,V2,... or NAME=START..STOP[..STEP]");
  }
  SweepVariable v{text.substr(0, eq), {}};
  const auto [lo, strict] = parameterDomain(v.name, sc, option);
  auto value = [&](const std::string& item, const std::string& whole) {
    const std::optional<double> x = decimalNumber(item);
    if (!x) {
      throw UsageError(option,
                       "expected numbers separated by commas, or a range START..STOP[..STEP], "
                       "got \"" +
                           whole + "\"");
    }
    return *x;
  };
  std::stringstream list(text.substr(eq + 1));
  std::string item;
  while (std::getline(list, item, ',')) {
    std::vector<double> got;
    const size_t dots = item.find("..");
    if (dots == std::string::npos) {
      got.push_back(value(item, item));
    } else {
      // START..STOP in steps of 1, or of STEP: START, START + STEP, ... up to STOP.
      const std::string rest = item.substr(dots + 2);
      const size_t more = rest.find("..");
      const double start = value(item.substr(0, dots), item);
      const double stop = value(rest.substr(0, more), item);
      const double step = more == std::string::npos ? 1.0 : value(rest.substr(more + 2), item);
      if (!(step > 0.0) || !(stop >= start)) {
        throw UsageError(option,
                         "expected a range START..STOP[..STEP] with START <= STOP and "
                         "STEP > 0, got \"" +
                             item + "\"");
      }
      const double count = std::floor((stop - start) / step * (1.0 + 1e-12) + 1e-9) + 1.0;
      if (!(count <= kMostValues)) {
        throw UsageError(option, "\"" + item + "\" has " + formatNumber(count, 3) +
                                     " values; expected at most " + std::to_string(kMostValues) +
                                     " a parameter");
      }
      for (long long k = 0; k < static_cast<long long>(count); ++k) {
        // Rounded to 15 digits: 0..1..0.1 gives 0.3, not 0.30000000000000004.
        got.push_back(std::stod(formatNumber(start + static_cast<double>(k) * step, 15)));
      }
    }
    for (double x : got) {
      if (strict ? !(x > lo) : !(x >= lo)) {
        throw UsageError(option, std::string("expected values ") + (strict ? "> " : ">= ") +
                                     number(lo) + ", got " + number(x));
      }
      v.values.push_back(x);
    }
  }
  if (v.values.empty()) throw UsageError(option, "expected at least one value");
  return v;
}

StudyGrid::StudyGrid(Scenario base, std::vector<SweepVariable> vars)
    : base_(std::move(base)), vars_(std::move(vars)) {
  std::set<std::string> seen;
  for (const SweepVariable& v : vars_) {
    if (!seen.insert(v.name).second) {
      throw UsageError("--vary " + v.name,
                       "the parameter is varied twice; expected it once, "
                       "with all its values");
    }
    const auto size = static_cast<long long>(v.values.size());
    if (runs_ > std::numeric_limits<long long>::max() / size) {
      throw UsageError("--vary " + v.name,
                       "the grid would have more than " +
                           std::to_string(std::numeric_limits<long long>::max()) +
                           " runs; expected fewer values");
    }
    runs_ *= size;
  }
}

std::vector<double> StudyGrid::values(long long run) const {
  std::vector<double> out(vars_.size());
  for (size_t q = vars_.size(); q-- > 0;) {
    const long long size = static_cast<long long>(vars_[q].values.size());
    out[q] = vars_[q].values[run % size];
    run /= size;
  }
  return out;
}

Scenario StudyGrid::scenario(long long run) const {
  Scenario sc = base_;
  const std::vector<double> v = values(run);
  for (size_t q = 0; q < vars_.size(); ++q) applyParameter(sc, vars_[q].name, v[q]);
  return sc;
}

std::string StudyIdentity::fingerprint() const {
  const std::string all =
      contentHash + "|" + engine + "|" + controller + "|" + avoidance + "|" + vary + "|" + version;
  return hex(fnv1a(all.data(), all.size()));
}

std::string StudyIdentity::differences(const StudyIdentity& e) const {
  std::vector<std::string> d;
  if (scenario != e.scenario)
    d.push_back("the scenario was " + e.scenario + " and is " + scenario + " now");
  if (contentHash != e.contentHash) d.push_back("the scenario's content changed");
  if (engine != e.engine) d.push_back("--engine was " + e.engine + " and is " + engine + " now");
  if (controller != e.controller)
    d.push_back("the controller was " + e.controller + " and is " + controller + " now");
  if (avoidance != e.avoidance)
    d.push_back("the avoidance was " + e.avoidance + " and is " + avoidance + " now");
  if (vary != e.vary) d.push_back("--vary was " + e.vary + " and is " + vary + " now");
  if (version != e.version)
    d.push_back("findpath was " + e.version + " and is " + version + " now");
  std::string out;
  for (size_t k = 0; k < d.size(); ++k) out += (k ? "; " : "") + d[k];
  return out;
}

StudyIdentity identityOf(const SweepSummary& s) {
  StudyIdentity id{.scenario = s.scenario,
                   .contentHash = s.contentHash,
                   .engine = s.engine,
                   .controller = s.controller,
                   .avoidance = s.avoidance,
                   .vary = {},
                   .version = s.version};
  for (const auto& [name, values] : s.vary) addVaried(id.vary, name, values);
  return id;
}

StudyIdentity identify(const StudyGrid& grid, EngineKind engine) {
  const Scenario& sc = grid.base();
  StudyIdentity id;
  id.scenario = sc.name;
  // The file as findpath reads it (overrides applied), and the meshes' geometry, which the file
  // only names.
  const std::string text = scenarioToJson(sc);
  std::uint64_t h = fnv1a(text.data(), text.size());
  for (const ObstacleSpec& ob : sc.obstacles) {
    h = fnv1a(ob.mesh.vertices.data(), sizeof(double) * ob.mesh.vertices.size(), h);
    h = fnv1a(ob.mesh.triangles.data(), sizeof(int) * ob.mesh.triangles.size(), h);
  }
  id.contentHash = hex(h);
  id.engine = toString(engine);
  id.controller = toString(sc.controller);
  id.avoidance = toString(sc.avoidance);
  for (const SweepVariable& v : grid.vars()) addVaried(id.vary, v.name, v.values);
  id.version = FINDPATH_VERSION;
  return id;
}

StudyRow runStudy(const StudyGrid& grid, long long k, const std::string& file, EngineKind engine,
                  const std::atomic<bool>* stop) {
  const Model model = compileModel(grid.scenario(k), file);
  EngineOptions eo;
  eo.engine = engine;
  eo.judge = true;  // collision_free is always Bullet's
  eo.clearanceQueries = false;
  eo.loop.stop = stop;
  const RunResult run = runEngines(model, eo, nullptr);
  if (run.interrupted) throw RunInterrupted();
  const Report& rep = run.report;
  // Times as report.json gives them: on the step grid as the grid reads.
  auto time = [&](std::optional<double> t) {
    return t ? std::optional(onStepGrid(*t, model.step())) : std::nullopt;
  };
  StudyRow r;
  r.values = grid.values(k);
  r.maxTimeToTarget = 0.0;
  const bool each = perObject(grid.base());
  for (const ObjectResult& o : rep.objects) {
    if (each) r.timeToTarget.push_back(time(o.timeToTarget));
    if (!o.timeToTarget) r.maxTimeToTarget.reset();
    if (r.maxTimeToTarget) r.maxTimeToTarget = std::max(*r.maxTimeToTarget, *time(o.timeToTarget));
    r.pathLength += o.pathLength;
    r.maxControl = std::max(r.maxControl, o.maxControl);
    r.maxSpeed = std::max(r.maxSpeed, o.maxSpeed);
    r.arrived += o.arrived;
    r.stalled += o.stalled.has_value();
  }
  r.clearancePoint = rep.pointClearance.value;
  r.clearanceSolid = rep.solidClearance.value;
  r.collisionFree = run.validation->collisionFree();
  r.monotone = rep.liapunov.monotone;
  r.completed = run.failure.empty() && run.validation->failure.empty();
  r.allArrived = rep.allArrived;
  r.makespan = time(rep.makespan);
  r.flowtime = time(rep.flowtime);
  r.limitsHeld = rep.limits.held;
  r.saturated = rep.limits.saturatedObjectSteps;
  return r;
}

std::string studyHeader(const StudyGrid& grid) {
  std::string h = "run";
  for (const SweepVariable& v : grid.vars()) h += "," + csvField(parameterColumn(v.name));
  if (perObject(grid.base())) {
    for (const ObjectSpec& o : grid.base().objects) h += "," + csvField("time_to_target:" + o.name);
  }
  for (const char* c : kOutcomes) h += std::string(",") + c;
  return h + "\n";
}

std::string studyLine(long long run, const StudyRow& r) {
  auto opt = [](const std::optional<double>& v) { return v ? number(*v) : std::string(); };
  auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  std::string line = std::to_string(run);
  for (double v : r.values) line += "," + number(v);
  for (const auto& t : r.timeToTarget) line += "," + opt(t);
  line += "," + opt(r.maxTimeToTarget) + "," + number(r.clearancePoint) + "," +
          number(r.clearanceSolid) + "," + flag(r.collisionFree) + "," + number(r.pathLength) +
          "," + number(r.maxControl) + "," + flag(r.monotone) + "," + flag(r.completed) + "," +
          flag(r.allArrived) + "," + std::to_string(r.arrived) + "," + std::to_string(r.stalled) +
          "," + opt(r.makespan) + "," + opt(r.flowtime) + "," + number(r.maxSpeed) + "," +
          number(r.maxControl) + "," + flag(r.limitsHeld) + "," + std::to_string(r.saturated);
  return line + "\n";
}

long long runOfLine(const std::string& line) {
  return std::stoll(line.substr(0, line.find(',')));
}

StudyRow parseStudyLine(const std::string& line, const StudyGrid& grid) {
  std::vector<std::string> f = splitCells(line);
  const size_t objects = perObject(grid.base()) ? grid.base().objects.size() : 0;
  const size_t vars = grid.vars().size();
  if (f.size() != 1 + vars + objects + kOutcomeCount) {
    throw std::invalid_argument("expected " + std::to_string(1 + vars + objects + kOutcomeCount) +
                                " cells, got " + std::to_string(f.size()));
  }
  auto opt = [](const std::string& s) {
    return s.empty() ? std::nullopt : std::optional(std::stod(s));
  };
  StudyRow r;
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
  r.allArrived = f[k++] == "true";
  r.arrived = std::stoi(f[k++]);
  r.stalled = std::stoi(f[k++]);
  r.makespan = opt(f[k++]);
  r.flowtime = opt(f[k++]);
  r.maxSpeed = std::stod(f[k++]);
  ++k;  // max_acceleration: max_control again
  r.limitsHeld = f[k++] == "true";
  r.saturated = std::stoll(f[k++]);
  return r;
}

std::string Shard::text() const {
  return whole() ? std::string() : std::to_string(index) + "/" + std::to_string(count);
}

std::string Shard::folder() const {
  return "shard-" + std::to_string(index) + "-of-" + std::to_string(count);
}

long long shardRuns(const Shard& shard, long long runs) {
  if (shard.whole()) return runs;
  return runs / shard.count + (shard.index < runs % shard.count ? 1 : 0);
}

namespace {

long long wholeNumber(const std::string& s, const std::string& option, const std::string& what) {
  size_t used = 0;
  long long v = -1;
  try {
    v = std::stoll(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size() || v < 0)
    throw UsageError(option, "expected " + what + " (a whole number >= 0), got \"" + s + "\"");
  return v;
}

std::string environment(const char* name, const std::string& option, const std::string& why) {
  const char* v = std::getenv(name);
  if (!v || !*v) throw UsageError(option, std::string(name) + " is not set: " + why);
  return v;
}

}  // namespace

Shard parseShard(const std::string& text) {
  const std::string option = "--shard " + text;
  Shard s;
  if (text == "slurm") {
    const std::string why = "not inside a Slurm array job (sbatch --array)";
    const long long id =
        wholeNumber(environment("SLURM_ARRAY_TASK_ID", option, why), option, "SLURM_ARRAY_TASK_ID");
    const long long lo = wholeNumber(environment("SLURM_ARRAY_TASK_MIN", option, why), option,
                                     "SLURM_ARRAY_TASK_MIN");
    s.count = wholeNumber(environment("SLURM_ARRAY_TASK_COUNT", option, why), option,
                          "SLURM_ARRAY_TASK_COUNT");
    // A stepped array (--array=0-8:2) numbers its tasks MIN, MIN + STEP, ...: shard I is the
    // I-th. Ids not evenly spaced (a list such as 1,5,7) would leave runs to no shard.
    const char* stepText = std::getenv("SLURM_ARRAY_TASK_STEP");
    const long long step =
        stepText && *stepText ? wholeNumber(stepText, option, "SLURM_ARRAY_TASK_STEP") : 1;
    if (step < 1) throw UsageError(option, "SLURM_ARRAY_TASK_STEP is 0; expected a step >= 1");
    if (id < lo || (id - lo) % step != 0) {
      throw UsageError(option, "SLURM_ARRAY_TASK_ID " + std::to_string(id) +
                                   " is not a task of the array (from SLURM_ARRAY_TASK_MIN " +
                                   std::to_string(lo) + " in steps of " + std::to_string(step) +
                                   "); expected the variables Slurm sets for an array task");
    }
    s.index = (id - lo) / step;
    if (const char* maxText = std::getenv("SLURM_ARRAY_TASK_MAX"); maxText && *maxText) {
      const long long hi = wholeNumber(maxText, option, "SLURM_ARRAY_TASK_MAX");
      if (s.count > 0 && (hi < lo || (hi - lo) % step != 0 || (hi - lo) / step + 1 != s.count))
        throw UsageError(option,
                         "the array's " + std::to_string(s.count) + " task ids from " +
                             std::to_string(lo) + " to " + std::to_string(hi) +
                             " are not evenly spaced; expected --array=A-B or A-B:STEP, not a "
                             "list");
    }
  } else if (text.rfind("k8s/", 0) == 0) {
    s.count = wholeNumber(text.substr(4), option, "the job's completions N in k8s/N");
    s.index = wholeNumber(
        environment("JOB_COMPLETION_INDEX", option, "not inside a Kubernetes Indexed Job"), option,
        "JOB_COMPLETION_INDEX");
  } else {
    const size_t slash = text.find('/');
    if (slash == std::string::npos)
      throw UsageError(option, "expected I/N (shard I of N, I from 0), slurm or k8s/N");
    s.index = wholeNumber(text.substr(0, slash), option, "I in I/N");
    s.count = wholeNumber(text.substr(slash + 1), option, "N in I/N");
  }
  if (s.count < 1)
    throw UsageError(option, "expected at least 1 shard, got " + std::to_string(s.count));
  if (s.index < 0 || s.index >= s.count) {
    throw UsageError(option, "expected a shard from 0 to " + std::to_string(s.count - 1) + " of " +
                                 std::to_string(s.count) + ", got " + std::to_string(s.index));
  }
  return s;
}

std::map<long long, std::string> readStudyRows(const std::filesystem::path& csv,
                                               const StudyGrid& grid, const Shard& shard) {
  std::ifstream in(csv, std::ios::binary);
  const std::string text(std::istreambuf_iterator<char>(in), {});
  std::map<long long, std::string> rows;
  size_t at = 0;
  for (long long number = 1; at < text.size(); ++number) {
    const size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end == std::string::npos ? end : end - at);
    at = end == std::string::npos ? text.size() : end + 1;
    auto bad = [&](const std::string& what) {
      return std::invalid_argument("line " + std::to_string(number) + " " + what);
    };
    // findpath ends every line it writes: one without an end was cut short.
    if (end == std::string::npos) throw bad("is cut short (it has no end of line)");
    if (number == 1) {
      if (line + "\n" != studyHeader(grid)) throw bad("is not this sweep's header");
      continue;
    }
    long long run = -1;
    StudyRow r;
    try {
      run = runOfLine(line);
      r = parseStudyLine(line, grid);
    } catch (const std::invalid_argument& e) {
      throw bad("is not a row findpath writes (" +
                std::string(run < 0 ? "its run number is not a number"
                            : std::string(e.what()).rfind("expected", 0) == 0
                                ? e.what()
                                : "a cell is not a number") +
                ")");
    } catch (const std::out_of_range&) {
      throw bad("is not a row findpath writes (a number out of range)");
    }
    if (run < 0 || run >= grid.runs() || r.values != grid.values(run)) {
      throw bad("holds run " + std::to_string(run) + ", which is not of this sweep's grid");
    }
    if (!shard.owns(run)) {
      throw bad("holds run " + std::to_string(run) + ", which is not shard " + shard.text() + "'s");
    }
    if (!rows.emplace(run, line + "\n").second) {
      throw bad("holds run " + std::to_string(run) + " a second time");
    }
  }
  if (text.empty()) throw std::invalid_argument("is empty; expected at least its header");
  return rows;
}

void absolutePaths(Scenario& sc, const std::filesystem::path& scenarioDir) {
  auto fix = [&](std::string& f) {
    if (!f.empty() && std::filesystem::path(f).is_relative())
      f = std::filesystem::absolute(scenarioDir / f).lexically_normal().string();
  };
  for (ObjectSpec& o : sc.objects) fix(o.modelFile);
  for (ObstacleSpec& o : sc.obstacles) fix(o.meshFile);
}

StudyFolder::StudyFolder(std::filesystem::path dir, const StudyGrid& grid, StudyIdentity identity,
                         Shard shard)
    : dir_(std::move(dir)), grid_(grid), identity_(std::move(identity)), shard_(shard) {}

std::map<long long, std::string> StudyFolder::resume(bool restart) const {
  std::map<long long, std::string> rows;
  const std::filesystem::path csv = dir_ / "sweep.csv";
  auto refuse = [&](const std::string& why) {
    return OutputError(dir_.string() + ": holds " + why +
                       "; run with --restart to start afresh, or choose another --out");
  };
  // Another command's report where the sweep's goes (simulate into the sweep's folder, say):
  // --restart replaces it, as it says; else the folder is not silently taken over.
  std::optional<SweepSummary> before;
  try {
    before = readSweepReport(dir_ / "report.json");
  } catch (const OutputError&) {
    if (!restart) throw refuse("a report.json that is not a sweep's (another command's run?)");
    // Restarted there: the run's files go with its report, none left beside the sweep's.
    prepareRunFolder(dir_, true);
    return rows;
  }
  if (!std::filesystem::exists(csv)) return rows;
  if (!before) {
    if (restart) return rows;
    throw refuse("a sweep.csv without the report.json that says which sweep it belongs to");
  }
  const StudyIdentity was = identityOf(*before);
  const std::string changed = identity_.differences(was);
  if (!changed.empty()) {
    if (restart) return rows;
    throw refuse("a sweep of another set-up (" + changed + ")");
  }
  if (before->shard != shard_.text()) {
    // Never two shards' rows in one folder: a shard's folder is its own.
    throw OutputError(
        dir_.string() + ": holds " +
        (before->shard.empty() ? std::string("a whole sweep") : "shard " + before->shard) +
        " of this sweep, not " +
        (shard_.whole() ? std::string("the whole sweep") : "shard " + shard_.text()) +
        "; expected a folder of its own");
  }
  if (restart) return rows;
  try {
    return readStudyRows(csv, grid_, shard_);
  } catch (const std::invalid_argument& e) {
    throw refuse("a sweep.csv findpath did not write as it is: its " + std::string(e.what()));
  }
}

void StudyFolder::write(const std::map<long long, std::string>& lines) const {
  const long long expectedRows = shardRuns(shard_, grid_.runs());
  std::string text = studyHeader(grid_);
  for (const auto& [run, line] : lines) text += line;
  writeFileAtomic(dir_ / "sweep.csv", text);
  SweepSummary s;
  s.scenario = identity_.scenario;
  s.fingerprint = identity_.fingerprint();
  s.contentHash = identity_.contentHash;
  s.engine = identity_.engine;
  s.controller = identity_.controller;
  s.avoidance = identity_.avoidance;
  s.version = identity_.version;
  for (const SweepVariable& v : grid_.vars()) s.vary.emplace_back(v.name, v.values);
  s.runs = grid_.runs();
  s.rows = static_cast<long long>(lines.size());
  s.interrupted = s.rows < expectedRows;
  s.shard = shard_.text();
  writeFileAtomic(dir_ / "report.json", sweepReportJson(s));
  writeFileAtomic(dir_ / "scenario.json",
                  scenarioText_.empty() ? scenarioToJson(grid_.base()) : scenarioText_);
}

namespace {

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

std::vector<std::filesystem::path> writePlots(const std::filesystem::path& dir,
                                              const StudyGrid& grid,
                                              const std::map<long long, StudyRow>& rows) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> files;
  const Scenario& base = grid.base();
  const std::vector<SweepVariable>& vars = grid.vars();
  for (size_t p = 0; p < vars.size(); ++p) {
    // One line per combination of the other parameters (points where there are many).
    auto others = [&](const StudyRow& r) {
      std::string key;
      for (size_t q = 0; q < vars.size(); ++q) {
        if (q != p) key += (key.empty() ? "" : ", ") + vars[q].name + " = " + number(r.values[q]);
      }
      return key;
    };
    struct Outcome {
      std::string name, label;
      std::function<std::optional<double>(const StudyRow&)> get;
    };
    const std::vector<Outcome> outcomes = {
        {"max_time_to_target", "largest time to target (s)",
         [](const StudyRow& r) { return r.maxTimeToTarget; }},
        {"min_clearance_solid", "smallest clearance, surface to surface",
         [](const StudyRow& r) { return std::optional(r.clearanceSolid); }},
        {"path_length", "total path length",
         [](const StudyRow& r) { return std::optional(r.pathLength); }},
        {"max_control", "largest |u|",
         [](const StudyRow& r) { return std::optional(r.maxControl); }},
        {"stalled", "objects stalled",
         [](const StudyRow& r) { return std::optional<double>(r.stalled); }}};
    for (const Outcome& o : outcomes) {
      PlotSpec spec{o.name + "_vs_" + slug(vars[p].name),
                    base.name + ": " + o.label + " against " + vars[p].name,
                    vars[p].name,
                    {},
                    900,
                    540};
      PlotPanel panel(o.label, false);
      bool contact = false;
      for (const auto& [run, r] : rows) contact = contact || !r.collisionFree;
      if (o.name == "min_clearance_solid") panel.hlines.emplace_back(0.0, contact ? "contact" : "");
      std::map<std::string, PlotSeries> series;
      for (const auto& [run, r] : rows) {
        const auto v = o.get(r);
        if (!v || !std::isfinite(*v)) continue;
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
      files.push_back(dir / (spec.name + ".png"));
    }
    // Each object's time to target: the paper's point about the convergence parameters.
    if (vars.size() == 1 && perObject(base)) {
      PlotSpec spec{"time_to_target_vs_" + slug(vars[p].name),
                    base.name + ": time to target against " + vars[p].name,
                    vars[p].name,
                    {},
                    900,
                    540};
      PlotPanel panel("time to target (s)", false);
      for (size_t i = 0; i < base.objects.size(); ++i) {
        PlotSeries s{base.objects[i].name, objectHex(static_cast<int>(i)), {}, {}, false, true};
        for (const auto& [run, r] : rows) {
          if (r.timeToTarget[i]) s.x.push_back(r.values[p]), s.y.push_back(*r.timeToTarget[i]);
        }
        panel.series.push_back(std::move(s));
      }
      spec.panels.push_back(std::move(panel));
      writePlot(dir, spec);
      files.push_back(dir / (spec.name + ".png"));
    }
  }
  return files;
}

// Rows shown on the page: the first ones, the rest are in sweep.csv.
constexpr size_t kPageRows = 200;

}  // namespace

void StudyFolder::writeFigures(const std::map<long long, std::string>& lines) const {
  std::map<long long, StudyRow> rows;
  for (const auto& [run, line] : lines) rows[run] = parseStudyLine(line, grid_);
  PageContent page;
  page.title = grid_.base().name + " sweep";
  try {
    page.plots = writePlots(dir_ / "plots", grid_, rows);
  } catch (const MediaError& e) {
    page.notes.push_back(std::string("The plots were skipped: ") + e.what());
  }
  long long free = 0, home = 0, done = 0;
  for (const auto& [run, r] : rows)
    free += r.collisionFree, home += r.allArrived, done += r.completed;
  const long long n = static_cast<long long>(rows.size());
  page.verdict = std::to_string(n) + " runs: " + std::to_string(free) +
                 " collision-free (Bullet), " + std::to_string(home) + " with every object home, " +
                 std::to_string(done) + " completed";
  page.tone = free == n && home == n && done == n ? PageTone::Good : PageTone::Bad;
  page.facts = {{"engine (metrics)", identity_.engine},
                {"controller", identity_.controller},
                {"avoidance", identity_.avoidance},
                {"varied", identity_.vary},
                {"fingerprint", identity_.fingerprint()}};
  const std::string header = studyHeader(grid_);
  page.header = splitCells(header);
  for (const auto& [run, line] : lines) {
    if (page.rows.size() >= kPageRows) {
      page.notes.push_back("The table shows the first " + std::to_string(kPageRows) + " of " +
                           std::to_string(n) + " runs; sweep.csv holds them all.");
      break;
    }
    page.rows.push_back(splitCells(line));
  }
  page.tableTitle = "Runs";
  writeReportPage(dir_ / "index.html", page);
}

}  // namespace findpath

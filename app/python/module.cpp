// findpath._findpath: the Python front end's native half. Like the CLI it is a thin layer over
// findpath_pipeline (loadScenario, applyOverrides, compileModel, checkRun, runEngines,
// runReportJson, verdictOf, generateScenario): nothing here computes what the CLI computes
// otherwise. The package's Python half (app/python/findpath) adds the exception classes, the
// generate namespace and the docstrings' signatures.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli.hpp"
#include "findpath/core/format.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/core/step.hpp"
#include "findpath/core/thread_pool.hpp"
#include "findpath/io/output.hpp"
#include "findpath/physics/bullet_engine.hpp"
#include "findpath/io/scenario_json.hpp"
#include "findpath/platform/memory.hpp"
#include "generate.hpp"
#include "pipeline.hpp"
#include "progress.hpp"
#include "render.hpp"
#include "study.hpp"
#include "sweep.hpp"
#include "tune.hpp"
#include "verdict.hpp"

namespace py = pybind11;
namespace fp = findpath;
using namespace pybind11::literals;

namespace {

// A scenario as Python holds it: the scenario and the name of where it came from (a file, or
// "<dict>"), which every error about it names.
struct PyScenario {
  fp::Scenario scenario;
  std::string file;
  std::string dir;  // where its relative mesh paths are found (a file's folder, or base=)
};

// What a run leaves: the model it ran, the engines' result (its trajectory is what run.x and the
// others view), the report as report.json's text and the verdict. Shared by the Python Run and
// every array over its buffers.
struct RunState {
  std::unique_ptr<fp::Model> model;
  fp::RunResult run;
  std::string report;
  fp::Verdict verdict;
  std::string file;
};

// Sets one of the package's exception classes (findpath/_errors.py), with the CLI's message.
void raise(const char* cls, const std::string& message, py::dict attrs) {
  py::object type = py::module_::import("findpath._errors").attr(cls);
  py::object error = type(message, **attrs);
  PyErr_SetObject(type.ptr(), error.ptr());
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const fp::ScenarioError& e) {
    raise("ScenarioError", e.what(),
          py::dict(py::arg("file") = e.file(), py::arg("field") = e.field(),
                   py::arg("reason") = e.message()));
  } catch (const fp::UsageError& e) {
    // The option as the CLI spells it ("--sample-every", "--vary alpha=1") and as a keyword
    // ("sample_every", "vary").
    // A check of the bindings' own names the keyword ("count"); the option is then its CLI
    // spelling ("--count"), as everywhere.
    std::string keyword = e.option().substr(0, e.option().find(' '));
    while (!keyword.empty() && keyword[0] == '-') keyword.erase(0, 1);
    for (char& c : keyword) c = c == '-' ? '_' : c;
    std::string option = e.option();
    if (!option.empty() && option[0] != '-') {
      option = "--" + option;
      for (size_t k = 2; k < option.size() && option[k] != ' '; ++k)
        option[k] = option[k] == '_' ? '-' : option[k];
    }
    raise("UsageError", e.what(),
          py::dict(py::arg("option") = option, py::arg("keyword") = keyword));
  } catch (const fp::MemoryError& e) {
    raise("ResourceError", e.what(),
          py::dict(py::arg("file") = e.file(), py::arg("field") = e.field()));
  } catch (const fp::MemoryLimitError& e) {
    raise("ResourceError", e.what(), py::dict());
  } catch (const fp::OutputError& e) {
    raise("OutputError", e.what(), py::dict());
  }
}

std::string pathText(const py::object& path) {
  return py::str(py::module_::import("os").attr("fsdecode")(path));
}

PyScenario scenarioOf(const py::object& scenario) {
  if (py::isinstance<PyScenario>(scenario)) return scenario.cast<PyScenario>();
  const std::string file = pathText(scenario);
  py::gil_scoped_release release;
  return {fp::loadScenario(file), file, std::filesystem::path(file).parent_path().string()};
}

std::string word(const std::optional<std::string>& value, const char* keyword,
                 std::initializer_list<const char*> choices) {
  if (!value) return "";
  std::string list;
  size_t k = 0;
  for (const char* c : choices) {
    if (*value == c) return *value;
    list += std::string(k == 0 ? "" : k + 1 == choices.size() ? " or " : ", ") + c;
    ++k;
  }
  throw fp::UsageError(keyword, "expected " + list + ", got \"" + *value + "\"");
}

// Bullet's substep as --physics-step takes it: > 0 (None: 0, automatic).
double physicsStepOf(std::optional<double> step) {
  if (!step) return 0.0;
  if (!std::isfinite(*step) || !(*step > 0.0)) {
    throw fp::UsageError("physics_step",
                         "expected a number > 0, got " + fp::formatNumber(*step, 17));
  }
  return *step;
}

// A run's inputs, checked as the CLI's validators check the options.
struct RunRequest {
  fp::Scenario scenario;
  std::string file;
  std::string dir;  // PyScenario::dir
  fp::EngineOptions options;
  int threads = 0;
};

// threads= or jobs=: None or 0 (every core) up to what findpath allows.
int threadCountOf(std::optional<int> threads, const char* keyword) {
  if (threads && (*threads < 0 || *threads > fp::mostThreads())) {
    throw fp::UsageError(keyword, "expected a whole number in [0, " +
                                      std::to_string(fp::mostThreads()) + "], got " +
                                      std::to_string(*threads) +
                                      " (0 or None: every core; more threads than cores only "
                                      "slow a run)");
  }
  return threads.value_or(0);
}

RunRequest request(const py::object& scenario, const std::optional<std::string>& controller,
                   const std::optional<std::string>& avoidance, std::optional<int> threads,
                   int sampleEvery, const char* threadsKeyword = "threads") {
  RunRequest r;
  PyScenario s = scenarioOf(scenario);
  r.scenario = std::move(s.scenario);
  r.file = std::move(s.file);
  r.dir = std::move(s.dir);
  fp::applyOverrides(r.scenario, word(controller, "controller", {"gradient", "paper"}),
                     word(avoidance, "avoidance", {"point", "solid"}));
  r.threads = threadCountOf(threads, threadsKeyword);
  if (sampleEvery < 1) {
    throw fp::UsageError("sample_every",
                         "expected a whole number >= 1, got " + std::to_string(sampleEvery));
  }
  r.options.sampleEvery = sampleEvery;
  r.options.keepEvery = sampleEvery;
  return r;
}

// The CLI's run options of a request writing into `out` (its progress bar and plots as asked;
// never the console's summary: the verb returns what it says).
fp::RunOptions runOptionsOf(const RunRequest& r, const std::string& out, bool progress,
                            bool plots) {
  fp::RunOptions o;
  o.scenario = r.file;
  o.out = out;
  o.threads = r.threads;
  o.quiet = !progress;
  o.summary = false;
  o.noPlots = !plots;
  return o;
}

// Runs `work` on a thread of its own with the GIL released, while this thread looks for
// signals a few times a second (Python runs its handlers only on the main thread, and only when
// asked): Ctrl-C sets `stop`, the engines end after the step under way, and the handler's
// exception (KeyboardInterrupt) is raised here once the worker has finished.
template <class Work>
void runReleased(std::atomic<bool>& stop, Work work) {
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false, signalled = false;
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(40), [&] { return done; })) {
      if (signalled) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        // The handler's exception stays set on this thread until it is raised below.
        signalled = PyErr_CheckSignals() != 0;
      }
      if (signalled) stop = true;
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (signalled) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
}

std::shared_ptr<RunState> runScenario(RunRequest r, bool progress, const std::string& label) {
  auto state = std::make_shared<RunState>();
  state->file = r.file;
  std::atomic<bool> stop{false};
  runReleased(stop, [&] {
    state->model = std::make_unique<fp::Model>(fp::compileModel(r.scenario, r.file));
    const fp::Model& model = *state->model;
    try {
      fp::checkRun(model, r.options, r.file, fp::MemoryRemedy::SampleEvery);
    } catch (const fp::MemoryError& e) {
      // What would fit: the smallest sample_every whose samples take the share findpath uses.
      const double share = fp::kMemoryShare * e.available();
      int k = r.options.keepEvery;
      while (k < std::numeric_limits<int>::max() / 2 && fp::trajectoryBytes(model, k) > share)
        k *= 2;
      int lo = std::max(1, k / 2);
      while (lo < k) {
        const int mid = lo + (k - lo) / 2;
        if (fp::trajectoryBytes(model, mid) > share) {
          lo = mid + 1;
        } else {
          k = mid;
        }
      }
      if (fp::trajectoryBytes(model, k) > share) throw;
      throw e.withExpected(e.expected() + ", or fewer samples kept with sample_every=" +
                           std::to_string(k) + " or more");
    }
    fp::ThreadPool pool(r.threads);
    r.options.loop.stop = &stop;
    fp::RunProgress bar(label, model, !progress,
                        "\"integrator\": \"adaptive\" or a larger \"step\", or max_speed and "
                        "max_acceleration limits in the scenario");
    r.options.progress = &bar;
    state->run = fp::runEngines(model, r.options, &pool);
    state->run.samples = state->run.trajectory.samples();
    if (stop) return;
    state->report = fp::runReportJson(model, state->run, fp::TrajectoryFormat::None);
    state->verdict = fp::verdictOf(model, state->run);
  });
  return state;
}

// A NumPy array over part of the run's buffer; the Run owns the buffer and stays alive as the
// array's base for as long as the array does. Read-only: it is the run's record.
py::array view(const py::object& owner, const double* data, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides) {
  py::array a(py::dtype::of<double>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// which: 0 positions, 1 velocities, 2 controls; samples x objects x 3 over the trajectory's
// blocks (each sample holds x, v and u in turn, each an n x 3 column-major Points: the x
// coordinates of every object, then the y, then the z).
py::array states(const py::object& self, int which) {
  const RunState& s = *self.cast<std::shared_ptr<RunState>>();
  const fp::Trajectory& tr = s.run.trajectory;
  const py::ssize_t n = s.model->objectCount(), samples = tr.samples();
  static const double empty = 0.0;
  const double* base = samples > 0 ? tr.position(0).data() : &empty;
  const py::ssize_t d = sizeof(double);
  return view(self, base + which * 3 * n, {samples, n, 3}, {9 * n * d, d, n * d});
}

py::object jsonLoads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}


// findpath.Model: a scenario compiled once, immutable, with the threads its Datas step on (one
// Data at a time: the lock).
struct PyModel {
  std::shared_ptr<const fp::Model> model;
  std::unique_ptr<fp::ThreadPool> pool;
  std::mutex stepping;
  fp::Scenario scenario;  // what it was compiled from (a Data's set_target edits a copy)
  std::string file;
};

// findpath.Data: a Data of that model, and the arrays Python sees. x and v are the user's to
// write: they live here, apart from the Data's own (which its steps swap with their buffers), and
// a step first compares them with the Data's state; where they differ, the state was written from
// outside, and is taken, evaluated and checked (forward) before the step.
// A Data whose world was changed (set_target) steps under a model of its own, compiled from its
// own copy of the scenario: `bound` (shared by its copies, which change it only by replacing it).
struct PyData {
  std::shared_ptr<PyModel> model;
  std::shared_ptr<const fp::Model> bound;
  std::shared_ptr<const fp::Scenario> scenario;  // null: the model's own
  fp::Data data;
  fp::Points x, v, u;
  PyData(std::shared_ptr<PyModel> m, const fp::Data& d)
      : model(std::move(m)), bound(model->model), data(d) {
    mirror();
  }
  const fp::Scenario& world() const { return scenario ? *scenario : model->scenario; }
  void mirror() {
    x = data.x;
    v = data.v;
    u = data.u;
  }
  bool written() const {
    const size_t bytes = sizeof(double) * static_cast<size_t>(x.size());
    return std::memcmp(x.data(), data.x.data(), bytes) != 0 ||
           std::memcmp(v.data(), data.v.data(), bytes) != 0;
  }
};

void raiseStepFailed(const fp::Model& m, const fp::StepFailure& f) {
  py::list names;
  for (int i : f.objects) names.append(m.objectName(i));
  raise("StepFailed", f.what,
        py::dict(py::arg("kind") = fp::kindName(f.kind), py::arg("objects") = names,
                 py::arg("t") = f.t));
  throw py::error_already_set();
}

void requireOwn(const PyModel& m, const PyData& d) {
  if (d.model.get() != &m) {
    throw fp::UsageError("data", "a Data steps with the Model it was made from (findpath.Data(m))");
  }
}

// Runs `move` on the Data under the model's lock with the GIL released, after taking a state
// written from outside (forward: evaluated and checked; the certificate restarts there); then
// mirrors the state into the arrays Python sees, and raises StepFailed on a failure.
template <class Move>
void stepped(PyModel& m, PyData& d, Move move) {
  requireOwn(m, d);
  fp::StepFailure f;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(m.stepping);
    if (d.written()) {
      d.data.x = d.x;
      d.data.v = d.v;
      f = fp::forward(*d.bound, d.data);
      fp::restartCertificate(d.data);
    }
    if (!f) f = move(*d.bound, d.data);
  }
  d.mirror();
  if (f) raiseStepFailed(*d.bound, f);
}

// findpath.Judge: the model's Bullet world (the plug-in's spheres, Bullet's contact detection),
// advanced by the user beside a Data, as validate runs it beside RK4.
struct PyJudge {
  std::shared_ptr<PyModel> model;
  std::unique_ptr<fp::BulletSession> session;
  std::string failure;
};

py::array stateView(const py::object& owner, fp::Points& p, bool writable) {
  const py::ssize_t n = p.rows(), dsz = sizeof(double);
  py::array a(py::dtype::of<double>(), {n, py::ssize_t{3}}, {dsz, n * dsz}, p.data(), owner);
  if (!writable) py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
}  // namespace

PYBIND11_MODULE(_findpath, m) {
  m.doc() = "findpath's native module; use the package findpath.";
  py::register_exception_translator(translate);

  py::class_<PyScenario>(m, "Scenario")
      .def_static(
          "load",
          [](const py::object& path) {
            const std::string file = pathText(path);
            py::gil_scoped_release release;
            return PyScenario{fp::loadScenario(file), file,
                              std::filesystem::path(file).parent_path().string()};
          },
          py::arg("path"))
      .def_static(
          "parse",
          [](const std::string& text, const std::string& file, const std::string& base) {
            py::gil_scoped_release release;
            return PyScenario{fp::parseScenario(text, file, base), file, base};
          },
          py::arg("text"), py::arg("file"), py::arg("base"))
      .def("to_json", [](const PyScenario& s) { return fp::scenarioToJson(s.scenario); })
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario.name; })
      .def_property_readonly("file", [](const PyScenario& s) { return s.file; })
      .def_property_readonly("names",
                             [](const PyScenario& s) {
                               std::vector<std::string> names;
                               for (const fp::ObjectSpec& o : s.scenario.objects)
                                 names.push_back(o.name);
                               return names;
                             })
      .def("__len__", [](const PyScenario& s) { return s.scenario.objects.size(); })
      .def("__copy__", [](const PyScenario& s) { return s; });

  py::class_<RunState, std::shared_ptr<RunState>>(m, "Run")
      .def_property_readonly("t",
                             [](const py::object& self) {
                               const RunState& s = *self.cast<std::shared_ptr<RunState>>();
                               const std::vector<double>& t = s.run.trajectory.time;
                               static const double empty = 0.0;
                               return view(self, t.empty() ? &empty : t.data(),
                                           {static_cast<py::ssize_t>(t.size())}, {sizeof(double)});
                             })
      .def_property_readonly("x", [](const py::object& self) { return states(self, 0); })
      .def_property_readonly("v", [](const py::object& self) { return states(self, 1); })
      .def_property_readonly("u", [](const py::object& self) { return states(self, 2); })
      .def_property_readonly("names",
                             [](const RunState& s) {
                               std::vector<std::string> names;
                               for (const fp::ObjectResult& o : s.run.report.objects)
                                 names.push_back(o.name);
                               return names;
                             })
      .def_property_readonly("report_json", [](const RunState& s) { return s.report; })
      .def_property_readonly("verdict", [](const RunState& s) { return s.verdict.outcome; })
      .def_property_readonly("verdict_line", [](const RunState& s) { return s.verdict.line; })
      .def_property_readonly("exit_code", [](const RunState& s) { return s.verdict.code; })
      .def_property_readonly("engine", [](const RunState& s) { return fp::toString(s.run.engine); })
      .def_property_readonly("seconds", [](const RunState& s) { return s.run.seconds; })
      .def_property_readonly("file", [](const RunState& s) { return s.file; })
      .def_property_readonly("validated",
                             [](const RunState& s) { return s.run.validation.has_value(); })
      .def_property_readonly("collision_free", [](const RunState& s) -> py::object {
        if (!s.run.validation) return py::none();
        return py::bool_(s.run.validation->collisionFree());
      });

  py::class_<PyModel, std::shared_ptr<PyModel>>(m, "Model")
      .def(py::init([](const py::object& scenario, std::optional<int> threads) {
             RunRequest r = request(scenario, std::nullopt, std::nullopt, threads, 1);
             auto pm = std::make_shared<PyModel>();
             pm->file = r.file;
             py::gil_scoped_release release;
             pm->model = std::make_shared<const fp::Model>(fp::compileModel(r.scenario, r.file));
             pm->scenario = r.scenario;
             if (r.threads != 1) pm->pool = std::make_unique<fp::ThreadPool>(r.threads);
             return pm;
           }),
           py::arg("scenario"), py::kw_only(), py::arg("threads") = py::none())
      .def_property_readonly("names",
                             [](const PyModel& pm) {
                               std::vector<std::string> names;
                               for (int i = 0; i < pm.model->objectCount(); ++i)
                                 names.push_back(pm.model->objectName(i));
                               return names;
                             })
      .def_property_readonly("step", [](const PyModel& pm) { return pm.model->step(); })
      .def_property_readonly("duration", [](const PyModel& pm) { return pm.model->duration(); })
      .def("__len__", [](const PyModel& pm) { return pm.model->objectCount(); });

  py::class_<PyData, std::shared_ptr<PyData>>(m, "Data")
      .def(py::init([](const std::shared_ptr<PyModel>& pm) {
             fp::Data d(*pm->model, pm->pool.get());
             {
               py::gil_scoped_release release;
               std::lock_guard<std::mutex> lock(pm->stepping);
               fp::reset(*pm->model, d);
             }
             return std::make_shared<PyData>(pm, d);
           }),
           py::arg("model"))
      .def("copy", [](const PyData& d) { return std::make_shared<PyData>(d); })
      .def("__copy__", [](const PyData& d) { return std::make_shared<PyData>(d); })
      .def("__deepcopy__",
           [](const PyData& d, const py::object&) { return std::make_shared<PyData>(d); })
      .def_property_readonly("t", [](const PyData& d) { return d.data.t; })
      .def_property_readonly(
          "x", [](const py::object& self) { return stateView(self, self.cast<PyData&>().x, true); })
      .def_property_readonly(
          "v", [](const py::object& self) { return stateView(self, self.cast<PyData&>().v, true); })
      .def_property_readonly(
          "u", [](const py::object& self) { return stateView(self, self.cast<PyData&>().u, false); })
      .def(
          "set_target",
          [](PyData& d, const std::string& name, const std::vector<double>& centre,
             double radius) {
            auto world = std::make_shared<fp::Scenario>(d.world());
            auto it = std::find_if(world->objects.begin(), world->objects.end(),
                                   [&](const fp::ObjectSpec& o) { return o.name == name; });
            if (it == world->objects.end()) {
              throw fp::UsageError("name", "\"" + name + "\" names no object of the model");
            }
            if (centre.size() != 3) {
              throw fp::UsageError("centre", "expected 3 coordinates, got " +
                                                 std::to_string(centre.size()));
            }
            it->target.center = Eigen::Vector3d(centre[0], centre[1], centre[2]);
            it->target.radius = radius;
            PyModel& pm = *d.model;
            fp::StepFailure f;
            {
              py::gil_scoped_release release;
              // The scenario's checks (a finite centre, a radius > 0, ...) name the field.
              auto bound = std::make_shared<const fp::Model>(
                  fp::compileModel(*world, pm.file + " (set_target " + name + ")"));
              std::lock_guard<std::mutex> lock(pm.stepping);
              if (d.written()) {
                d.data.x = d.x;
                d.data.v = d.v;
              }
              fp::Data before = d.data;
              f = fp::rebind(*bound, d.data);
              if (f) {
                d.data = std::move(before);  // refused: the old world stays
              } else {
                d.bound = std::move(bound);
                d.scenario = std::move(world);
              }
            }
            d.mirror();
            if (f) raiseStepFailed(*d.bound, f);
          },
          py::arg("name"), py::arg("centre"), py::arg("radius"))
      .def_property_readonly("targets",
                             [](const PyData& d) {
                               py::list out;
                               for (const fp::ObjectSpec& o : d.world().objects) {
                                 out.append(py::make_tuple(
                                     o.name,
                                     py::make_tuple(o.target.center.x(), o.target.center.y(),
                                                    o.target.center.z()),
                                     o.target.radius));
                               }
                               return out;
                             })
      .def_property_readonly("liapunov", [](const PyData& d) { return d.data.now.liapunov; })
      .def_property_readonly("dissipation", [](const PyData& d) { return d.data.now.dissipation; })
      .def_property_readonly("in_domain", [](const PyData& d) { return d.data.now.inDomain; })
      .def_property_readonly("steps",
                             [](const PyData& d) { return d.data.stepping.stats.steps; })
      .def_property_readonly("evaluations", [](const PyData& d) { return d.data.evaluations(); });

  py::class_<PyJudge, std::shared_ptr<PyJudge>>(m, "Judge")
      .def(py::init([](const std::shared_ptr<PyModel>& pm, std::optional<double> physicsStep,
                       bool contactResponse) {
             fp::BulletOptions o;
             o.physicsStep = physicsStepOf(physicsStep);
             o.contactResponse = contactResponse;
             o.pool = pm->pool.get();
             if (const std::string why = o.physicsStep > 0.0
                                             ? fp::physicsStepProblem(*pm->model, o.physicsStep)
                                             : std::string();
                 !why.empty()) {
               throw fp::UsageError("physics_step", why);
             }
             auto j = std::make_shared<PyJudge>();
             j->model = pm;
             py::gil_scoped_release release;
             std::lock_guard<std::mutex> lock(pm->stepping);
             j->session = std::make_unique<fp::BulletSession>(*pm->model, o);
             return j;
           }),
           py::arg("model"), py::kw_only(), py::arg("physics_step") = py::none(),
           py::arg("contact_response") = false)
      .def(
          "advance",
          [](PyJudge& j, double t) {
            if (!j.failure.empty()) {
              throw fp::UsageError("t", "the judge failed earlier and cannot go on: " + j.failure);
            }
            const double now = j.session->data().t;
            if (!(t >= now) || !std::isfinite(t)) {
              throw fp::UsageError("t", "expected a time >= the judge's t = " +
                                            fp::formatNumber(now) + " s, got " +
                                            fp::formatNumber(t));
            }
            {
              py::gil_scoped_release release;
              std::lock_guard<std::mutex> lock(j.model->stepping);
              // Grid point by grid point, as validate steps it: the world's control is evaluated
              // at each point of the scenario's step grid.
              while (j.failure.empty() && j.session->data().t < t) {
                const double next = std::min(t, fp::nextGridTime(*j.model->model, j.session->data().t));
                j.failure = j.session->advanceTo(next).what;
              }
            }
            if (!j.failure.empty()) {
              const fp::Data& d = j.session->data();
              fp::StepFailure f = fp::diagnoseFailure(*j.model->model, d.x, d.v, d.t, {true, 0});
              f.what = j.failure;
              raiseStepFailed(*j.model->model, f);
            }
          },
          py::arg("t"))
      .def_property_readonly("t", [](const PyJudge& j) { return j.session->data().t; })
      .def_property_readonly("x",
                             [](const py::object& self) {
                               PyJudge& j = self.cast<PyJudge&>();
                               fp::Points& x = const_cast<fp::Points&>(j.session->data().x);
                               return stateView(self, x, false).attr("copy")();
                             })
      .def_property_readonly("v",
                             [](const py::object& self) {
                               PyJudge& j = self.cast<PyJudge&>();
                               fp::Points& v = const_cast<fp::Points&>(j.session->data().v);
                               return stateView(self, v, false).attr("copy")();
                             })
      .def_property_readonly("substeps", [](const PyJudge& j) { return j.session->substeps(); })
      .def_property_readonly("contacts", [](const PyJudge& j) {
        py::list out;
        for (const fp::ContactEvent& c : j.session->contacts()) {
          out.append(py::make_tuple(c.a, c.b, c.tStart, c.tEnd, c.maxDepth, c.where.x(),
                                    c.where.y(), c.where.z()));
        }
        return out;
      });

  m.def(
      "step", [](PyModel& pm, PyData& d) { stepped(pm, d, [](const fp::Model& mm, fp::Data& dd) { return fp::step(mm, dd); }); },
      py::arg("model"), py::arg("data"));
  m.def(
      "advance",
      [](PyModel& pm, PyData& d, double t) {
        requireOwn(pm, d);
        if (!(t >= d.data.t) || !std::isfinite(t)) {
          throw fp::UsageError("t", "expected a time >= the data's t = " + fp::formatNumber(d.data.t) +
                                        " s, got " + fp::formatNumber(t));
        }
        // Step by step, so that Ctrl-C stops it between two steps.
        while (d.data.t < t) {
          stepped(pm, d, [t](const fp::Model& mm, fp::Data& dd) {
            return fp::integrateTo(mm, dd, std::min(t, fp::nextGridTime(mm, dd.t)), mm.integrator());
          });
          if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        }
      },
      py::arg("model"), py::arg("data"), py::arg("t"));
  m.def(
      "forward",
      [](PyModel& pm, PyData& d) {
        stepped(pm, d, [](const fp::Model& mm, fp::Data& dd) { return fp::forward(mm, dd); });
      },
      py::arg("model"), py::arg("data"));
  m.def(
      "reset",
      [](PyModel& pm, PyData& d) {
        requireOwn(pm, d);
        {
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> lock(pm.stepping);
          d.bound = pm.model;
          d.scenario.reset();
          d.data = fp::Data(*pm.model, pm.pool.get());
          fp::reset(*pm.model, d.data);
        }
        d.mirror();
      },
      py::arg("model"), py::arg("data"));

  m.def(
      "simulate",
      [](const py::object& scenario, std::optional<std::string> controller,
         std::optional<std::string> avoidance, std::optional<int> threads, int sampleEvery,
         bool progress) {
        RunRequest r = request(scenario, controller, avoidance, threads, sampleEvery);
        return runScenario(std::move(r), progress, "simulate");
      },
      py::arg("scenario"), py::kw_only(), py::arg("controller") = py::none(),
      py::arg("avoidance") = py::none(), py::arg("threads") = py::none(),
      py::arg("sample_every") = 1, py::arg("progress") = false);

  m.def(
      "validate",
      [](const py::object& scenario, std::optional<std::string> controller,
         std::optional<std::string> avoidance, std::optional<int> threads, int sampleEvery,
         std::optional<double> physicsStep, bool contactResponse, bool progress) {
        RunRequest r = request(scenario, controller, avoidance, threads, sampleEvery);
        r.options.engine = fp::EngineKind::Bullet;
        r.options.physicsStep = physicsStepOf(physicsStep);
        r.options.contactResponse = contactResponse;
        const std::string label = "validate " + r.scenario.name;
        return runScenario(std::move(r), progress, label);
      },
      py::arg("scenario"), py::kw_only(), py::arg("controller") = py::none(),
      py::arg("avoidance") = py::none(), py::arg("threads") = py::none(),
      py::arg("sample_every") = 1, py::arg("physics_step") = py::none(),
      py::arg("contact_response") = false, py::arg("progress") = false);

  m.def(
      "generate",
      [](const std::string& kind, std::optional<long long> count,
         std::optional<double> sphereRadius, double objectRadius, std::optional<double> range,
         const std::string& layout, double spacing, std::optional<double> maxSpeed,
         std::optional<double> maxAcceleration, unsigned long long seed) {
        auto positive = [](const char* keyword, double v) {
          if (!std::isfinite(v) || !(v > 0.0)) {
            throw fp::UsageError(keyword, "expected a number > 0, got " + fp::formatNumber(v, 17));
          }
          return v;
        };
        fp::GenerateSpec spec;
        spec.kind = word(kind, "kind", {"sphere-swap", "ring-swap", "lattice", "random"});
        spec.layout = word(layout, "layout", {"fibonacci", "rings"});
        spec.countGiven = count.has_value();
        if (count) {
          if (*count < 1 || *count > fp::kMostGeneratedObjects) {
            throw fp::UsageError("count", "expected a whole number in [1, " +
                                              std::to_string(fp::kMostGeneratedObjects) +
                                              "], got " + std::to_string(*count));
          }
          spec.count = static_cast<int>(*count);
        }
        if (sphereRadius) spec.sphereRadius = positive("sphere_radius", *sphereRadius);
        spec.objectRadius = positive("object_radius", objectRadius);
        if (range) spec.range = positive("range", *range);
        spec.spacing = positive("spacing", spacing);
        if (maxSpeed) spec.maxSpeed = positive("max_speed", *maxSpeed);
        if (maxAcceleration) spec.maxAcceleration = positive("max_acceleration", *maxAcceleration);
        spec.seed = seed;
        py::gil_scoped_release release;
        fp::Generated made = fp::generateScenario(spec);
        return PyScenario{std::move(made.scenario), "<generated " + kind + ">", ""};
      },
      py::arg("kind"), py::arg("count"), py::arg("sphere_radius"), py::arg("object_radius"),
      py::arg("range"), py::arg("layout"), py::arg("spacing"), py::arg("max_speed"),
      py::arg("max_acceleration"), py::arg("seed"));

  m.def(
      "sweep",
      [](const py::object& scenario, const std::vector<std::string>& vary,
         std::optional<std::string> controller, std::optional<std::string> avoidance,
         std::optional<std::string> engine, std::optional<int> jobs, const std::string& out,
         bool plots, bool restart, bool progress) {
        RunRequest r = request(scenario, controller, avoidance, jobs, 1, "jobs");
        if (vary.empty()) {
          throw fp::UsageError("vary", "expected at least one parameter to vary, got none");
        }
        std::vector<fp::SweepVariable> vars;
        for (const std::string& v : vary) vars.push_back(fp::parseVary(v, r.scenario));
        const fp::StudyGrid grid(std::move(r.scenario), std::move(vars));
        fp::SweepOptions opt;
        opt.file = r.file;
        opt.engine = word(engine, "engine", {"rk4", "bullet"}) == "bullet" ? fp::EngineKind::Bullet
                                                                           : fp::EngineKind::Rk4;
        opt.jobs = r.threads;
        opt.out = out;
        opt.quiet = !progress;
        opt.plots = plots;
        opt.restart = restart;
        std::atomic<bool> stop{false};
        opt.stop = &stop;
        fp::SweepResult res;
        runReleased(stop, [&] {
          fp::checkSweep(grid, r.file, opt.jobs);
          res = fp::runSweep(grid, opt);
        });
        return py::dict("runs"_a = res.runs, "done"_a = res.done, "resumed"_a = res.resumed,
                        "seconds"_a = res.seconds);
      },
      py::arg("scenario"), py::arg("vary"), py::arg("controller"), py::arg("avoidance"),
      py::arg("engine"), py::arg("jobs"), py::arg("out"), py::arg("plots"), py::arg("restart"),
      py::arg("progress"));

  m.def(
      "render",
      [](const py::object& scenario, std::optional<std::string> controller,
         std::optional<std::string> avoidance, std::optional<int> threads, const std::string& out,
         std::optional<std::string> engine, const std::string& camera, int width, int height,
         double fps, std::optional<double> physicsStep, bool frames, bool video, bool ghost,
         std::optional<std::string> labels, std::optional<std::string> gl,
         std::optional<std::string> trajectory, bool plots, bool progress) {
        RunRequest r = request(scenario, controller, avoidance, threads, 1);
        fp::RenderArgs a;
        a.run = runOptionsOf(r, out, progress, plots);
        a.engine = word(engine, "engine", {"bullet", "rk4"});
        a.camera = camera;
        a.gl = word(gl, "gl", {"osmesa", "egl"});
        a.labels = word(labels, "labels", {"auto", "all", "objects", "none"});
        a.trajectory = word(trajectory, "trajectory", {"auto", "csv", "npy", "none"});
        for (auto [keyword, pixels] : {std::pair{"width", width}, std::pair{"height", height}}) {
          if (pixels < 16 || pixels > 8192) {
            throw fp::UsageError(
                keyword, "expected a whole number in [16, 8192], got " + std::to_string(pixels));
          }
        }
        a.width = width;
        a.height = height;
        if (!(fps >= 1.0 && fps <= 240.0)) {
          throw fp::UsageError("fps",
                               "expected a number in [1, 240], got " + fp::formatNumber(fps, 17));
        }
        a.fps = fps;
        a.physicsStep = physicsStepOf(physicsStep);
        a.noFrames = !frames;
        a.noVideo = !video;
        a.ghost = ghost;
        std::atomic<bool> stop{false};
        fp::Verdict verdict;
        runReleased(stop, [&] { verdict = fp::renderRun(a, &r.scenario, &stop); });
        return py::dict("out"_a = fp::outputDir(out, r.scenario.name).string(),
                        "name"_a = r.scenario.name, "verdict"_a = verdict.outcome,
                        "verdict_line"_a = verdict.line, "exit_code"_a = verdict.code);
      },
      py::arg("scenario"), py::arg("controller"), py::arg("avoidance"), py::arg("threads"),
      py::arg("out"), py::arg("engine"), py::arg("camera"), py::arg("width"), py::arg("height"),
      py::arg("fps"), py::arg("physics_step"), py::arg("frames"), py::arg("video"),
      py::arg("ghost"), py::arg("labels"), py::arg("gl"), py::arg("trajectory"), py::arg("plots"),
      py::arg("progress"));

  m.def(
      "tune",
      [](const py::object& scenario, const std::vector<std::string>& vary,
         const std::string& minimize, const std::vector<std::string>& require,
         std::optional<std::string> controller, std::optional<std::string> avoidance,
         std::optional<std::string> engine, long long budget, unsigned long long seed,
         std::optional<int> jobs, std::optional<int> threads, const std::string& out, bool plots,
         bool progress) {
        // budget and seed: checked by the package's tune(), before pybind11 converts them.
        RunRequest r = request(scenario, controller, avoidance, threads, 1);
        if (vary.empty()) {
          throw fp::UsageError("vary", "expected at least one parameter to vary, got none");
        }
        fp::TuneArgs a;
        a.run = runOptionsOf(r, out, progress, plots);
        a.vary = vary;
        a.require = require;
        a.minimize = word(minimize, "minimize",
                          {"max_time_to_target", "makespan", "flowtime", "total_path_length",
                           "max_control", "max_speed", "max_acceleration"});
        a.engine = engine ? word(engine, "engine", {"rk4", "bullet"}) : "rk4";
        a.budget = budget;
        a.seed = seed;
        a.jobs = threadCountOf(jobs, "jobs");
        std::atomic<bool> stop{false};
        int code = 0;
        // tuned.json names its meshes by absolute paths (a scenario from a dict has no folder).
        fp::absolutePaths(r.scenario, r.dir);
        runReleased(stop, [&] { code = fp::tuneRun(a, &r.scenario, &stop); });
        return py::dict("out"_a = fp::outputDir(out, r.scenario.name, "-tune").string(),
                        "exit_code"_a = code);
      },
      py::arg("scenario"), py::arg("vary"), py::arg("minimize"), py::arg("require"),
      py::arg("controller"), py::arg("avoidance"), py::arg("engine"), py::arg("budget"),
      py::arg("seed"), py::arg("jobs"), py::arg("threads"), py::arg("out"), py::arg("plots"),
      py::arg("progress"));

  // For app/bench/python_bench.py: the seconds of the same pipeline as simulate() run in C++
  // alone on this thread (load, model, checks, engines, report, verdict), the GIL released.
  m.def(
      "_time_pipeline",
      [](const std::string& file, int threads) {
        py::gil_scoped_release release;
        const auto start = std::chrono::steady_clock::now();
        const fp::Scenario sc = fp::loadScenario(file);
        const fp::Model model = fp::compileModel(sc, file);
        fp::EngineOptions eo;
        eo.keepEvery = 1;
        fp::checkRun(model, eo, file, fp::MemoryRemedy::SampleEvery);
        fp::ThreadPool pool(threads);
        fp::RunResult run = fp::runEngines(model, eo, &pool);
        run.samples = run.trajectory.samples();
        const std::string report = fp::runReportJson(model, run, fp::TrajectoryFormat::None);
        const fp::Verdict verdict = fp::verdictOf(model, run);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      py::arg("file"), py::arg("threads"));

  // For the benchmarks: `steps` steps of the model's Data from its start, in C++ alone (the loop
  // findpath.step runs from Python), seconds.
  m.def(
      "_time_steps",
      [](PyModel& pm, int steps) {
        py::gil_scoped_release release;
        std::lock_guard<std::mutex> lock(pm.stepping);
        fp::Data d(*pm.model, pm.pool.get());
        fp::reset(*pm.model, d);
        const auto start = std::chrono::steady_clock::now();
        for (int s = 0; s < steps; ++s) {
          if (const fp::StepFailure f = fp::step(*pm.model, d)) throw std::runtime_error(f.what);
        }
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      py::arg("model"), py::arg("steps"));

  m.def("report", [](const RunState& s) { return jsonLoads(s.report); });
  m.attr("version") = FINDPATH_VERSION;
}

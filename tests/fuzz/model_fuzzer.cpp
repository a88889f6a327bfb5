// Fuzz target for scenarios without meshes: the schema, the model's compilation and the first
// steps of the controller, fast enough for thousands of inputs a second (the scenario fuzzer,
// scenario_fuzzer.cpp, covers the meshes). Any bytes given as a scenario must end in a
// ScenarioError or MemoryError naming a field, or in a run whose first steps either report why
// they cannot go on or keep every promise of the model: the state finite and in D(L), and no
// object at or beyond a top speed the scenario set. A crash, a hang, a sanitizer report or any
// other exception is a finding. Built with libFuzzer (FINDPATH_FUZZ=ON) and as fuzz_replay_model
// for CTest.
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "findpath/core/integrator.hpp"
#include "findpath/core/memory.hpp"
#include "findpath/io/scenario_json.hpp"

namespace fp = findpath;

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "model_fuzzer: %s\n%s\n", what, detail.c_str());
  std::abort();
}

// Sizes that keep an input to a fraction of a millisecond: larger scenes are the swarm tests'.
constexpr size_t kMostObjects = 48;
constexpr int kSteps = 3;              // grid steps run
constexpr long long kMostSubsteps = 400;  // of the adaptive integrator, in all

bool hasMeshes(const fp::Scenario& sc) {
  for (const fp::ObstacleSpec& o : sc.obstacles) {
    if (o.isMesh()) return true;
  }
  for (const fp::ObjectSpec& o : sc.objects) {
    if (!o.model.empty()) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fp::Scenario sc;
  try {
    // No base folder holds meshes: a scenario naming a mesh file is refused, as it should be.
    sc = fp::parseScenario(text, "fuzz.json", "/nonexistent-findpath-fuzz");
  } catch (const fp::ScenarioError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.json", 0) != 0) finding("an error that does not name the file", what);
    return 0;
  }
  if (hasMeshes(sc) || sc.objects.size() > kMostObjects) return 0;
  try {
    const fp::Model model(sc, 8.0 * 1024 * 1024);
    fp::Integrator engine(model, nullptr);
    std::atomic<bool> stop{false};
    long long substeps = 0;
    engine.watch(&stop, [&](double) {
      if (++substeps >= kMostSubsteps) stop = true;
    });
    const fp::Data& d = engine.data();
    if (d.u.rows() != model.objectCount()) finding("the control has the wrong shape", text);
    if (!d.now.inDomain) finding("the Model accepted a start outside D(L)", text);
    for (int k = 1; k <= kSteps && k * model.step() <= model.duration(); ++k) {
      const std::string failure = engine.advanceTo(k * model.step()).what;
      if (!failure.empty() || engine.interrupted()) break;
      if (!d.x.allFinite() || !d.v.allFinite() || !d.u.allFinite())
        finding("a step that did not fail left a state that is not finite", text);
      if (!d.now.inDomain) finding("a step that did not fail left D(L)", text);
      for (int i = 0; i < model.objectCount(); ++i) {
        // (Infinite where the object has no top speed.)
        if (!(d.v.row(i).norm() < model.maxSpeed()(i)))
          finding("a step that did not fail broke a top speed", text);
      }
    }
  } catch (const fp::ScenarioError& e) {
    if (e.field().empty()) finding("a model error that names no field", e.what());
  } catch (const fp::MemoryError& e) {
    if (e.field().empty()) finding("a memory refusal that names no field", e.what());
  }
  return 0;
}

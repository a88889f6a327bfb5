// Fuzz target for the scenario loader: any bytes given as a scenario file must end in a Scenario
// and a Model, or in a ScenarioError. A crash, a hang, a sanitizer report or any other exception
// is a finding. Built two ways: with libFuzzer (FINDPATH_FUZZ=ON, clang) to search, and with a
// plain main (fuzz_replay) that CTest runs over the seeds and the regression inputs.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "findpath/core/memory.hpp"
#include "findpath/core/data.hpp"
#include "findpath/io/scenario_json.hpp"

namespace fp = findpath;

namespace {

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "scenario_fuzzer: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // Mesh paths of the committed scenarios ("../meshes/...") resolve from here.
  const std::string base = FINDPATH_FUZZ_BASE;
  fp::Scenario sc;
  try {
    sc = fp::parseScenario(text, "fuzz.json", base);
  } catch (const fp::ScenarioError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.json", 0) != 0) finding("an error that does not name the file", what);
    return 0;
  }
  // What the loader accepts, the writer writes and the loader reads back to the same text.
  const std::string once = fp::scenarioToJson(sc);
  std::string twice;
  try {
    twice = fp::scenarioToJson(fp::parseScenario(once, "again.json", base));
  } catch (const fp::ScenarioError& e) {
    finding("scenarioToJson wrote what parseScenario refuses", e.what() + ("\n" + once));
  }
  if (once != twice) finding("the scenario does not survive a round trip", once + "\n" + twice);
  try {
    // Mesh covers stay below about 80 000 spheres: a legitimate cover of 200 000 (the window wall
    // at cover_radius 0.5, 0.8 s in a release build) took 13 s under the sanitizers and coverage
    // and tripped libFuzzer's timeout. Larger covers are refused with the memory message instead.
    const fp::Model model(sc, 16.0 * 1024 * 1024);
    // One controller call at the start: the model's arrays agree with each other.
    fp::Data data(model, nullptr);
    data.evaluateState();
    if (data.u.rows() != model.objectCount()) finding("the control has the wrong shape", once);
    if (!data.now.inDomain) finding("the Model accepted a start outside D(L)", once);
  } catch (const fp::ScenarioError& e) {
    // The core's errors name the field; the app adds the file.
    if (e.field().empty()) finding("a model error that names no field", e.what());
  } catch (const fp::MemoryError& e) {
    if (e.field().empty()) finding("a memory refusal that names no field", e.what());
  }
  return 0;
}

// Scenario files (JSON, schema version 1) in and out.
#pragma once

#include <filesystem>
#include <string>

#include "findpath/core/model.hpp"
#include "findpath/core/scenario.hpp"

namespace findpath {

// Reads and checks a scenario file. Throws ScenarioError naming the file, the JSON path of the
// field and what was expected (malformed JSON: the line and column).
Scenario loadScenario(const std::filesystem::path& file);

// The same from text; `label` names the source in errors; mesh paths are relative to `base`.
Scenario parseScenario(const std::string& text, const std::string& label,
                       const std::filesystem::path& base = {});

// Compiles a loaded scenario (after any command-line overrides); a ScenarioError from the core
// (duplicate names, unknown pair names, a start outside D(L)) is attributed to `label`.
Model buildModel(const Scenario& scenario, const std::string& label);

// The scenario as schema-1 JSON text, which parseScenario reads back to the same scenario.
std::string scenarioToJson(const Scenario& scenario);

}  // namespace findpath

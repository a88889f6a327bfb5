// Scenario files (JSON, schema version 1) in and out.
#pragma once

#include <filesystem>
#include <string>

#include "findpath/core/scenario.hpp"

namespace findpath {

// Reads and checks a scenario file. Throws ScenarioError naming the file, the JSON path of the
// field and what was expected (malformed JSON: the line and column).
Scenario loadScenario(const std::filesystem::path& file);

// The same from text; `label` names the source in errors; mesh paths are relative to `base`.
Scenario parseScenario(const std::string& text, const std::string& label,
                       const std::filesystem::path& base = {});

// The scenario as schema-1 JSON text, which parseScenario reads back to the same scenario.
std::string scenarioToJson(const Scenario& scenario);

}  // namespace findpath

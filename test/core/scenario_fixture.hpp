// Scenarios of the shipped files with overrides, and their models built once per test binary
// (the geometry table takes 1-2 s to build).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/coupling/scenario.hpp"
#include "vehicle_track_dynamics/core/coupling/simulation.hpp"

namespace vtd::testing {

inline std::string scenarioPath(const std::string& name) {
  return std::string(VTD_SOURCE_DIR) + "/config/scenarios/" + name + ".yaml";
}

inline Scenario scenario(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return loadScenario(scenarioPath(name), overrides);
}

/// Models of a scenario file, cached by file name: overrides must not change the models (only
/// speed, duration, solver, output and initial keys).
inline const ScenarioModels& modelsOf(const std::string& name) {
  static std::map<std::string, std::unique_ptr<const ScenarioModels>> cache;
  auto& entry = cache[name];
  if (!entry) entry = loadScenarioAndModels(scenarioPath(name)).models;
  return *entry;
}

}  // namespace vtd::testing

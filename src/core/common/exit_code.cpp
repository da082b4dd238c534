#include "vehicle_track_dynamics/core/common/exit_code.hpp"

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {

ExitCode exitCodeOf(const std::exception& error, RunPhase phase) {
  if (dynamic_cast<const ConfigError*>(&error) != nullptr) return kExitBadInput;
  if (dynamic_cast<const RunFailure*>(&error) != nullptr) return kExitFailed;
  if (phase == RunPhase::kRunning && dynamic_cast<const OutputError*>(&error) != nullptr)
    return kExitOutputFailed;
  return phase == RunPhase::kSetUp ? kExitBadInput : kExitFailed;
}

}  // namespace vtd

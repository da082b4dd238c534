#include "vehicle_track_dynamics/core/common/errors.hpp"

#include <sstream>

namespace vtd {
namespace {

std::string joinProblems(const std::vector<std::string>& problems) {
  std::ostringstream out;
  out << problems.size()
      << (problems.size() == 1 ? " configuration error" : " configuration errors");
  for (const auto& problem : problems) out << "\n  - " << problem;
  return out.str();
}

std::string describeDivergence(double time_s, long step, const std::string& quantity) {
  std::ostringstream out;
  out << "non-finite state at t = " << time_s << " s (step " << step << "): " << quantity;
  return out.str();
}

std::string describeInstability(double time_s, long step, const std::string& quantity,
                                const std::string& reason) {
  std::ostringstream out;
  out << "unstable step at t = " << time_s << " s (step " << step << "): " << quantity << ": "
      << reason;
  return out.str();
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : Error(joinProblems(problems)), problems_(std::move(problems)) {}

DivergenceError::DivergenceError(double time_s, long step, const std::string& quantity)
    : RunFailure(describeDivergence(time_s, step, quantity)),
      time_s_(time_s),
      step_(step),
      quantity_(quantity) {}

DivergenceError::DivergenceError(double time_s, long step, const std::string& quantity,
                                 const std::string& reason)
    : RunFailure(describeInstability(time_s, step, quantity, reason)),
      time_s_(time_s),
      step_(step),
      quantity_(quantity) {}

void ErrorCollector::throwIfAny() const {
  if (!problems_.empty()) throw ConfigError(problems_);
}

}  // namespace vtd

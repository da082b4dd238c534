#include "vehicle_track_dynamics/core/coupling/coupling_iteration.hpp"

#include <sstream>
#include <string>

namespace vtd {
namespace {

std::string describeNonConvergence(double time_s, long step, int evaluations,
                                   const Residual& residual, double tolerance,
                                   ConvergenceCriterion criterion, const char* channel_name) {
  std::ostringstream out;
  out << "coupling iteration did not converge at t = " << time_s << " s (step " << step
      << "): after " << evaluations << " force evaluations the residual is " << residual.value
      << " at channel " << residual.channel;
  if (channel_name != nullptr) out << " (" << channel_name << ")";
  out << ", above the tolerance " << tolerance << " (" << criterionName(criterion) << " criterion)";
  return out.str();
}

}  // namespace

const char* criterionName(ConvergenceCriterion criterion) {
  switch (criterion) {
    case ConvergenceCriterion::kPaperRelative:
      return "paper relative";
    case ConvergenceCriterion::kMixed:
      return "mixed";
  }
  return "unknown";
}

const char* updateName(CouplingUpdate update) {
  switch (update) {
    case CouplingUpdate::kRelaxation:
      return "relaxation";
    case CouplingUpdate::kAitken:
      return "aitken";
    case CouplingUpdate::kQuasiNewton:
      return "quasi_newton";
  }
  return "unknown";
}

void CouplingSettings::validate() const {
  ErrorCollector errors;
  const auto report = [&errors](const char* key, double value, const char* range) {
    std::ostringstream problem;
    problem << "coupling: " << key << " = " << value << " is outside " << range;
    errors.add(problem.str());
  };
  if (!(relaxation > 0.0 && relaxation <= 1.0)) report("relaxation", relaxation, "(0, 1]");
  if (!(tolerance > 0.0 && std::isfinite(tolerance))) {
    report("tolerance", tolerance, "(0, inf)");
  }
  if (max_iterations < 1) report("max_iterations", max_iterations, "[1, inf)");
  if (!(reference_force_n > 0.0 && std::isfinite(reference_force_n))) {
    report("reference_force", reference_force_n, "(0, inf) N");
  }
  if (reuse_steps < 0) report("reuse_steps", reuse_steps, "[0, inf)");
  if (update != CouplingUpdate::kRelaxation && update != CouplingUpdate::kAitken &&
      update != CouplingUpdate::kQuasiNewton) {
    errors.add("coupling: update " + std::to_string(static_cast<int>(update)) +
               " is not kRelaxation, kAitken or kQuasiNewton");
  }
  if (criterion != ConvergenceCriterion::kPaperRelative &&
      criterion != ConvergenceCriterion::kMixed) {
    errors.add("coupling: criterion " + std::to_string(static_cast<int>(criterion)) +
               " is not kPaperRelative or kMixed");
  }
  errors.throwIfAny();
}

ConvergenceError::ConvergenceError(double time_s, long step, int evaluations,
                                   const Residual& residual, double tolerance,
                                   ConvergenceCriterion criterion, const char* channel_name)
    : RunFailure(describeNonConvergence(time_s, step, evaluations, residual, tolerance, criterion,
                                        channel_name)),
      time_s_(time_s),
      step_(step),
      evaluations_(evaluations),
      residual_(residual.value),
      channel_(residual.channel),
      tolerance_(tolerance) {}

CouplingIteration::CouplingIteration(const CouplingSettings& settings) : settings_(settings) {
  settings_.validate();
}

}  // namespace vtd

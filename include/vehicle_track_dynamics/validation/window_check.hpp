// Moving-window check shared by the tests and the validation report: four wheelsets' vertical
// loads (50 kN per wheel) move at constant speed over the smooth track from the static state.
#pragma once

#include <vector>

#include "vehicle_track_dynamics/core/track/track_parameters.hpp"

namespace vtd::validation {

struct WindowShiftRecord {
  std::vector<double> before_m;      ///< rail deflection under the first wheel before a shift
  std::vector<double> after_m;       ///< the same instant, after the shift
  std::vector<double> at_sleeper_m;  ///< deflection under the first wheel at each sleeper it passes
  long shifts = 0;
  /// max |after - before| / |before| over all shifts
  double worstRelativeJump() const;
};

WindowShiftRecord runMovingWheelLoads(const TrackParameters& parameters, double speed_mps,
                                      double duration_s, double dt_s = 1e-5);

}  // namespace vtd::validation

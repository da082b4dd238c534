#include "vehicle_track_dynamics/validation/window_check.hpp"

#include <array>
#include <cmath>

#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"

namespace vtd::validation {

double WindowShiftRecord::worstRelativeJump() const {
  double worst = 0.0;
  for (size_t i = 0; i < before_m.size(); ++i) {
    worst = std::max(worst, std::abs(after_m[i] - before_m[i]) / std::abs(before_m[i]));
  }
  return worst;
}

WindowShiftRecord runMovingWheelLoads(const TrackParameters& parameters, double speed_mps,
                                      double duration_s, double dt_s) {
  const TrackModel track(parameters);
  const ZhaiIntegrator integrator(dt_s);
  TrackState state = track.restState(0.0);
  const std::array<double, 4> offsets = {10.0, 7.5, -7.5, -10.0};  // CRH2 wheelsets
  std::array<RailLoad, 8> loads{};
  double centre = 0.0;
  auto place = [&] {
    for (int w = 0; w < 4; ++w) {
      for (int side = 0; side < 2; ++side) {
        loads[2 * w + side] = {static_cast<RailSide>(side), centre + offsets[w], 0.0, -50e3, 0.0};
      }
    }
  };
  place();
  TrackBlock force(track_dof::kPerMode, track.modes());
  track.assembleForce(state, loads, force);
  track.solveStatic(force, state);
  integrator.initialize(track, state, force);
  WindowShiftRecord record;
  const double bay = track.sleeperSpacing();
  double next_sleeper = std::ceil((centre + offsets[0]) / bay) * bay;
  const long steps = std::lround(duration_s / dt_s);
  for (long n = 0; n < steps; ++n) {
    integrator.advanceKinematics(state);
    centre += speed_mps * dt_s;
    place();
    const double before = track.railMotion(state, RailSide::kLeft, loads[0].x_m).vertical_m;
    if (track.followVehicle(state, centre) > 0) {
      record.before_m.push_back(before);
      record.after_m.push_back(track.railMotion(state, RailSide::kLeft, loads[0].x_m).vertical_m);
    }
    track.assembleForce(state, loads, force);
    integrator.completeStep(track, state, force);
    if (loads[0].x_m >= next_sleeper) {
      record.at_sleeper_m.push_back(
          track.railMotion(state, RailSide::kLeft, loads[0].x_m).vertical_m);
      next_sleeper += bay;
    }
  }
  record.shifts = state.window_shifts;
  return record;
}

}  // namespace vtd::validation

// The integration scheme of a coupled run with what it owns: Zhai's explicit scheme, or
// Newmark's with its vehicle and track solvers. One variant, so that a run holds only its own
// scheme and dispatches on it in one place per operation.
#pragma once

#include <variant>

#include "vehicle_track_dynamics/core/integration/newmark_integrator.hpp"
#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_model.hpp"

namespace vtd {

struct ZhaiScheme {
  ZhaiIntegrator integrator;
  explicit ZhaiScheme(double dt_s) : integrator(dt_s) {}
};

struct NewmarkScheme {
  NewmarkIntegrator integrator;
  NewmarkVehicleSolver vehicle;
  NewmarkTrackSolver track;
  NewmarkScheme(const VehicleModel& vehicle_model, const TrackModel& track_model, double dt_s)
      : integrator(dt_s), vehicle(vehicle_model, dt_s), track(track_model, dt_s) {}
};

using IntegrationScheme = std::variant<ZhaiScheme, NewmarkScheme>;

/// std::visit with one lambda per alternative.
template <class... Cases>
struct Overloaded : Cases... {
  using Cases::operator()...;
};
template <class... Cases>
Overloaded(Cases...) -> Overloaded<Cases...>;

}  // namespace vtd

#include "vehicle_track_dynamics/core/coupling/step_limit.hpp"

#include <algorithm>
#include <cmath>

#include "vehicle_track_dynamics/core/contact/hertz_normal_force.hpp"
#include "vehicle_track_dynamics/core/contact/rigid_wheelset_contact.hpp"
#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"

namespace vtd {
namespace {

double hertzContactFrequency(const VehicleModel& vehicle, const TrackModel& track) {
  // The linearised Hertz spring (dN/ddelta = 1.5 N^(1/3) / G at the static load) between half a
  // wheelset and the rail's modal mass under the wheel, m_r L_s (N_s + 1) / K.
  const double load = vehicle.staticWheelLoads()[0].left_n;
  const double g = hertzConstant(vehicle.parameters().nominal_wheel_radius_m);
  const double stiffness = 1.5 * std::cbrt(load) / g;
  const double wheel_mass = 0.5 * vehicle.parameters().wheelset.mass_kg;
  const auto& p = track.parameters();
  const double rail_mass = p.rail.mass_per_length_kg_per_m * p.sleeper.spacing_m *
                           (track.sleepers() + 1) / track.modes();
  return std::sqrt(stiffness * (1.0 / wheel_mass + 1.0 / rail_mass));
}

}  // namespace

std::string StepLimits::governing() const {
  return creep_limit_s < frequency_limit_s ? "creep damping" : "natural frequency";
}

StepLimits zhaiStepLimits(const VehicleModel& vehicle, const TrackModel& track,
                          const WheelRailContactModel& contact, double speed_mps,
                          double load_factor) {
  StepLimits limits;
  limits.load_factor = load_factor;
  limits.vehicle_frequency_rad_per_s = vehicle.highestNaturalFrequencyRadPerS();
  limits.track_frequency_rad_per_s = track.highestNaturalFrequencyRadPerS();
  limits.contact_frequency_rad_per_s = hertzContactFrequency(vehicle, track);
  limits.frequency_limit_s = ZhaiIntegrator::stableTimeStep(
      std::max({limits.vehicle_frequency_rad_per_s, limits.track_frequency_rad_per_s,
                limits.contact_frequency_rad_per_s}));

  // The creep dashpot over the rigid wheelset's lateral positions, tread to flange: 0.5 mm
  // steps, both wheels, each loaded so that its vertical force is the factored static load.
  const WheelRailGeometry& geometry = contact.geometry();
  double static_load = 0.0;  // the heaviest wheel's
  for (const auto& pair : vehicle.staticWheelLoads())
    static_load = std::max({static_load, pair.left_n, pair.right_n});
  constexpr double kLateralRangeM = 0.010;
  constexpr int kSteps = 40;
  for (int i = 0; i <= kSteps; ++i) {
    const double lateral = kLateralRangeM * (2.0 * i / kSteps - 1.0);
    const RigidWheelsetContact rigid = solveRigidWheelset(geometry, lateral);
    for (const ContactGeometry* g : {&rigid.left, &rigid.right}) {
      if (!std::isfinite(g->vertical_gap_m) || !(g->normal.z() > 0.0)) continue;
      const double normal_force = load_factor * static_load / g->normal.z();
      const double running_speed =
          0.5 * speed_mps *
          (1.0 + g->rolling_radius_m / geometry.settings().nominal_wheel_radius_m);
      const double rate = contact.creepDampingRate(*g, normal_force, running_speed);
      if (rate > limits.creep_damping_rate_per_s) {
        limits.creep_damping_rate_per_s = rate;
        limits.creep_wheelset_lateral_m = lateral;
      }
    }
  }
  limits.creep_limit_s = ZhaiIntegrator::stableTimeStep(limits.track_frequency_rad_per_s,
                                                        limits.creep_damping_rate_per_s);
  limits.limit_s = std::min(limits.frequency_limit_s, limits.creep_limit_s);
  return limits;
}

double automaticTimeStep(double limit_s, double output_rate_hz) {
  const double sample_period_s = 1.0 / output_rate_hz;
  const double steps_per_sample = std::ceil(sample_period_s / (kAutoStepMargin * limit_s) - 1e-9);
  return sample_period_s / std::max(1.0, steps_per_sample);
}

}  // namespace vtd

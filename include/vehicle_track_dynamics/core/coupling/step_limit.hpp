// Time-step limits of Zhai's explicit scheme on the coupled model, and the step dt_s: auto picks.
//
// The natural frequencies bound the step: the vehicle's, the track's and the Hertz spring's
// between wheel and rail. So does a mechanism they miss: the creep forces are a stiff dashpot,
// c = G a b C22 / V across the contact plane, on the rail's point mass under the wheel (every
// mode of the window adds to it: about 12 kg with the torsion). Damping treated explicitly is
// stable only while gamma dt = c dt / m stays below 1 (less with the rail's stiffness), and
// beyond that the creep force saturates at mu N instead of diverging, a bounded wrong answer.
#pragma once

#include <string>

#include "vehicle_track_dynamics/core/contact/wheel_rail_contact.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_model.hpp"

namespace vtd {

/// The limits of one run, from its models and speed.
struct StepLimits {
  double vehicle_frequency_rad_per_s = 0.0;
  double track_frequency_rad_per_s = 0.0;
  double contact_frequency_rad_per_s = 0.0;  ///< the linearised Hertz spring at the static load
  double frequency_limit_s = 0.0;            ///< the highest of the three frequencies alone
  /// The stiffest creep dashpot over the wheelset's lateral positions (rigid wheelset on the
  /// undisplaced rails, wheel loads at load_factor times static), gamma = c / m in 1/s.
  double creep_damping_rate_per_s = 0.0;
  double creep_wheelset_lateral_m = 0.0;  ///< the lateral position where it is largest
  double load_factor = 1.0;
  double creep_limit_s = 0.0;  ///< the creep dashpot with the track's highest frequency
  double limit_s = 0.0;        ///< the smaller of frequency_limit_s and creep_limit_s
  /// "creep damping" or "natural frequency", whichever gives limit_s.
  std::string governing() const;
};

/// Estimates the limits at speed_mps with wheel loads of load_factor times the static ones.
/// `contact` may use an untabulated geometry (the estimate uses the online search).
StepLimits zhaiStepLimits(const VehicleModel& vehicle, const TrackModel& track,
                          const WheelRailContactModel& contact, double speed_mps,
                          double load_factor);

/// dt_s: auto's margins: the creep limit is taken at kAutoStepLoadFactor times the static wheel
/// loads (the paper scenarios reach 1.15 times static), and the step is at most kAutoStepMargin
/// times that limit.
constexpr double kAutoStepLoadFactor = 1.25;
constexpr double kAutoStepMargin = 0.9;

/// The automatic step for a limit (s): the largest 1 / (n output_rate_hz), n a whole number, at
/// most kAutoStepMargin times limit_s, so that the output samples fall on steps.
double automaticTimeStep(double limit_s, double output_rate_hz);

}  // namespace vtd

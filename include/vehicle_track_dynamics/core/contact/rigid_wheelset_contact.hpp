// The classic contact-geometry pre-processing of a profile pair: a rigid wheelset on undisplaced
// rails (both wheels touching) and the equivalent conicity of EN 15302. Used by the analysis
// tool, the step-limit estimate and the validation report; the dynamic run does not need it.
#pragma once

#include "vehicle_track_dynamics/core/contact/contact_geometry.hpp"

namespace vtd {

/// Rigid contact of a whole wheelset on undisplaced rails: roll and vertical position such that
/// both wheels touch.
struct RigidWheelsetContact {
  double lateral_m = 0.0;
  double roll_rad = 0.0;
  double vertical_m = 0.0;
  ContactGeometry left, right;
  double rollingRadiusDifference() const { return left.rolling_radius_m - right.rolling_radius_m; }
};

/// Both wheels in contact on undisplaced rails at lateral displacement y (m) and yaw (rad), by
/// the online search.
RigidWheelsetContact solveRigidWheelset(const WheelRailGeometry& geometry, double lateral_m,
                                        double yaw_rad = 0.0);

/// Equivalent conicity by EN 15302: the kinematic (Klingel) motion
/// y'' = -dr(y) / (2 r0 e0) integrated along the track for amplitude A (m), its wavelength L,
/// and gamma_e = r0 e0 (2 pi / L)^2, with e0 half the distance of the centred contact points.
double equivalentConicity(const WheelRailGeometry& geometry, double amplitude_m);

}  // namespace vtd

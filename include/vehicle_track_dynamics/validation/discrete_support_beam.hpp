// Independent reference solutions for the track model, used by the tests and by the validation
// report. They share no code with TrackModel.
#pragma once

#include <utility>
#include <vector>

#include "vehicle_track_dynamics/core/track/track_parameters.hpp"

namespace vtd::validation {

/// Static vertical deflection (m, positive down) of one rail under a downward load (N) at
/// longitudinal position x_m of a simply supported rail of length (N_s + 1) L_s, with the load
/// applied at the same x on both rails (so no sleeper roll and no rail torsion). The rail is an
/// Euler beam discretised with cubic Hermite elements with nodes at every sleeper and at the
/// load; each sleeper carries the fastener (k_pv per rail seat) in series with its half of the
/// sleeper on the subgrade (k_2v per sleeper end). Point loads and springs act at nodes only,
/// so the finite-element solution is the exact solution of this discrete-support beam.
double discreteSupportDeflection(const TrackParameters& parameters, double load_n, double x_m);

/// The same solution at every beam node (both ends, the sleepers and the load): pairs of
/// (x m, deflection m positive down), ascending in x.
std::vector<std::pair<double, double>> discreteSupportDeflectionLine(
    const TrackParameters& parameters, double load_n, double x_m);

/// Winkler solution w = P beta / (2 k) of an infinite beam on a continuous foundation with the
/// modulus k = k_eq / L_s (k_eq: fastener and subgrade in series per rail seat).
double winklerDeflection(const TrackParameters& parameters, double load_n);

}  // namespace vtd::validation

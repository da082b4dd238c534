// Parameters of the two-layer ballasted track (paper Table 2), all in SI.
// Fastener values are per rail seat; subgrade values are per sleeper end (one rail seat), as in
// the two-layer model of Zhai and of Xiao et al. that the paper cites (see docs/MODEL.md).
#pragma once

#include <string>

#include "vehicle_track_dynamics/core/common/parameter_table.hpp"

namespace vtd {

struct RailParameters {
  double mass_per_length_kg_per_m = 60.64;           ///< m_r
  double youngs_modulus_pa = 2.059e11;               ///< E_r
  double shear_modulus_pa = 7.92e10;                 ///< G_r
  double density_kg_per_m3 = 7.86e3;                 ///< rho_r
  double vertical_bending_area_moment_m4 = 3.22e-5;  ///< I_ry (about the horizontal axis)
  double lateral_bending_area_moment_m4 = 5.24e-6;   ///< I_rz (about the vertical axis)
  double polar_area_moment_m4 = 3.74e-5;             ///< I_r0
  double torsion_constant_m4 = 2.47e-6;              ///< I_rt (Saint-Venant torsion constant)
  double head_above_twist_centre_m = 9.453e-2;       ///< h_r: lateral force lever
  double foot_below_twist_centre_m = 8.147e-2;       ///< a: lateral fastener force lever
  double fastener_half_spacing_m = 7.5e-2;       ///< b: half distance of vertical fastener forces
  double half_distance_between_rails_m = 0.755;  ///< d: rail centre lines at +/- d
};

struct SleeperParameters {
  double mass_kg = 237.0;               ///< m_s
  double spacing_m = 0.545;             ///< L_s
  double length_m = 2.5;                ///< l_s
  double roll_inertia_kgm2 = 123.4375;  ///< m_s l_s^2 / 12 (rigid bar; not in Table 2)
};

/// A spring-damper pair in the lateral and vertical direction.
struct SupportStage {
  double lateral_stiffness_n_per_m;
  double lateral_damping_ns_per_m;
  double vertical_stiffness_n_per_m;
  double vertical_damping_ns_per_m;
};

struct TrackParameters {
  std::string name = "ballasted_two_layer";
  RailParameters rail;
  SleeperParameters sleeper;
  SupportStage fastener{1.47e7, 2.6e4, 7.8e7, 5.0e4};     ///< per rail seat
  SupportStage subgrade{5.0e7, 4.0e4, 5.12e7, 2.0298e4};  ///< per sleeper end
  double gauge_m = 1.435;
  double rail_inclination = 1.0 / 40.0;  ///< cant as a slope (tan)
  double poisson_ratio = 0.3;            ///< wheel and rail
  double friction_coefficient = 0.35;    ///< wheel-rail
  /// epsilon: gap difference (m) over which the contact passes between two nearly equal gap
  /// minima (docs/MODEL.md, "Two nearly equal gap minima"); 0 is the paper's single point.
  double contact_branch_blend_gap_m = 0.5e-6;
  int modes_per_direction = 100;  ///< K, rail modes per bending/torsion direction
  int sleepers_in_window = 100;   ///< N_s, sleepers under the moving track window
};

/// The field table of TrackParameters.
const ParameterTable<TrackParameters>& trackParameterTable();

/// Reads a track file over the defaults and validates it; throws ConfigError listing every
/// problem.
TrackParameters loadTrackParameters(const std::string& path);
TrackParameters trackParametersFrom(const FlatDocument& document);
void validate(const TrackParameters& parameters, const FlatDocument& document,
              ErrorCollector& errors);

}  // namespace vtd

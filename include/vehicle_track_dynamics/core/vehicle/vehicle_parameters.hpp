// Parameters of the 35-DOF vehicle (paper Table 1), all in SI. Defaults are the CRH2 values.
#pragma once

#include <string>

#include "vehicle_track_dynamics/core/common/parameter_table.hpp"

namespace vtd {

/// Inertia of one rigid body.
struct RigidBodyInertia {
  double mass_kg;
  double roll_inertia_kgm2;   ///< about x (forward)
  double pitch_inertia_kgm2;  ///< about y (left)
  double yaw_inertia_kgm2;    ///< about z (up)
};

/// Linear spring-damper set of one suspension stage, per axle side (primary) or per bogie side
/// (secondary), in the three track directions.
struct SuspensionStage {
  double longitudinal_stiffness_n_per_m;
  double lateral_stiffness_n_per_m;
  double vertical_stiffness_n_per_m;
  double longitudinal_damping_ns_per_m;
  double lateral_damping_ns_per_m;
  double vertical_damping_ns_per_m;
};

/// All vehicle data. Geometry names follow Table 1 of Wang, Zhang, Ouyang (2017).
struct VehicleParameters {
  std::string name = "CRH2";
  RigidBodyInertia car_body{28800.0, 93312.0, 1411200.0, 1331712.0};
  RigidBodyInertia frame{2600.0, 2106.0, 1424.0, 2600.0};
  RigidBodyInertia wheelset{1728.0, 740.0, 115.0, 740.0};
  SuspensionStage primary{13.7e6, 5.49e6, 1.244e6, 13.7e3, 5.49e3, 19.6e3};
  SuspensionStage secondary{159.7e3, 159.7e3, 990.8e3, 245e3, 58.8e3, 9.8e3};
  double half_bogie_centre_distance_m = 8.75;       ///< l_c
  double half_wheelbase_m = 1.25;                   ///< l_t
  double half_contact_distance_m = 0.7465;          ///< d_0
  double half_primary_lateral_distance_m = 1.0;     ///< d_w
  double half_secondary_lateral_distance_m = 1.23;  ///< d_s
  double frame_cg_above_primary_m = 0.08;           ///< h_tw
  double secondary_above_frame_cg_m = 0.49;         ///< h_bt
  double car_body_cg_above_secondary_m = 0.62;      ///< h_cb
  double nominal_wheel_radius_m = 0.43;             ///< r_0
  double gravity_mps2 = 9.81;                       ///< g
};

/// The field table of VehicleParameters (keys, units, ranges, meanings).
const ParameterTable<VehicleParameters>& vehicleParameterTable();

/// Reads a vehicle file over the CRH2 defaults and validates it; throws ConfigError listing
/// every problem.
VehicleParameters loadVehicleParameters(const std::string& path);

/// Same for a document already read (used for overrides and tests).
VehicleParameters vehicleParametersFrom(const FlatDocument& document);

/// Range and consistency checks; appends every problem to `errors`.
void validate(const VehicleParameters& parameters, const FlatDocument& document,
              ErrorCollector& errors);

}  // namespace vtd

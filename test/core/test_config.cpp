// Configuration loading and validation: shipped files load to the paper's values in SI; every
// bad input is rejected with a message naming the file, the key, the value and the valid range.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/track/track_parameters.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_parameters.hpp"

namespace vtd {
namespace {

const std::string kConfig = std::string(VTD_SOURCE_DIR) + "/config";

// Runs `action`, expects a ConfigError and returns its full message.
template <class Action>
std::string configErrorOf(Action action) {
  try {
    action();
  } catch (const ConfigError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ConfigError was thrown";
  return "";
}

TEST(Config, ShippedVehicleFileGivesTable1InSi) {
  const VehicleParameters p = loadVehicleParameters(kConfig + "/vehicles/crh2.yaml");
  EXPECT_EQ(p.name, "CRH2");
  EXPECT_DOUBLE_EQ(p.car_body.mass_kg, 28800.0);
  EXPECT_DOUBLE_EQ(p.car_body.yaw_inertia_kgm2, 1331712.0);
  EXPECT_DOUBLE_EQ(p.primary.longitudinal_stiffness_n_per_m, 13.7e6);
  EXPECT_DOUBLE_EQ(p.primary.vertical_damping_ns_per_m, 19.6e3);
  EXPECT_DOUBLE_EQ(p.secondary.vertical_stiffness_n_per_m, 990.8e3);
  EXPECT_DOUBLE_EQ(p.secondary.longitudinal_damping_ns_per_m, 245e3);
  EXPECT_DOUBLE_EQ(p.half_contact_distance_m, 0.7465);
  EXPECT_DOUBLE_EQ(p.nominal_wheel_radius_m, 0.43);
  EXPECT_DOUBLE_EQ(p.car_body_cg_above_secondary_m, 0.62);
}

TEST(Config, ShippedTrackFileGivesTable2InSi) {
  const TrackParameters p = loadTrackParameters(kConfig + "/tracks/ballasted_two_layer.yaml");
  EXPECT_DOUBLE_EQ(p.rail.mass_per_length_kg_per_m, 60.64);
  EXPECT_DOUBLE_EQ(p.rail.vertical_bending_area_moment_m4, 3.22e-5);
  EXPECT_DOUBLE_EQ(p.rail.half_distance_between_rails_m, 0.755);
  EXPECT_DOUBLE_EQ(p.fastener.vertical_stiffness_n_per_m, 7.8e7);
  EXPECT_DOUBLE_EQ(p.fastener.lateral_damping_ns_per_m, 2.6e4);
  EXPECT_DOUBLE_EQ(p.subgrade.vertical_damping_ns_per_m, 20.298e3);
  EXPECT_DOUBLE_EQ(p.rail_inclination, 0.025);
  EXPECT_EQ(p.modes_per_direction, 100);
  EXPECT_EQ(p.sleepers_in_window, 100);
}

TEST(Config, UnknownKeyIsRejectedWithFileLineAndKey) {
  const std::string message = configErrorOf([] {
    vehicleParametersFrom(parseFlatYaml("car_body:\n  mass: 28800 kg\n  colour: red\n", "v.yaml"));
  });
  EXPECT_NE(message.find("v.yaml:3: key 'car_body.colour': unknown key (value 'red')"),
            std::string::npos)
      << message;
}

TEST(Config, NegativeMassNamesKeyValueAndRange) {
  const std::string message = configErrorOf(
      [] { vehicleParametersFrom(parseFlatYaml("car_body:\n  mass: -1 kg\n", "v.yaml")); });
  EXPECT_NE(message.find("v.yaml:2: key 'car_body.mass': value -1 kg is out of range; valid "
                         "range (0, inf] kg (car body mass)"),
            std::string::npos)
      << message;
}

TEST(Config, WrongUnitIsRejected) {
  const std::string message = configErrorOf(
      [] { vehicleParametersFrom(parseFlatYaml("frame:\n  mass: 2600 kN/m\n", "v.yaml")); });
  EXPECT_NE(message.find("v.yaml:2: key 'frame.mass': unit 'kN/m' is not a unit of this "
                         "quantity; accepted: 'kg' 't'"),
            std::string::npos)
      << message;
}

TEST(Config, EveryErrorIsCollectedInOneReport) {
  try {
    trackParametersFrom(
        parseFlatYaml("rail:\n  mass_per_length: 0 kg/m\n  colour: red\n"
                      "sleeper:\n  spacing: 5 m\nmodel:\n"
                      "  modes_per_direction: 120\n  sleepers_in_window: 100\n",
                      "t.yaml"));
    FAIL() << "no ConfigError";
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    ASSERT_EQ(error.problems().size(), 4u) << message;
    EXPECT_NE(message.find("4 configuration errors"), std::string::npos);
    EXPECT_NE(message.find("key 'rail.colour': unknown key"), std::string::npos) << message;
    EXPECT_NE(message.find("key 'rail.mass_per_length': value 0 kg/m is out of range; valid "
                           "range (0, inf] kg/m"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("key 'sleeper.spacing': value 5 m is out of range; valid range "
                           "[0.3, 1] m"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("t.yaml:7: key 'model.modes_per_direction': value 120 is out of "
                           "range; valid range [1, model.sleepers_in_window = 100]"),
              std::string::npos)
        << message;
  }
}

TEST(Config, InconsistentGeometryIsRejected) {
  const std::string message = configErrorOf(
      [] { vehicleParametersFrom(parseFlatYaml("geometry:\n  half_wheelbase: 9 m\n", "v.yaml")); });
  EXPECT_NE(message.find("key 'geometry.half_wheelbase': value 9 m must be smaller than "
                         "geometry.half_bogie_centre_distance"),
            std::string::npos)
      << message;
}

TEST(Config, MissingFileAndBadYamlAreReported) {
  EXPECT_NE(configErrorOf([] {
              loadVehicleParameters("/nonexistent/v.yaml");
            }).find("/nonexistent/v.yaml: cannot open file"),
            std::string::npos);
  EXPECT_NE(configErrorOf([] { parseFlatYaml("a: [1, 2\n", "bad.yaml"); }).find("bad.yaml:"),
            std::string::npos);
  EXPECT_NE(configErrorOf([] {
              vehicleParametersFrom(parseFlatYaml("car_body: [1, 2]\n", "s.yaml"));
            }).find("key 'car_body' is a sequence"),
            std::string::npos);
}

TEST(Config, ParameterTablesDocumentEveryKey) {
  const std::string vehicle = vehicleParameterTable().markdown();
  EXPECT_NE(vehicle.find("| `primary.vertical_damping` | N s/m | [0, inf] |"), std::string::npos)
      << vehicle;
  const std::string track = trackParameterTable().markdown();
  EXPECT_NE(track.find("| `model.sleepers_in_window` | count | [20, 2000] |"), std::string::npos)
      << track;
}

}  // namespace
}  // namespace vtd

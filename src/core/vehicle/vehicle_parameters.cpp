#include "vehicle_track_dynamics/core/vehicle/vehicle_parameters.hpp"

namespace vtd {
namespace {

using P = VehicleParameters;
using B = RigidBodyInertia;
using S = SuspensionStage;

void addBody(ParameterTable<P>& t, const std::string& prefix, B P::*body,
             const std::string& label) {
  const Range positive = Range::positive();
  t.addReal(prefix + ".mass", body, &B::mass_kg, Dimension::kMass, positive, label + " mass");
  t.addReal(prefix + ".roll_inertia", body, &B::roll_inertia_kgm2, Dimension::kInertia, positive,
            label + " roll moment of inertia (about x)");
  t.addReal(prefix + ".pitch_inertia", body, &B::pitch_inertia_kgm2, Dimension::kInertia, positive,
            label + " pitch moment of inertia (about y)");
  t.addReal(prefix + ".yaw_inertia", body, &B::yaw_inertia_kgm2, Dimension::kInertia, positive,
            label + " yaw moment of inertia (about z)");
}

void addStage(ParameterTable<P>& t, const std::string& prefix, S P::*stage,
              const std::string& label) {
  const Range positive = Range::positive();
  const Range non_negative = Range::nonNegative();
  t.addReal(prefix + ".longitudinal_stiffness", stage, &S::longitudinal_stiffness_n_per_m,
            Dimension::kStiffness, positive, label + " longitudinal stiffness");
  t.addReal(prefix + ".lateral_stiffness", stage, &S::lateral_stiffness_n_per_m,
            Dimension::kStiffness, positive, label + " lateral stiffness");
  t.addReal(prefix + ".vertical_stiffness", stage, &S::vertical_stiffness_n_per_m,
            Dimension::kStiffness, positive, label + " vertical stiffness");
  t.addReal(prefix + ".longitudinal_damping", stage, &S::longitudinal_damping_ns_per_m,
            Dimension::kDamping, non_negative, label + " longitudinal damping");
  t.addReal(prefix + ".lateral_damping", stage, &S::lateral_damping_ns_per_m, Dimension::kDamping,
            non_negative, label + " lateral damping");
  t.addReal(prefix + ".vertical_damping", stage, &S::vertical_damping_ns_per_m, Dimension::kDamping,
            non_negative, label + " vertical damping");
}

}  // namespace

const ParameterTable<VehicleParameters>& vehicleParameterTable() {
  static const ParameterTable<P> table = [] {
    ParameterTable<P> t;
    const Range positive = Range::positive();
    const Range non_negative = Range::nonNegative();
    t.addText("name", &P::name, "vehicle name");
    addBody(t, "car_body", &P::car_body, "car body");
    addBody(t, "frame", &P::frame, "bogie frame");
    addBody(t, "wheelset", &P::wheelset, "wheelset");
    addStage(t, "primary", &P::primary, "primary suspension, per axle side:");
    addStage(t, "secondary", &P::secondary, "secondary suspension, per bogie side:");
    t.addReal("geometry.half_bogie_centre_distance", &P::half_bogie_centre_distance_m,
              Dimension::kLength, positive, "l_c, half the distance between bogie centres");
    t.addReal("geometry.half_wheelbase", &P::half_wheelbase_m, Dimension::kLength, positive,
              "l_t, half the bogie wheelbase");
    t.addReal("geometry.half_contact_distance", &P::half_contact_distance_m, Dimension::kLength,
              Range::openClosed(0.5, 1.0),
              "d_0, half the lateral distance between the nominal contact points");
    t.addReal("geometry.half_primary_lateral_distance", &P::half_primary_lateral_distance_m,
              Dimension::kLength, positive, "d_w, half the lateral primary spring spacing");
    t.addReal("geometry.half_secondary_lateral_distance", &P::half_secondary_lateral_distance_m,
              Dimension::kLength, positive, "d_s, half the lateral secondary spring spacing");
    t.addReal("geometry.frame_cg_above_primary", &P::frame_cg_above_primary_m, Dimension::kLength,
              non_negative,
              "h_tw, height of the frame centre of gravity above the primary springs");
    t.addReal("geometry.secondary_above_frame_cg", &P::secondary_above_frame_cg_m,
              Dimension::kLength, non_negative,
              "h_bt, height of the secondary springs above the frame centre of gravity");
    t.addReal("geometry.car_body_cg_above_secondary", &P::car_body_cg_above_secondary_m,
              Dimension::kLength, non_negative,
              "h_cb, height of the car body centre of gravity above the secondary springs");
    t.addReal("geometry.nominal_wheel_radius", &P::nominal_wheel_radius_m, Dimension::kLength,
              Range::openClosed(0.2, 0.8), "r_0, nominal rolling radius");
    t.addReal("gravity", &P::gravity_mps2, Dimension::kAcceleration, Range::closed(9.7, 9.9),
              "g, gravitational acceleration");
    return t;
  }();
  return table;
}

void validate(const VehicleParameters& parameters, const FlatDocument& document,
              ErrorCollector& errors) {
  vehicleParameterTable().validate(document, parameters, errors);
  if (parameters.half_wheelbase_m >= parameters.half_bogie_centre_distance_m) {
    errors.add(locate(document, "geometry.half_wheelbase") + ": value " +
               formatValue(parameters.half_wheelbase_m) +
               " m must be smaller than geometry.half_bogie_centre_distance (" +
               formatValue(parameters.half_bogie_centre_distance_m) +
               " m): the bogies would overlap");
  }
}

VehicleParameters vehicleParametersFrom(const FlatDocument& document) {
  return readAndValidate(document, vehicleParameterTable(),
                         [](const VehicleParameters& values, const FlatDocument& doc,
                            ErrorCollector& errors) { validate(values, doc, errors); });
}

VehicleParameters loadVehicleParameters(const std::string& path) {
  return vehicleParametersFrom(loadFlatYaml(path));
}

}  // namespace vtd

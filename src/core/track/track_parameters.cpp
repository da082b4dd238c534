#include "vehicle_track_dynamics/core/track/track_parameters.hpp"

namespace vtd {
namespace {

using P = TrackParameters;
using R = RailParameters;
using L = SleeperParameters;
using S = SupportStage;

void addStage(ParameterTable<P>& t, const std::string& prefix, S P::*stage,
              const std::string& label) {
  const Range positive = Range::positive();
  const Range non_negative = Range::nonNegative();
  t.addReal(prefix + ".lateral_stiffness", stage, &S::lateral_stiffness_n_per_m,
            Dimension::kStiffness, positive, label + " lateral stiffness");
  t.addReal(prefix + ".lateral_damping", stage, &S::lateral_damping_ns_per_m, Dimension::kDamping,
            non_negative, label + " lateral damping");
  t.addReal(prefix + ".vertical_stiffness", stage, &S::vertical_stiffness_n_per_m,
            Dimension::kStiffness, positive, label + " vertical stiffness");
  t.addReal(prefix + ".vertical_damping", stage, &S::vertical_damping_ns_per_m, Dimension::kDamping,
            non_negative, label + " vertical damping");
}

}  // namespace

const ParameterTable<TrackParameters>& trackParameterTable() {
  static const ParameterTable<P> table = [] {
    ParameterTable<P> t;
    const Range positive = Range::positive();
    t.addText("name", &P::name, "track name");
    t.addReal("rail.mass_per_length", &P::rail, &R::mass_per_length_kg_per_m,
              Dimension::kMassPerLength, positive, "m_r, rail mass per metre");
    t.addReal("rail.youngs_modulus", &P::rail, &R::youngs_modulus_pa, Dimension::kPressure,
              positive, "E_r, Young's modulus of the rail steel");
    t.addReal("rail.shear_modulus", &P::rail, &R::shear_modulus_pa, Dimension::kPressure, positive,
              "G_r, shear modulus of the rail steel");
    t.addReal("rail.density", &P::rail, &R::density_kg_per_m3, Dimension::kDensity, positive,
              "rho_r, density of the rail steel");
    t.addReal("rail.vertical_bending_area_moment", &P::rail, &R::vertical_bending_area_moment_m4,
              Dimension::kAreaMoment, positive, "I_ry, area moment for vertical bending");
    t.addReal("rail.lateral_bending_area_moment", &P::rail, &R::lateral_bending_area_moment_m4,
              Dimension::kAreaMoment, positive, "I_rz, area moment for lateral bending");
    t.addReal("rail.polar_area_moment", &P::rail, &R::polar_area_moment_m4, Dimension::kAreaMoment,
              positive, "I_r0, polar area moment (torsional inertia per unit density and length)");
    t.addReal("rail.torsion_constant", &P::rail, &R::torsion_constant_m4, Dimension::kAreaMoment,
              positive, "I_rt, Saint-Venant torsion constant");
    t.addReal("rail.head_above_twist_centre", &P::rail, &R::head_above_twist_centre_m,
              Dimension::kLength, Range::closed(0.0, 0.2),
              "h_r, height of the lateral wheel force above the twist centre");
    t.addReal("rail.foot_below_twist_centre", &P::rail, &R::foot_below_twist_centre_m,
              Dimension::kLength, Range::closed(0.0, 0.2),
              "a, depth of the rail foot (lateral fastener force) below the twist centre");
    t.addReal("rail.fastener_half_spacing", &P::rail, &R::fastener_half_spacing_m,
              Dimension::kLength, Range::closed(0.0, 0.2),
              "b, half the lateral distance between the two vertical fastener forces");
    t.addReal("rail.half_distance_between_rails", &P::rail, &R::half_distance_between_rails_m,
              Dimension::kLength, Range::closed(0.5, 1.0),
              "d, half the lateral distance between the rail centre lines");
    t.addReal("sleeper.mass", &P::sleeper, &L::mass_kg, Dimension::kMass, positive,
              "m_s, sleeper mass");
    t.addReal("sleeper.spacing", &P::sleeper, &L::spacing_m, Dimension::kLength,
              Range::closed(0.3, 1.0), "L_s, sleeper spacing");
    t.addReal("sleeper.length", &P::sleeper, &L::length_m, Dimension::kLength,
              Range::closed(1.5, 3.5), "l_s, sleeper length");
    t.addReal("sleeper.roll_inertia", &P::sleeper, &L::roll_inertia_kgm2, Dimension::kInertia,
              positive, "sleeper roll moment of inertia (m_s l_s^2/12 by default)");
    addStage(t, "fastener", &P::fastener, "rail fastener, per rail seat:");
    addStage(t, "subgrade", &P::subgrade, "sleeper-subgrade connection, per sleeper end:");
    t.addReal("gauge", &P::gauge_m, Dimension::kLength, Range::closed(1.0, 1.7), "track gauge");
    t.addReal("rail_inclination", &P::rail_inclination, Dimension::kDimensionless,
              Range::closed(0.0, 0.1), "rail cant as a slope (1/40 = 0.025)");
    t.addReal("wheel_rail.poisson_ratio", &P::poisson_ratio, Dimension::kDimensionless,
              Range::closed(0.0, 0.5), "Poisson's ratio of wheel and rail");
    t.addReal("wheel_rail.friction_coefficient", &P::friction_coefficient,
              Dimension::kDimensionless, Range::closed(0.0, 1.0),
              "wheel-rail friction coefficient");
    t.addReal("wheel_rail.branch_blend_gap", &P::contact_branch_blend_gap_m, Dimension::kLength,
              Range::closed(0.0, 1e-5),
              "epsilon, gap difference over which the contact passes between two nearly equal "
              "minima of the wheel-rail gap (0: the paper's single point)");
    t.addCount("model.modes_per_direction", &P::modes_per_direction, Range::closed(1, 2000),
               "K, rail modes per direction (lateral, vertical, torsion); at most the sleepers "
               "in the window");
    t.addCount("model.sleepers_in_window", &P::sleepers_in_window, Range::closed(20, 2000),
               "N_s, sleepers under the moving track window");
    return t;
  }();
  return table;
}

void validate(const TrackParameters& parameters, const FlatDocument& document,
              ErrorCollector& errors) {
  trackParameterTable().validate(document, parameters, errors);
  if (parameters.modes_per_direction > parameters.sleepers_in_window) {
    errors.add(locate(document, "model.modes_per_direction") + ": value " +
               formatValue(parameters.modes_per_direction) +
               " is out of range; valid range [1, model.sleepers_in_window = " +
               formatValue(parameters.sleepers_in_window) +
               "]: more modes than sleepers alias at the sleeper positions");
  }
  const double polar = parameters.rail.vertical_bending_area_moment_m4 +
                       parameters.rail.lateral_bending_area_moment_m4;
  if (std::abs(parameters.rail.polar_area_moment_m4 - polar) > 0.05 * polar) {
    errors.add(locate(document, "rail.polar_area_moment") + ": value " +
               formatValue(parameters.rail.polar_area_moment_m4) +
               " m^4 differs by more than 5 % from I_ry + I_rz = " + formatValue(polar) + " m^4");
  }
}

TrackParameters trackParametersFrom(const FlatDocument& document) {
  return readAndValidate(document, trackParameterTable(),
                         [](const TrackParameters& values, const FlatDocument& doc,
                            ErrorCollector& errors) { validate(values, doc, errors); });
}

TrackParameters loadTrackParameters(const std::string& path) {
  return trackParametersFrom(loadFlatYaml(path));
}

}  // namespace vtd

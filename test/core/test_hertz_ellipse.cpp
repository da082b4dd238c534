// Hertz contact ellipse: elliptic integrals, the tabulated m, n, delta coefficients against an
// independent table and the classic values, the wheel-rail examples, the sphere formula,
// symmetry, clamping of conformal geometry, load scaling and Zhai's constant G of Eq. (22).
// Reference numbers are copied from reference-data/contact/ (outside the repository).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/contact/hertz_ellipse.hpp"
#include "vehicle_track_dynamics/core/contact/hertz_normal_force.hpp"

namespace vtd {
namespace {

constexpr double kPi = 3.14159265358979323846;

const HertzEllipseSolver& solver() {
  static const HertzEllipseSolver instance;
  return instance;
}

double relativeError(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

// Three significant digits, for RecordProperty of small errors.
std::string significant(double value) {
  std::ostringstream text;
  text << std::setprecision(3) << value;
  return text.str();
}

// Hertz_m_n_vs_theta.csv: theta_deg, m, n, b_over_a, delta_coef (5 decimals).
struct ThetaRow {
  double theta_deg, m, n, b_over_a, delta_coefficient;
};
constexpr ThetaRow kThetaTable[] = {
    {5, 11.23806, 0.23814, 0.02119, 0.29689}, {10, 6.61146, 0.31098, 0.04704, 0.42801},
    {15, 4.80769, 0.36571, 0.07607, 0.52526}, {20, 3.81601, 0.41215, 0.10801, 0.60384},
    {25, 3.17882, 0.45397, 0.14281, 0.66981}, {30, 2.73065, 0.49306, 0.18057, 0.72631},
    {35, 2.39613, 0.53057, 0.22143, 0.77521}, {40, 2.13571, 0.56729, 0.26562, 0.81774},
    {45, 1.92646, 0.60383, 0.31344, 0.85471}, {50, 1.75415, 0.64069, 0.36524, 0.88674},
    {55, 1.60941, 0.67830, 0.42146, 0.91426}, {60, 1.48582, 0.71710, 0.48263, 0.93759},
    {65, 1.37883, 0.75749, 0.54937, 0.95699}, {70, 1.28507, 0.79990, 0.62246, 0.97264},
    {75, 1.20204, 0.84481, 0.70281, 0.98468}, {80, 1.12782, 0.89272, 0.79155, 0.99321},
    {85, 1.06087, 0.94422, 0.89004, 0.99831}, {90, 1.00000, 1.00000, 1.00000, 1.00000},
};

// Hertz_wheel_rail_examples.csv: conical tread (no transverse wheel curvature) on a rail crown
// of radius Rr, straight rail, E = 210 GPa and nu = 0.3 for both bodies.
struct WheelRailRow {
  double wheel_radius_m, rail_radius_m, normal_force_kn;
  double a_mm, b_mm, peak_pressure_mpa, approach_um, g_equivalent, g_zhai, stiffness_n_per_m;
};
constexpr WheelRailRow kWheelRailExamples[] = {
    {0.43, 0.30, 50, 5.5000, 4.3271, 1003.1, 66.381, 4.8910e-08, 4.2534e-08, 1.1298e+09},
    {0.43, 0.30, 70, 6.1528, 4.8407, 1122.2, 83.073, 4.8910e-08, 4.2534e-08, 1.2639e+09},
    {0.43, 0.30, 100, 6.9296, 5.4518, 1263.8, 105.373, 4.8910e-08, 4.2534e-08, 1.4235e+09},
    {0.43, 0.08, 50, 6.5782, 2.1722, 1670.7, 79.809, 5.8803e-08, 4.2534e-08, 9.3975e+08},
    {0.43, 0.08, 70, 7.3590, 2.4301, 1869.0, 99.878, 5.8803e-08, 4.2534e-08, 1.0513e+09},
    {0.43, 0.08, 100, 8.2880, 2.7368, 2104.9, 126.688, 5.8803e-08, 4.2534e-08, 1.1840e+09},
    {0.46, 0.30, 50, 5.6842, 4.2758, 982.3, 65.591, 4.8328e-08, 4.2206e-08, 1.1435e+09},
    {0.46, 0.30, 70, 6.3589, 4.7833, 1098.8, 82.085, 4.8328e-08, 4.2206e-08, 1.2792e+09},
    {0.46, 0.30, 100, 7.1617, 5.3872, 1237.6, 104.119, 4.8328e-08, 4.2206e-08, 1.4407e+09},
    {0.46, 0.08, 50, 6.7797, 2.1436, 1642.7, 78.681, 5.7973e-08, 4.2206e-08, 9.5321e+08},
    {0.46, 0.08, 70, 7.5844, 2.3981, 1837.6, 98.467, 5.7973e-08, 4.2206e-08, 1.0663e+09},
    {0.46, 0.08, 100, 8.5419, 2.7008, 2069.6, 124.899, 5.7973e-08, 4.2206e-08, 1.2010e+09},
};

ContactCurvatures conicalTreadOnCrown(double wheel_radius_m, double rail_radius_m) {
  ContactCurvatures curvatures;
  curvatures.wheel_longitudinal_per_m = 1.0 / wheel_radius_m;
  curvatures.rail_lateral_per_m = 1.0 / rail_radius_m;
  return curvatures;
}

TEST(HertzEllipse, EllipticIntegralsMatchKnownValues) {
  // K and E at e^2 = 0.5 and 0.99 (mpmath ellipk, ellipe, 20 digits), and the circle.
  const CompleteEllipticIntegrals half = completeEllipticIntegrals(std::sqrt(0.5));
  EXPECT_NEAR(half.first_kind, 1.8540746773013719, 1e-15);
  EXPECT_NEAR(half.second_kind, 1.3506438810476755, 1e-15);
  const CompleteEllipticIntegrals elongated = completeEllipticIntegrals(0.1);
  EXPECT_NEAR(elongated.first_kind, 3.6956373629898742, 1e-14);
  EXPECT_NEAR(elongated.second_kind, 1.0159935450252239, 1e-15);
  const CompleteEllipticIntegrals circle = completeEllipticIntegrals(1.0);
  EXPECT_DOUBLE_EQ(circle.first_kind, kPi / 2);
  EXPECT_DOUBLE_EQ(circle.second_kind, kPi / 2);
  // Legendre's relation E K' + E' K - K K' = pi / 2 ties modulus and complementary modulus.
  for (double modulus : {0.01, 0.3, 0.7, 0.999}) {
    const double complement = std::sqrt(1.0 - modulus * modulus);
    const CompleteEllipticIntegrals at = completeEllipticIntegrals(complement);
    const CompleteEllipticIntegrals prime = completeEllipticIntegrals(modulus);
    EXPECT_NEAR(at.second_kind * prime.first_kind + prime.second_kind * at.first_kind -
                    at.first_kind * prime.first_kind,
                kPi / 2, 1e-13)
        << "modulus " << modulus;
  }
  EXPECT_THROW(completeEllipticIntegrals(0.0), ModelError);
}

TEST(HertzEllipse, CoefficientsMatchReferenceTable) {
  // 0.2 % covers the 5-decimal rounding of the CSV (2e-4 relative at b/a = 0.02119).
  const char* const names[] = {"m", "n", "b_over_a", "delta_coefficient"};
  double worst[4] = {};
  for (const ThetaRow& row : kThetaTable) {
    const HertzEllipseSolver::Coefficients value = solver().coefficients(row.theta_deg);
    const double errors[] = {relativeError(value.m, row.m), relativeError(value.n, row.n),
                             relativeError(value.n / value.m, row.b_over_a),
                             relativeError(value.delta_coefficient, row.delta_coefficient)};
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(errors[i], 2e-3) << names[i] << " at theta " << row.theta_deg;
      worst[i] = std::max(worst[i], errors[i]);
    }
  }
  for (int i = 0; i < 4; ++i) {
    RecordProperty(std::string("worst_relative_error_") + names[i], significant(worst[i]));
  }
  const HertzEllipseSolver::Coefficients circle = solver().coefficients(90.0);
  EXPECT_NEAR(circle.m, 1.0, 1e-12);
  EXPECT_NEAR(circle.n, 1.0, 1e-12);
  EXPECT_NEAR(circle.delta_coefficient, 1.0, 1e-12);
}

TEST(HertzEllipse, CoefficientsMatchClassicTable) {
  // Classic Hertz tables (e.g. Johnson; Timoshenko and Goodier), 3-4 significant digits.
  const HertzEllipseSolver::Coefficients at30 = solver().coefficients(30.0);
  EXPECT_LT(relativeError(at30.m, 2.731), 2e-3);
  EXPECT_LT(relativeError(at30.n, 0.493), 2e-3);
  const HertzEllipseSolver::Coefficients at60 = solver().coefficients(60.0);
  EXPECT_LT(relativeError(at60.m, 1.486), 2e-3);
  EXPECT_LT(relativeError(at60.n, 0.717), 2e-3);
}

TEST(HertzEllipse, TableMatchesDirectSolution) {
  // Interpolation error of the table over its whole range, sampled between the nodes.
  const double theta_min = HertzEllipseSolver::thetaMinDeg();
  EXPECT_NEAR(theta_min, 3.6225, 1e-4);  // cos(theta) = 0.999 / 1.001
  double worst = 0.0;
  constexpr int kSamples = 3001;
  for (int i = 0; i < kSamples; ++i) {
    const double theta = theta_min + (90.0 - theta_min) * i / (kSamples - 1);
    const HertzEllipseSolver::Coefficients table = solver().coefficients(theta);
    const HertzEllipseSolver::Coefficients direct = hertzCoefficientsDirect(theta);
    worst = std::max({worst, relativeError(table.m, direct.m), relativeError(table.n, direct.n),
                      relativeError(table.delta_coefficient, direct.delta_coefficient)});
  }
  EXPECT_LT(worst, 1e-7);
  RecordProperty("worst_relative_interpolation_error", significant(worst));
  EXPECT_THROW(solver().coefficients(theta_min - 0.01), ModelError);
  EXPECT_THROW(solver().coefficients(90.01), ModelError);
}

TEST(HertzEllipse, WheelRailExamplesMatchReference) {
  const ElasticMaterial steel;
  const char* const names[] = {"a", "b", "peak_pressure", "approach", "stiffness"};
  double worst[5] = {};
  for (const WheelRailRow& row : kWheelRailExamples) {
    const HertzContact contact =
        solver().evaluate(conicalTreadOnCrown(row.wheel_radius_m, row.rail_radius_m),
                          row.normal_force_kn * 1e3, steel, steel);
    const std::string label = "Rw " + std::to_string(row.wheel_radius_m) + " Rr " +
                              std::to_string(row.rail_radius_m) + " N " +
                              std::to_string(row.normal_force_kn) + " kN";
    EXPECT_FALSE(contact.curvature_clamped) << label;
    const double errors[] = {
        relativeError(contact.a_m, row.a_mm * 1e-3),
        relativeError(contact.b_m, row.b_mm * 1e-3),
        relativeError(contact.peak_pressure_pa, row.peak_pressure_mpa * 1e6),
        relativeError(contact.approach_m, row.approach_um * 1e-6),
        relativeError(contact.stiffness_n_per_m, row.stiffness_n_per_m),
    };
    for (int i = 0; i < 5; ++i) {
      EXPECT_LT(errors[i], 2e-2) << names[i] << ", " << label;
      worst[i] = std::max(worst[i], errors[i]);
    }
  }
  for (int i = 0; i < 5; ++i) {
    RecordProperty(std::string("worst_relative_error_") + names[i], significant(worst[i]));
  }
}

TEST(HertzEllipse, CircularContactMatchesSphereFormula) {
  // Equal relative curvatures A = B split unevenly between the bodies, two materials.
  ContactCurvatures curvatures;
  curvatures.wheel_longitudinal_per_m = 2.0;
  curvatures.rail_longitudinal_per_m = 0.5;
  curvatures.wheel_lateral_per_m = 1.5;
  curvatures.rail_lateral_per_m = 1.0;
  const ElasticMaterial steel;
  const ElasticMaterial softer{1.0e11, 0.25};
  const double normal_n = 80e3;
  const double relative_radius_m = 1.0 / (2.0 * 1.25);
  const double effective_modulus_pa =
      1.0 / ((1.0 - 0.3 * 0.3) / 2.1e11 + (1.0 - 0.25 * 0.25) / 1.0e11);
  const double radius_m =
      std::cbrt(3.0 * normal_n * relative_radius_m / (4.0 * effective_modulus_pa));
  const HertzContact contact = solver().evaluate(curvatures, normal_n, steel, softer);
  EXPECT_LT(relativeError(contact.a_m, radius_m), 1e-3);
  EXPECT_LT(relativeError(contact.b_m, radius_m), 1e-3);
  EXPECT_LT(relativeError(contact.approach_m, radius_m * radius_m / relative_radius_m), 1e-3);
  EXPECT_LT(
      relativeError(contact.peak_pressure_pa, 3.0 * normal_n / (2.0 * kPi * radius_m * radius_m)),
      1e-3);
  RecordProperty("relative_error_a", significant(relativeError(contact.a_m, radius_m)));
  RecordProperty(
      "relative_error_approach",
      significant(relativeError(contact.approach_m, radius_m * radius_m / relative_radius_m)));
}

TEST(HertzEllipse, SwappingCurvatureDirectionsSwapsSemiAxes) {
  const ElasticMaterial steel;
  for (double rail_radius_m : {0.08, 0.30, 0.43, 1.0, 5.0}) {
    const ContactCurvatures original = conicalTreadOnCrown(0.43, rail_radius_m);
    ContactCurvatures swapped;
    swapped.wheel_lateral_per_m = original.wheel_longitudinal_per_m;
    swapped.rail_longitudinal_per_m = original.rail_lateral_per_m;
    const HertzContact forward = solver().evaluate(original, 70e3, steel, steel);
    const HertzContact backward = solver().evaluate(swapped, 70e3, steel, steel);
    EXPECT_DOUBLE_EQ(forward.a_m, backward.b_m) << rail_radius_m;
    EXPECT_DOUBLE_EQ(forward.b_m, backward.a_m) << rail_radius_m;
    EXPECT_DOUBLE_EQ(forward.approach_m, backward.approach_m) << rail_radius_m;
    EXPECT_DOUBLE_EQ(forward.peak_pressure_pa, backward.peak_pressure_pa) << rail_radius_m;
    // The semi-axis along the direction of smaller relative curvature is the larger one.
    EXPECT_EQ(forward.a_m > forward.b_m, rail_radius_m < 0.43) << rail_radius_m;
  }
}

TEST(HertzEllipse, ConformalGeometryIsClampedAndFlagged) {
  const ElasticMaterial steel;
  // Concave flange root (radius 15.5 mm) on a 16 mm gauge corner: B < 0, outside Hertz.
  ContactCurvatures flange_root;
  flange_root.wheel_longitudinal_per_m = 2.0;
  flange_root.wheel_lateral_per_m = -1.0 / 0.0155;
  flange_root.rail_lateral_per_m = 1.0 / 0.016;
  const HertzContact clamped = solver().evaluate(flange_root, 50e3, steel, steel);
  EXPECT_TRUE(clamped.curvature_clamped);
  // It is the contact at B = kMinCurvatureRatio A (here A = 1 / m), where clamping has just
  // not set in.
  ContactCurvatures limit;
  limit.wheel_longitudinal_per_m = 2.0;
  limit.wheel_lateral_per_m = 2.0 * kMinCurvatureRatio;
  const HertzContact at_limit = solver().evaluate(limit, 50e3, steel, steel);
  EXPECT_FALSE(at_limit.curvature_clamped);
  EXPECT_DOUBLE_EQ(clamped.a_m, at_limit.a_m);
  EXPECT_DOUBLE_EQ(clamped.b_m, at_limit.b_m);
  EXPECT_GT(clamped.b_m, clamped.a_m);  // wide laterally, as a conformal contact is
  // A tiny positive B is clamped too; the flag holds at N = 0.
  limit.wheel_lateral_per_m *= 0.5;
  EXPECT_TRUE(solver().evaluate(limit, 50e3, steel, steel).curvature_clamped);
  EXPECT_TRUE(solver().evaluate(limit, 0.0, steel, steel).curvature_clamped);
  EXPECT_FALSE(
      solver().evaluate(conicalTreadOnCrown(0.43, 0.3), 50e3, steel, steel).curvature_clamped);
}

TEST(HertzEllipse, ZeroForceGivesZeroContact) {
  const ElasticMaterial steel;
  const HertzContact contact = solver().evaluate(conicalTreadOnCrown(0.43, 0.3), 0.0, steel, steel);
  EXPECT_EQ(contact.a_m, 0.0);
  EXPECT_EQ(contact.b_m, 0.0);
  EXPECT_EQ(contact.peak_pressure_pa, 0.0);
  EXPECT_EQ(contact.approach_m, 0.0);
  EXPECT_EQ(contact.stiffness_n_per_m, 0.0);
  EXPECT_FALSE(contact.curvature_clamped);
}

TEST(HertzEllipse, LoadScalingFollowsHertz) {
  // a, b, p0 and the stiffness grow as N^(1/3), the approach as N^(2/3).
  const ElasticMaterial steel;
  const ContactCurvatures curvatures = conicalTreadOnCrown(0.43, 0.08);
  const double low_n = 20e3;
  const double high_n = 130e3;
  const HertzContact low = solver().evaluate(curvatures, low_n, steel, steel);
  const HertzContact high = solver().evaluate(curvatures, high_n, steel, steel);
  const auto exponent = [&](double low_value, double high_value) {
    return std::log(high_value / low_value) / std::log(high_n / low_n);
  };
  EXPECT_NEAR(exponent(low.a_m, high.a_m), 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(exponent(low.b_m, high.b_m), 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(exponent(low.peak_pressure_pa, high.peak_pressure_pa), 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(exponent(low.approach_m, high.approach_m), 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(exponent(low.stiffness_n_per_m, high.stiffness_n_per_m), 1.0 / 3.0, 1e-9);
  // The linearised stiffness is the slope of N(delta).
  const double step_n = 1.0;
  const HertzContact above = solver().evaluate(curvatures, low_n + step_n, steel, steel);
  const HertzContact below = solver().evaluate(curvatures, low_n - step_n, steel, steel);
  EXPECT_LT(
      relativeError(2.0 * step_n / (above.approach_m - below.approach_m), low.stiffness_n_per_m),
      1e-6);
}

TEST(HertzEllipse, ApproachComparedWithZhaiConstant) {
  // Conical tread on the R300 crown, as Hertz_wheel_rail_examples.csv: G_equiv = delta / N^(2/3)
  // from exact Hertz against G = 3.86 r0^-0.115 1e-8 of Eq. (22). Zhai's constant is about 13 %
  // below (stiffer than) the exact Hertz value for this geometry.
  const ElasticMaterial steel;
  struct Case {
    double wheel_radius_m, g_equivalent, g_zhai;
    const char* property;
  };
  const Case cases[] = {{0.43, 4.8910e-08, 4.2534e-08, "g_equivalent_over_g_zhai_r0_430mm"},
                        {0.46, 4.8328e-08, 4.2206e-08, "g_equivalent_over_g_zhai_r0_460mm"}};
  for (const Case& reference : cases) {
    const double g_zhai = hertzConstant(reference.wheel_radius_m);
    EXPECT_LT(relativeError(g_zhai, reference.g_zhai), 1e-4);
    for (double normal_n : {50e3, 70e3, 100e3}) {
      const HertzContact contact = solver().evaluate(
          conicalTreadOnCrown(reference.wheel_radius_m, 0.30), normal_n, steel, steel);
      const double g_equivalent = contact.approach_m / std::cbrt(normal_n * normal_n);
      EXPECT_LT(relativeError(g_equivalent, reference.g_equivalent), 2e-3) << normal_n;
      if (normal_n == 70e3) {
        const double ratio = g_equivalent / g_zhai;
        EXPECT_NEAR(ratio, reference.g_equivalent / reference.g_zhai, 2e-3);
        RecordProperty(reference.property, std::to_string(ratio));
      }
    }
  }
}

TEST(HertzEllipse, InvalidInputThrows) {
  const ElasticMaterial steel;
  const ContactCurvatures tread = conicalTreadOnCrown(0.43, 0.3);
  EXPECT_THROW(solver().evaluate(tread, -1.0, steel, steel), ModelError);
  EXPECT_THROW(solver().evaluate(tread, std::nan(""), steel, steel), ModelError);
  EXPECT_THROW(solver().evaluate(tread, std::numeric_limits<double>::infinity(), steel, steel),
               ModelError);
  ContactCurvatures concave;
  concave.wheel_lateral_per_m = -1.0;
  EXPECT_THROW(solver().evaluate(concave, 1e3, steel, steel), ModelError);
  ContactCurvatures not_a_number = tread;
  not_a_number.rail_lateral_per_m = std::nan("");
  EXPECT_THROW(solver().evaluate(not_a_number, 1e3, steel, steel), ModelError);
  EXPECT_THROW(solver().evaluate(tread, 1e3, ElasticMaterial{0.0, 0.3}, steel), ModelError);
  EXPECT_THROW(solver().evaluate(tread, 1e3, steel, ElasticMaterial{2e11, 0.6}), ModelError);
  try {
    solver().evaluate(concave, -5.0, steel, steel);
    FAIL() << "no exception";
  } catch (const ModelError& error) {
    EXPECT_EQ(std::string(error.what()),
              "Hertz contact: normal force -5 N is not finite and >= 0; relative curvatures "
              "A = 0 1/m, B = -0.5 1/m must be finite with at least one > 0");
  }
}

}  // namespace
}  // namespace vtd

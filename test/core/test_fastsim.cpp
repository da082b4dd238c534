// FASTSIM and Kalker's coefficients: the table and its interpolation against the CSV columns,
// the linear regime against Kalker's linear theory, saturation, the continuous-limit curve,
// CONTACT's test vector, spin, symmetry, input checks and the absence of heap allocation.
// Reference numbers are copied from /work/shared/reference-data/contact/ (file named at each
// constant). Each test states its tolerance.
#include <gtest/gtest.h>
#include <malloc.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/contact/fastsim.hpp"
#include "vehicle_track_dynamics/validation/reference_data.hpp"

// Heap allocations are counted by the interposed malloc of allocation_counter.hpp.
#include "allocation_counter.hpp"

namespace vtd {
namespace {

// CONTACT examples/fastsim.inp (FASTSIM_testvector_CONTACT_fastsim_inp.csv): a = 8 mm, b = 4 mm,
// N = 82 kN, G = 82 GPa, nu = 0.28, mu = 0.3, eta = -6.25e-4, phi = 6.25e-4 rad/mm.
const ContactEllipse kEllipse{8e-3, 4e-3};
constexpr double kNormalForceN = 82e3;
constexpr double kShearModulusPa = 82e9;
constexpr double kPoissonRatio = 0.28;
constexpr double kFriction = 0.3;
constexpr Creepages kTestVectorCreepages = {0.0, -6.25e-4, 0.625};

FastsimSettings grid(int cells, int strips, TractionBound bound = TractionBound::kParabolic) {
  FastsimSettings settings;
  settings.longitudinal_cells = cells;
  settings.lateral_strips = strips;
  settings.bound = bound;
  return settings;
}

std::string formatted(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

double saturationForce() { return kFriction * kNormalForceN; }

// --- Kalker's coefficients ------------------------------------------------------------------

TEST(KalkerCoefficients, ReproduceTableAtNodes) {
  // Kalker_creep_coefficients_C11_C22_C23.csv, columns nu = 0, 0.25, 0.5. Exact up to the
  // rounding of the interpolation arithmetic (EXPECT_DOUBLE_EQ: 4 ulp).
  struct Node {
    double a_over_b, nu, c11, c22, c23;
  };
  const std::array<Node, 9> nodes = {{
      {0.1, 0.0, 2.51, 2.51, 0.334},
      {0.1, 0.5, 4.85, 2.53, 0.731},
      {0.3, 0.25, 3.44, 2.75, 0.715},
      {0.7, 0.5, 4.97, 3.48, 1.29},
      {1.0, 0.25, 4.12, 3.67, 1.47},
      {1 / 0.8, 0.0, 3.65, 3.65, 1.58},
      {2.0, 0.25, 5.10, 4.90, 2.62},
      {1 / 0.3, 0.5, 7.34, 7.51, 5.01},
      {10.0, 0.5, 12.9, 16.0, 18.0},
  }};
  for (const Node& node : nodes) {
    const KalkerCoefficients c = kalkerCoefficients(node.a_over_b, node.nu);
    EXPECT_DOUBLE_EQ(c.c11, node.c11) << "a/b " << node.a_over_b << " nu " << node.nu;
    EXPECT_DOUBLE_EQ(c.c22, node.c22) << "a/b " << node.a_over_b << " nu " << node.nu;
    EXPECT_DOUBLE_EQ(c.c23, node.c23) << "a/b " << node.a_over_b << " nu " << node.nu;
  }
}

TEST(KalkerCoefficients, MatchInterpolatedPoissonColumns) {
  // The CSV's nu = 0.28 and 0.30 columns (CONTACT's rule, 1/C quadratic in nu), printed with 4
  // decimals: tolerance 5e-5 (their rounding). Measured: at most 4.8e-5. Interpolating C
  // linearly between nu = 0.25 and 0.5 instead would differ by up to 2.5 %.
  struct Row {
    double min_ratio;  // min(a/b, b/a), as tabulated
    bool a_shorter;
    std::array<double, 3> at_028, at_030;  // C11, C22, C23
  };
  const std::array<Row, 19> rows = {{
      {0.1, true, {3.4413, 2.5212, 0.4956}, {3.5348, 2.5220, 0.5117}},
      {0.2, true, {3.4959, 2.6341, 0.6218}, {3.5852, 2.6368, 0.6350}},
      {0.3, true, {3.5611, 2.7578, 0.7315}, {3.6467, 2.7629, 0.7430}},
      {0.4, true, {3.6476, 2.8920, 0.8382}, {3.7303, 2.9000, 0.8488}},
      {0.5, true, {3.7335, 3.0256, 0.9435}, {3.8130, 3.0360, 0.9535}},
      {0.6, true, {3.8327, 3.1599, 1.0449}, {3.9115, 3.1732, 1.0552}},
      {0.7, true, {3.9197, 3.3035, 1.1555}, {3.9964, 3.3192, 1.1662}},
      {0.8, true, {4.0189, 3.4377, 1.2662}, {4.0949, 3.4563, 1.2773}},
      {0.9, true, {4.1176, 3.5719, 1.3769}, {4.1925, 3.5935, 1.3883}},
      {1.0, true, {4.2262, 3.7049, 1.4881}, {4.3000, 3.7285, 1.5003}},
      {0.9, false, {4.3254, 3.8491, 1.6099}, {4.3987, 3.8756, 1.6233}},
      {0.8, false, {4.4645, 4.0345, 1.7717}, {4.5371, 4.0647, 1.7864}},
      {0.7, false, {4.6444, 4.2612, 1.9753}, {4.7166, 4.2959, 1.9924}},
      {0.6, false, {4.8834, 4.5589, 2.2595}, {4.9549, 4.5990, 2.2795}},
      {0.5, false, {5.2037, 4.9715, 2.6566}, {5.2751, 5.0202, 2.6816}},
      {0.4, false, {5.6732, 5.5681, 3.2892}, {5.7442, 5.6284, 3.3228}},
      {0.3, false, {6.4461, 6.5160, 4.3931}, {6.5187, 6.5956, 4.4431}},
      {0.2, false, {7.8916, 8.3085, 6.7593}, {7.9678, 8.4247, 6.8484}},
      {0.1, false, {11.8324, 13.1121, 14.9449}, {11.9222, 13.3292, 15.1831}},
  }};
  constexpr double kTolerance = 5e-5;
  double worst = 0;
  for (const Row& row : rows) {
    const double a_over_b = row.a_shorter ? row.min_ratio : 1 / row.min_ratio;
    for (const auto& [nu, expected] : {std::pair{0.28, row.at_028}, std::pair{0.30, row.at_030}}) {
      const KalkerCoefficients c = kalkerCoefficients(a_over_b, nu);
      const std::array<double, 3> got = {c.c11, c.c22, c.c23};
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(got[k], expected[k], kTolerance) << "a/b " << a_over_b << " nu " << nu;
        worst = std::max(worst, std::abs(got[k] - expected[k]));
      }
    }
  }
  RecordProperty("max_abs_difference_nu028_nu030", formatted(worst));
}

TEST(KalkerCoefficients, InterpolatesLinearlyBetweenRows) {
  // Midway between the a/b = 0.4 and 0.5 rows at nu = 0: the mean (exact to rounding).
  const KalkerCoefficients c = kalkerCoefficients(0.45, 0.0);
  EXPECT_NEAR(c.c11, 0.5 * (2.78 + 2.88), 1e-12);
  EXPECT_NEAR(c.c23, 0.5 * (0.720 + 0.827), 1e-12);
}

TEST(KalkerCoefficients, RejectsValuesOutsideTheTable) {
  auto message = [](double a_over_b, double nu) {
    try {
      kalkerCoefficients(a_over_b, nu);
    } catch (const ModelError& error) {
      return std::string(error.what());
    }
    return std::string("no exception");
  };
  EXPECT_EQ(message(12, 0.3),
            "Kalker creep coefficients: a/b = 12 is outside the range of Kalker's Table E.3 "
            "[0.1, 10]");
  EXPECT_EQ(message(0.05, 0.3),
            "Kalker creep coefficients: a/b = 0.05 is outside the range of Kalker's Table E.3 "
            "[0.1, 10]");
  EXPECT_EQ(message(1, 0.6),
            "Kalker creep coefficients: nu = 0.6 is outside the range of Kalker's Table E.3 "
            "[0, 0.5]");
  EXPECT_EQ(message(1, -0.1),
            "Kalker creep coefficients: nu = -0.1 is outside the range of Kalker's Table E.3 "
            "[0, 0.5]");
  EXPECT_THROW(kalkerCoefficients(std::nan(""), 0.3), ModelError);
  EXPECT_NO_THROW(kalkerCoefficients(10 * (1 + 1e-12), 0.5));  // a rounding off the range end
}

TEST(KalkerFlexibilities, MatchContactsPureKalkerValues) {
  // FASTSIM_testvector_CONTACT_fastsim_inp.csv: pure Kalker L = (4.99957e-5, 5.23309e-5,
  // 4.07898e-5) mm^3/N (1e-9 m^3/N), 6 digits: tolerance 2e-6 relative.
  const Flexibilities l = kalkerFlexibilities(kEllipse, kShearModulusPa, kPoissonRatio);
  EXPECT_NEAR(l.l1 / 4.99957e-14, 1, 2e-6);
  EXPECT_NEAR(l.l2 / 5.23309e-14, 1, 2e-6);
  EXPECT_NEAR(l.l3 / 4.07898e-14, 1, 2e-6);
  EXPECT_THROW(kalkerFlexibilities({0, 4e-3}, kShearModulusPa, kPoissonRatio), ModelError);
  EXPECT_THROW(kalkerFlexibilities(kEllipse, -1, kPoissonRatio), ModelError);
}

// --- FASTSIM --------------------------------------------------------------------------------

TEST(Fastsim, SmallCreepageMatchesKalkersLinearTheory) {
  // u = G a b C11 xi / (mu N) = 0.005. Tolerance 1 %. With Kalker's flexibilities and strips of
  // the root-mean-square length the adhesion forces are exact on any grid, so what remains is
  // the simplified theory's own nonlinearity (the thin slip zone at the trailing edge):
  // measured Fx, Fy -0.010 % on 200 x 200 and 3e-16 on the default grid, whose cells do not
  // resolve that zone. The lateral force from spin (Kalker's C23 term, reproduced through L3):
  // -5e-6 on 200 x 200, -0.29 % on the default grid (its strips integrate a(y)^3 only
  // approximately).
  const KalkerCoefficients k = kalkerCoefficients(2.0, kPoissonRatio);
  const double c2 = kEllipse.a_m * kEllipse.b_m;
  const double c = std::sqrt(c2);
  const double xi = 0.005 * saturationForce() / (kShearModulusPa * c2 * k.c11);
  const double eta = 0.005 * saturationForce() / (kShearModulusPa * c2 * k.c22);
  const double phi = 0.005 * saturationForce() / (kShearModulusPa * c2 * c * k.c23);
  for (const auto& [name, settings] :
       {std::pair{"200x200", grid(200, 200)}, std::pair{"default", FastsimSettings{}}}) {
    const Fastsim fastsim(settings);
    auto evaluate = [&](const Creepages& creepages) {
      return fastsim.evaluate(kEllipse, kNormalForceN, creepages, kFriction, kShearModulusPa,
                              kPoissonRatio);
    };
    const double fx_error =
        evaluate({xi, 0, 0}).longitudinal_n / (-kShearModulusPa * c2 * k.c11 * xi) - 1;
    const double fy_error =
        evaluate({0, eta, 0}).lateral_n / (-kShearModulusPa * c2 * k.c22 * eta) - 1;
    const double spin_error =
        evaluate({0, 0, phi}).lateral_n / (-kShearModulusPa * c2 * c * k.c23 * phi) - 1;
    EXPECT_NEAR(fx_error, 0, 0.01) << name;
    EXPECT_NEAR(fy_error, 0, 0.01) << name;
    EXPECT_NEAR(spin_error, 0, 0.01) << name;
    RecordProperty(std::string("linear_error_fx_") + name, formatted(fx_error));
    RecordProperty(std::string("linear_error_fy_") + name, formatted(fy_error));
    RecordProperty(std::string("linear_error_fy_from_spin_") + name, formatted(spin_error));
  }
}

TEST(Fastsim, LargeCreepageSaturatesAtMuN) {
  // Creepage 0.1 (u about 55): every cell slips. Tolerance 0.5 % of mu N. The cells carry
  // exactly N, so |F| = mu N to rounding where all tractions are parallel (no spin); with spin
  // they are not, and |F| is 0.03 % below mu N (measured on both bounds and grids).
  for (const FastsimSettings& settings :
       {FastsimSettings{}, grid(200, 200), grid(10, 8, TractionBound::kElliptic)}) {
    const Fastsim fastsim(settings);
    for (const Creepages& creepages : {Creepages{0.1, 0, 0}, Creepages{0, 0.1, 0},
                                       Creepages{0.1, -0.1, 0}, Creepages{0.1, 0.1, 1.0}}) {
      const CreepForces f = fastsim.evaluate(kEllipse, kNormalForceN, creepages, kFriction,
                                             kShearModulusPa, kPoissonRatio);
      EXPECT_NEAR(std::hypot(f.longitudinal_n, f.lateral_n) / saturationForce(), 1, 0.005)
          << settings.longitudinal_cells << " x " << settings.lateral_strips;
    }
  }
  const CreepForces pure = Fastsim().evaluate(kEllipse, kNormalForceN, {0.1, 0, 0}, kFriction,
                                              kShearModulusPa, kPoissonRatio);
  EXPECT_LT(pure.longitudinal_n, 0);  // opposes the wheel's slip
  EXPECT_NEAR(pure.lateral_n, 0, 1e-9 * saturationForce());
}

TEST(Fastsim, MatchesContinuousLimitCurve) {
  // FASTSIM_parabolic_pure_longitudinal_exact.csv: parabolic bound, one flexibility
  // L1 = 8a/(3 C11 G), u = G a b C11 xi / (mu N). Tolerance 1 % of each value on 200 x 200
  // (measured 7e-5); on the default grid the largest difference is 0.43 % of mu N
  // (tolerance 1 % of mu N).
  const auto& curve = validation::kFastsimContinuousLimit;
  const KalkerCoefficients k = kalkerCoefficients(2.0, kPoissonRatio);
  const double l1 = kalkerFlexibilities(kEllipse, kShearModulusPa, kPoissonRatio).l1;
  const Fastsim fine(grid(200, 200));
  const Fastsim coarse;
  double worst_fine = 0;
  double worst_default = 0;
  for (const auto& [u, expected] : curve) {
    const double xi =
        u * saturationForce() / (kShearModulusPa * kEllipse.a_m * kEllipse.b_m * k.c11);
    const double on_fine =
        -fine.evaluate(kEllipse, kNormalForceN, {xi, 0, 0}, kFriction, {l1, l1, l1})
             .longitudinal_n /
        saturationForce();
    const double on_default =
        -coarse.evaluate(kEllipse, kNormalForceN, {xi, 0, 0}, kFriction, {l1, l1, l1})
             .longitudinal_n /
        saturationForce();
    EXPECT_NEAR(on_fine / expected, 1, 0.01) << "u = " << u;
    EXPECT_NEAR(on_default, expected, 0.01) << "u = " << u;
    worst_fine = std::max(worst_fine, std::abs(on_fine / expected - 1));
    worst_default = std::max(worst_default, std::abs(on_default - expected));
  }
  RecordProperty("continuous_limit_max_relative_error_200x200", formatted(worst_fine));
  RecordProperty("continuous_limit_max_error_over_muN_default", formatted(worst_default));
}

TEST(Fastsim, MatchesContactTestVector) {
  // FASTSIM_testvector_CONTACT_fastsim_inp.csv, with CONTACT's blended flexibilities
  // L = (4.937, 5.152, 4.090) 1e-5 mm^3/N. CONTACT refers force and creepage to the rail, so
  // Kalker's linear law keeps its signs and its N, N mm values compare directly. Rows: FASTSIM
  // 220 x 220, Fy and Mz. Tolerance 3 %; measured on 200 x 200: parabolic +0.9 % / -0.7 %,
  // elliptic -0.3 % / -1.6 %; on the default grid: parabolic -0.4 % / +1.4 %, elliptic -2.4 % /
  // +2.1 %. CONTACT's 44 x 44 rows differ from its own 220 x 220 ones by up to 6 % (first-order
  // grid error) and are not a target; extrapolated to zero cell size (first order) they agree
  // with 200 x 200 here to 0.1 % (tolerance 0.5 %).
  const Flexibilities contact_flexibilities = {4.937e-14, 5.152e-14, 4.090e-14};
  struct Row {
    TractionBound bound;
    double fy_44_n, mz_44_nmm, fy_220_n, mz_220_nmm;
  };
  const std::array<Row, 2> rows = {{
      {TractionBound::kParabolic, -15050.0, -39000.0, -15640.0, -37980.0},
      {TractionBound::kElliptic, -14800.0, -48290.0, -14650.0, -45300.0},
  }};
  constexpr double kExactFyN = -14940.0;  // CONTACT exact theory, case 1
  constexpr double kExactMzNmm = -48210.0;
  auto extrapolated = [](double coarse, double fine) {
    return fine + (fine - coarse) * 44.0 / (220.0 - 44.0);
  };
  for (const Row& row : rows) {
    const std::string name = row.bound == TractionBound::kParabolic ? "parabolic" : "elliptic";
    for (const auto& [grid_name, settings] :
         {std::pair{std::string("200x200"), grid(200, 200, row.bound)},
          std::pair{std::string("default_grid"), grid(10, 8, row.bound)}}) {
      const CreepForces f = Fastsim(settings).evaluate(
          kEllipse, kNormalForceN, kTestVectorCreepages, kFriction, contact_flexibilities);
      const double mz_nmm = 1e3 * f.spin_moment_nm;
      EXPECT_NEAR(f.lateral_n / row.fy_220_n, 1, 0.03) << name << " " << grid_name;
      EXPECT_NEAR(mz_nmm / row.mz_220_nmm, 1, 0.03) << name << " " << grid_name;
      if (grid_name == "200x200") {
        EXPECT_NEAR(f.lateral_n / extrapolated(row.fy_44_n, row.fy_220_n), 1, 0.005) << name;
        EXPECT_NEAR(mz_nmm / extrapolated(row.mz_44_nmm, row.mz_220_nmm), 1, 0.005) << name;
      }
      EXPECT_NEAR(f.longitudinal_n, 0, 1e-9 * saturationForce());
      // The gap to the exact theory is the simplified theory's, reported, not bounded.
      const std::string key = name + "_" + grid_name;
      RecordProperty("gap_to_exact_fy_" + key, formatted(f.lateral_n / kExactFyN - 1));
      RecordProperty("gap_to_exact_mz_" + key, formatted(mz_nmm / kExactMzNmm - 1));
    }
  }
}

TEST(Fastsim, PureSpinGivesLateralForceOfTheC23Sign) {
  // Positive spin: the wheel's rigid slip relative to the rail is V phi (-y, x). In the front
  // half (x > 0), where the adhesion traction builds up from the leading edge, the lateral slip
  // is positive, and the traction that opposes it is not undone before the trailing edge:
  // Fy = -G c^3 C23 phi < 0, the same sign as a positive lateral creepage gives (Kalker's
  // Fy = -G c^2 (C22 eta + c C23 phi)). By symmetry in y, Fx = 0; the moment opposes the spin.
  // Small spin (u = 0.01): within 1 % of -G c^3 C23 phi (measured -0.29 % on the default grid).
  // Large spin: |Fy| stays below mu N and the moment keeps its sign.
  const KalkerCoefficients k = kalkerCoefficients(2.0, kPoissonRatio);
  const double c = std::sqrt(kEllipse.a_m * kEllipse.b_m);
  const double linear_unit = kShearModulusPa * c * c * c * k.c23;  // N per (1/m)
  const double phi = 0.01 * saturationForce() / linear_unit;
  const Fastsim fastsim;
  const CreepForces small = fastsim.evaluate(kEllipse, kNormalForceN, {0, 0, phi}, kFriction,
                                             kShearModulusPa, kPoissonRatio);
  EXPECT_LT(small.lateral_n, 0);
  EXPECT_NEAR(small.lateral_n / (-linear_unit * phi), 1, 0.01);
  EXPECT_NEAR(small.longitudinal_n, 0, 1e-9 * saturationForce());
  EXPECT_LT(small.spin_moment_nm, 0);
  for (const double factor : {1.0, 3.0, 30.0}) {
    const CreepForces large = fastsim.evaluate(kEllipse, kNormalForceN, {0, 0, factor / c},
                                               kFriction, kShearModulusPa, kPoissonRatio);
    EXPECT_LT(large.lateral_n, 0) << factor;
    EXPECT_GT(large.lateral_n, -saturationForce()) << factor;
    EXPECT_LT(large.spin_moment_nm, 0) << factor;
  }
}

TEST(Fastsim, ZeroNormalForceGivesZeroForces) {
  // Exact zeros.
  const CreepForces f = Fastsim().evaluate(kEllipse, 0.0, {1e-3, 2e-3, 0.5}, kFriction,
                                           kShearModulusPa, kPoissonRatio);
  EXPECT_EQ(f.longitudinal_n, 0.0);
  EXPECT_EQ(f.lateral_n, 0.0);
  EXPECT_EQ(f.spin_moment_nm, 0.0);
}

TEST(Fastsim, ReversedCreepageReversesForces) {
  // Every step of the march is odd in the creepages, so the symmetry holds to rounding
  // (EXPECT_DOUBLE_EQ), in adhesion, partial and full slip, with both bounds and updates.
  for (const TractionBound bound : {TractionBound::kParabolic, TractionBound::kElliptic}) {
    for (const SlipUpdate update : {SlipUpdate::kMoebius, SlipUpdate::kProjection}) {
      FastsimSettings settings = grid(10, 8, bound);
      settings.slip_update = update;
      const Fastsim fastsim(settings);
      for (const double scale : {0.01, 1.0, 10.0}) {
        const Creepages forward = {scale * 3e-4, scale * -2e-4, scale * 0.3};
        const Creepages backward = {-forward.longitudinal, -forward.lateral, -forward.spin_per_m};
        const CreepForces f = fastsim.evaluate(kEllipse, kNormalForceN, forward, kFriction,
                                               kShearModulusPa, kPoissonRatio);
        const CreepForces r = fastsim.evaluate(kEllipse, kNormalForceN, backward, kFriction,
                                               kShearModulusPa, kPoissonRatio);
        EXPECT_DOUBLE_EQ(r.longitudinal_n, -f.longitudinal_n) << scale;
        EXPECT_DOUBLE_EQ(r.lateral_n, -f.lateral_n) << scale;
        EXPECT_DOUBLE_EQ(r.spin_moment_nm, -f.spin_moment_nm) << scale;
      }
    }
  }
}

TEST(Fastsim, MoebiusSlipUpdateConvergesAtSecondOrder) {
  // Lateral creepage against spin, three times CONTACT's test vector (most of the patch
  // slipping), against 400 x 400. Halving the cell size divides the Moebius update's error by
  // about 4 (measured 4.1 and 3.8) and the projection's by about 2 (1.9): require at least 3
  // and at most 2.5.
  const Creepages creepages = {0, 3 * kTestVectorCreepages.lateral,
                               3 * kTestVectorCreepages.spin_per_m};
  auto lateral = [&](int cells, SlipUpdate update) {
    FastsimSettings settings = grid(cells, cells);
    settings.slip_update = update;
    return Fastsim(settings)
        .evaluate(kEllipse, kNormalForceN, creepages, kFriction, kShearModulusPa, kPoissonRatio)
        .lateral_n;
  };
  const double reference = lateral(400, SlipUpdate::kMoebius);
  for (const SlipUpdate update : {SlipUpdate::kMoebius, SlipUpdate::kProjection}) {
    const double e20 = std::abs(lateral(20, update) - reference);
    const double e40 = std::abs(lateral(40, update) - reference);
    const double e80 = std::abs(lateral(80, update) - reference);
    if (update == SlipUpdate::kMoebius) {
      EXPECT_GT(e20 / e40, 3.0);
      EXPECT_GT(e40 / e80, 3.0);
    } else {
      EXPECT_LT(e20 / e40, 2.5);
      EXPECT_LT(e40 / e80, 2.5);
    }
  }
}

// Largest departure from local smoothness of Fx, Fy and Mz (N, N mm) over a creepage sweep
// creepagesAt(t), t in [t0, t1] sampled n times: |second difference| of neighbouring steps,
// with where it occurs.
struct Roughness {
  double value = 0.0;
  double t = 0.0;
};
template <typename CreepagesAt>
Roughness roughest(const Fastsim& fastsim, CreepagesAt creepagesAt, double t0, double t1, int n) {
  std::vector<std::array<double, 3>> f(n);
  for (int k = 0; k < n; ++k) {
    const CreepForces c =
        fastsim.evaluate(kEllipse, kNormalForceN, creepagesAt(t0 + (t1 - t0) * k / (n - 1.0)),
                         kFriction, kShearModulusPa, kPoissonRatio);
    f[k] = {c.longitudinal_n, c.lateral_n, 1e3 * c.spin_moment_nm};
  }
  Roughness worst;
  for (int channel = 0; channel < 3; ++channel) {
    for (int k = 2; k + 1 < n; ++k) {
      const auto step = [&](int i) { return f[i][channel] - f[i - 1][channel]; };
      const double value = std::abs(step(k) - 0.5 * (step(k - 1) + step(k + 1)));
      if (value > worst.value) worst = {value, t0 + (t1 - t0) * (k - 0.5) / (n - 1.0)};
    }
  }
  return worst;
}

TEST(Fastsim, MoebiusForcesAreContinuousInTheCreepages) {
  // An implicit coupling iterates the contact as a map of the forces, and a jump in the creep
  // force stalls it. Around the roughest point of a sweep through onset of slip and
  // re-adhesion under spin, sampling 500 times finer must shrink the roughness (a jump keeps
  // it: a switch between update rules inside a cell measured 0.998 and 1.0 here; the split of
  // each step into adhesion and sliding measures 0.002 and 0.005). Tolerance 0.05.
  const Fastsim fastsim(grid(10, 8));
  const auto check = [&](auto creepagesAt, const char* sweep) {
    constexpr int kSamples = 2001;
    constexpr double kSpacing = 1.0 / (kSamples - 1);
    const Roughness coarse = roughest(fastsim, creepagesAt, 0.0, 1.0, kSamples);
    const Roughness fine =
        roughest(fastsim, creepagesAt, coarse.t - 2 * kSpacing, coarse.t + 2 * kSpacing, kSamples);
    EXPECT_LT(fine.value, 0.05 * coarse.value) << sweep << " at t = " << coarse.t;
  };
  check(
      [](double t) {
        return Creepages{2e-4, -6.25e-4 * (0.05 + 4.0 * t), 0.625};
      },
      "lateral creepage with the test vector's spin");
  check([](double t) { return Creepages{1e-4, -3e-4, -2.0 + 4.0 * t}; }, "spin");
}

TEST(Fastsim, ValidatesSettingsAndInputs) {
  EXPECT_THROW(Fastsim(grid(1, 8)), ModelError);
  EXPECT_THROW(Fastsim(grid(10, 401)), ModelError);
  try {
    Fastsim fastsim(grid(10, 0));
    ADD_FAILURE() << "no exception";
  } catch (const ModelError& error) {
    EXPECT_EQ(std::string(error.what()), "FASTSIM: lateral_strips = 0 is outside [2, 400]");
  }
  const Fastsim fastsim;
  EXPECT_EQ(fastsim.settings().longitudinal_cells, 10);
  EXPECT_EQ(fastsim.settings().lateral_strips, 8);
  EXPECT_EQ(fastsim.settings().bound, TractionBound::kParabolic);
  const Flexibilities l = kalkerFlexibilities(kEllipse, kShearModulusPa, kPoissonRatio);
  EXPECT_THROW(fastsim.evaluate(kEllipse, -1.0, {}, kFriction, l), ModelError);
  EXPECT_THROW(fastsim.evaluate(kEllipse, std::nan(""), {}, kFriction, l), ModelError);
  EXPECT_THROW(fastsim.evaluate(kEllipse, kNormalForceN, {}, -0.1, l), ModelError);
  EXPECT_THROW(fastsim.evaluate({8e-3, 0}, kNormalForceN, {}, kFriction, l), ModelError);
  EXPECT_THROW(fastsim.evaluate(kEllipse, kNormalForceN, {}, kFriction, {l.l1, 0, l.l3}),
               ModelError);
}

TEST(Fastsim, EvaluationDoesNotAllocate) {
  // The counting hook must see an allocation made here, then the evaluations must make none.
  const Fastsim fastsim;
  const Flexibilities l = kalkerFlexibilities(kEllipse, kShearModulusPa, kPoissonRatio);
  allocations = 0;
  counting = true;
  void* volatile probe = std::malloc(64);
  counting = false;
  std::free(probe);
  ASSERT_EQ(allocations.load(), 1);
  allocations = 0;
  double sink = 0;
  counting = true;
  for (const double scale : {0.01, 1.0, 100.0}) {
    const Creepages creepages = {scale * 1e-4, scale * 2e-4, scale * 0.1};
    sink += fastsim.evaluate(kEllipse, kNormalForceN, creepages, kFriction, l).lateral_n;
    sink +=
        fastsim
            .evaluate(kEllipse, kNormalForceN, creepages, kFriction, kShearModulusPa, kPoissonRatio)
            .lateral_n;
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace vtd

#include "vehicle_track_dynamics/validation/fastsim_study.hpp"

#include "vehicle_track_dynamics/validation/reference_data.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "vehicle_track_dynamics/core/contact/kalker_coefficients.hpp"

namespace vtd::validation {
namespace {

// The normalised results depend only on a/b and nu once the creepage is scaled by u; these
// values set the scale.
constexpr double kShearModulusPa = 82e9;
constexpr double kPoissonRatio = 0.28;
constexpr double kNormalForceN = 82e3;
constexpr double kFriction = 0.3;
constexpr int kReferenceCells = 200;
// Selection rule for the default grid: largest force and moment error without and with spin.
constexpr double kRuleWithoutSpin = 0.005;
constexpr double kRuleWithSpin = 0.015;

// Tread contacts from Hertz_wheel_rail_examples.csv (rounded) and the two orientations of the
// CONTACT test-vector ellipse.
const std::array<ContactEllipse, 4> kEllipses = {{
    {4e-3, 8e-3},
    {6.93e-3, 5.45e-3},
    {8e-3, 4e-3},
    {8.29e-3, 2.74e-3},
}};
constexpr std::array<double, 5> kCreepageLevels = {0.03, 0.1, 0.3, 1.0, 3.0};

struct StudyCase {
  ContactEllipse ellipse;
  Flexibilities flexibilities;
  Creepages creepages;
  bool spin;
  double moment_scale_nm;  // mu N sqrt(a b)
};

std::vector<StudyCase> studyCases() {
  std::vector<StudyCase> cases;
  for (const ContactEllipse& ellipse : kEllipses) {
    const double c = std::sqrt(ellipse.a_m * ellipse.b_m);
    const KalkerCoefficients k = kalkerCoefficients(ellipse.a_m / ellipse.b_m, kPoissonRatio);
    const Flexibilities flexibilities =
        kalkerFlexibilities(ellipse, kShearModulusPa, kPoissonRatio);
    // Creepages at which Kalker's linear force reaches mu N.
    const double saturation = kFriction * kNormalForceN / (kShearModulusPa * c * c);
    const double xi = saturation / k.c11;
    const double eta = saturation / k.c22;
    const double phi = saturation / (c * k.c23);
    const double moment_scale = kFriction * kNormalForceN * c;
    for (const double u : kCreepageLevels) {
      const std::array<std::pair<Creepages, bool>, 6> mixes = {{
          {{u * xi, 0, 0}, false},
          {{0, u * eta, 0}, false},
          {{0.6 * u * xi, 0.8 * u * eta, 0}, false},
          {{0, 0, u * phi}, true},
          {{0, -0.5 * u * eta, u * phi}, true},
          {{0.5 * u * xi, 0.5 * u * eta, 0.5 * u * phi}, true},
      }};
      for (const auto& [creepages, spin] : mixes) {
        cases.push_back({ellipse, flexibilities, creepages, spin, moment_scale});
      }
    }
  }
  return cases;
}

std::vector<CreepForces> evaluateAll(const Fastsim& fastsim, const std::vector<StudyCase>& cases) {
  std::vector<CreepForces> forces;
  forces.reserve(cases.size());
  for (const StudyCase& c : cases) {
    forces.push_back(
        fastsim.evaluate(c.ellipse, kNormalForceN, c.creepages, kFriction, c.flexibilities));
  }
  return forces;
}

FastsimSettings gridSettings(int cells, int strips, TractionBound bound,
                             SlipUpdate update = SlipUpdate::kMoebius) {
  FastsimSettings settings;
  settings.longitudinal_cells = cells;
  settings.lateral_strips = strips;
  settings.bound = bound;
  settings.slip_update = update;
  return settings;
}

FastsimGridError gridError(const FastsimSettings& settings, const std::vector<StudyCase>& cases,
                           const std::vector<CreepForces>& reference) {
  const std::vector<CreepForces> forces = evaluateAll(Fastsim(settings), cases);
  FastsimGridError error;
  const double force_scale = kFriction * kNormalForceN;
  for (size_t k = 0; k < cases.size(); ++k) {
    const double force = std::hypot(forces[k].longitudinal_n - reference[k].longitudinal_n,
                                    forces[k].lateral_n - reference[k].lateral_n) /
                         force_scale;
    const double moment =
        std::abs(forces[k].spin_moment_nm - reference[k].spin_moment_nm) / cases[k].moment_scale_nm;
    double& force_max = cases[k].spin ? error.force_with_spin : error.force_without_spin;
    double& moment_max = cases[k].spin ? error.moment_with_spin : error.moment_without_spin;
    force_max = std::max(force_max, force);
    moment_max = std::max(moment_max, moment);
  }
  return error;
}

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string percent(double fraction) { return format("%.2f", 100 * fraction); }

const char* boundName(TractionBound bound) {
  return bound == TractionBound::kParabolic ? "parabolic" : "elliptic";
}

// CONTACT examples/fastsim.inp and its published output (examples/fastsim.ref_out), from
// FASTSIM_testvector_CONTACT_fastsim_inp.csv: a = 8 mm, b = 4 mm, N = 82 kN, G = 82 GPa,
// nu = 0.28, mu = 0.3, eta = -6.25e-4, phi = 6.25e-4 rad/mm. CONTACT gives the force on the
// rail for the creepage of the same body, so Kalker's linear law Fy = -G c^2 (C22 eta +
// c C23 phi) holds with the signs used here and the numbers compare directly. N and N mm.
struct ContactRow {
  const char* method;
  double fy_n;
  double mz_nmm;
};
constexpr ContactRow kContactExact = {"exact theory (CONTACT)", -14940.0, -48210.0};
constexpr std::array<ContactRow, 4> kContactFastsim = {{
    {"FASTSIM parabolic, 44 x 44", -15050.0, -39000.0},
    {"FASTSIM parabolic, 220 x 220", -15640.0, -37980.0},
    {"FASTSIM elliptic, 44 x 44", -14800.0, -48290.0},
    {"FASTSIM elliptic, 220 x 220", -14650.0, -45300.0},
}};
// CONTACT's blended flexibilities for this case, mm^3/N = 1e-9 m^3/N.
constexpr Flexibilities kContactFlexibilities = {4.937e-5 * 1e-9, 5.152e-5 * 1e-9, 4.090e-5 * 1e-9};
const ContactEllipse kTestVectorEllipse{8e-3, 4e-3};
constexpr Creepages kTestVectorCreepages = {0.0, -6.25e-4, 0.625};

// First-order extrapolation of CONTACT's two grids (error proportional to the cell size).
double extrapolated(double coarse_44, double fine_220) {
  return fine_220 + (fine_220 - coarse_44) * 44.0 / (220.0 - 44.0);
}

double continuousLimitError(const FastsimSettings& settings) {
  const Fastsim fastsim(settings);
  const ContactEllipse& e = kTestVectorEllipse;
  const KalkerCoefficients k = kalkerCoefficients(e.a_m / e.b_m, kPoissonRatio);
  const double l1 = kalkerFlexibilities(e, kShearModulusPa, kPoissonRatio).l1;
  const double force_scale = kFriction * kNormalForceN;
  double worst = 0;
  for (const auto& [u, force] : kFastsimContinuousLimit) {
    const double xi = u * force_scale / (kShearModulusPa * e.a_m * e.b_m * k.c11);
    const CreepForces f = fastsim.evaluate(e, kNormalForceN, {xi, 0, 0}, kFriction, {l1, l1, l1});
    worst = std::max(worst, std::abs(-f.longitudinal_n / force_scale - force));
  }
  return worst;
}

}  // namespace

FastsimGridError fastsimGridError(const FastsimSettings& settings) {
  const std::vector<StudyCase> cases = studyCases();
  const FastsimSettings reference =
      gridSettings(kReferenceCells, kReferenceCells, settings.bound, SlipUpdate::kMoebius);
  return gridError(settings, cases, evaluateAll(Fastsim(reference), cases));
}

std::string fastsimConvergenceMarkdown() {
  const std::vector<StudyCase> cases = studyCases();
  const FastsimSettings defaults;
  std::ostringstream out;
  out << "### FASTSIM: grid convergence and comparison with CONTACT\n\n"
      << "Error of a grid (cells along the rolling direction x strips) against the "
      << kReferenceCells << " x " << kReferenceCells
      << " grid with the same traction bound, largest over " << cases.size()
      << " cases: four contact ellipses (a/b = 0.5, 1.27, 2, 3.03), creepage levels u = 0.03, "
         "0.1, 0.3, 1, 3 (u = 1: Kalker's linear force reaches mu N), three mixes of "
         "longitudinal and lateral creepage and three with spin (pure spin, spin against "
         "lateral creepage, all three). Force error |dF| / (mu N), moment error "
         "|dMz| / (mu N sqrt(ab)), in %. The 400 x 400 row measures the reference's own error. "
         "Cost is proportional to the cells, lowest per cell for strip counts that are "
         "multiples of 4 (benchmark `BM_FastsimGrid`). Rule: the cheapest grid with at most "
      << percent(kRuleWithoutSpin) << " % without spin and " << percent(kRuleWithSpin)
      << " % with spin.\n\n"
      << "| bound | slip update | grid | cells | F, no spin | Mz, no spin | F, spin | Mz, spin |\n"
      << "|---|---|---|---:|---:|---:|---:|---:|\n";
  struct Grid {
    int cells, strips;
    SlipUpdate update;
  };
  const std::vector<Grid> grids = {
      {8, 8, SlipUpdate::kMoebius},      {10, 6, SlipUpdate::kMoebius},
      {10, 8, SlipUpdate::kMoebius},     {12, 8, SlipUpdate::kMoebius},
      {14, 8, SlipUpdate::kMoebius},     {16, 12, SlipUpdate::kMoebius},
      {20, 20, SlipUpdate::kMoebius},    {40, 40, SlipUpdate::kMoebius},
      {400, 400, SlipUpdate::kMoebius},  {10, 8, SlipUpdate::kProjection},
      {40, 40, SlipUpdate::kProjection},
  };
  std::string cheapest_text;
  for (const TractionBound bound : {TractionBound::kParabolic, TractionBound::kElliptic}) {
    int cheapest_cells = 0;
    std::string cheapest_grid = "none of those listed";
    const std::vector<CreepForces> reference =
        evaluateAll(Fastsim(gridSettings(kReferenceCells, kReferenceCells, bound)), cases);
    for (const Grid& grid : grids) {
      const FastsimSettings settings = gridSettings(grid.cells, grid.strips, bound, grid.update);
      const FastsimGridError e = gridError(settings, cases, reference);
      const bool is_default = grid.cells == defaults.longitudinal_cells &&
                              grid.strips == defaults.lateral_strips && bound == defaults.bound &&
                              grid.update == defaults.slip_update;
      const bool meets_rule =
          std::max(e.force_without_spin, e.moment_without_spin) <= kRuleWithoutSpin &&
          std::max(e.force_with_spin, e.moment_with_spin) <= kRuleWithSpin;
      const int cell_count = grid.cells * grid.strips;
      if (meets_rule && grid.update == SlipUpdate::kMoebius &&
          (cheapest_cells == 0 || cell_count < cheapest_cells)) {
        cheapest_cells = cell_count;
        cheapest_grid = std::to_string(grid.cells) + " x " + std::to_string(grid.strips) + " (" +
                        std::to_string(cell_count) + " cells)";
      }
      out << "| " << boundName(bound) << " | "
          << (grid.update == SlipUpdate::kMoebius ? "Moebius" : "projection (Kalker)") << " | "
          << grid.cells << " x " << grid.strips << (is_default ? " (default)" : "") << " | "
          << cell_count << " | " << percent(e.force_without_spin) << " | "
          << percent(e.moment_without_spin) << " | " << percent(e.force_with_spin) << " | "
          << percent(e.moment_with_spin) << " |\n";
    }
    cheapest_text +=
        std::string(cheapest_text.empty() ? "" : ", ") + boundName(bound) + " " + cheapest_grid;
  }
  out << "\nCheapest grid meeting the rule: " << cheapest_text
      << ". Default: " << defaults.longitudinal_cells << " x " << defaults.lateral_strips << ", "
      << boundName(defaults.bound)
      << " bound, which is also Kalker's FASTSIM (the paper's ref. [21]). Kalker's projection in "
         "slipping cells is first order in the cell size: compare its rows with the Moebius "
         "update on the same grids.\n\n";

  // CONTACT test vector.
  const Flexibilities kalker =
      kalkerFlexibilities(kTestVectorEllipse, kShearModulusPa, kPoissonRatio);
  out << "CONTACT's FASTSIM test vector (`examples/fastsim.inp`: a = 8 mm, b = 4 mm, N = 82 kN, "
         "mu = 0.3, eta = -6.25e-4, phi = 6.25e-4 rad/mm) with CONTACT's blended flexibilities "
         "L = (4.937, 5.152, 4.090) 1e-5 mm^3/N and with Kalker's ("
      << format("%.4f", kalker.l1 * 1e14) << ", " << format("%.4f", kalker.l2 * 1e14) << ", "
      << format("%.4f", kalker.l3 * 1e14)
      << "). CONTACT refers force and creepage to the same body (the rail), so Kalker's linear "
         "law has the same signs as here and the numbers compare directly; the agreement below "
         "confirms it. CONTACT's own FASTSIM changes by up to 6 % "
         "between its 44 x 44 and 220 x 220 grids (first order); its first-order extrapolation "
         "to zero cell size is listed. Fy in N, Mz in N mm; gap: relative difference to "
         "CONTACT's exact theory.\n\n"
      << "| bound | source | Fy | Mz | gap Fy % | gap Mz % |\n|---|---|---:|---:|---:|---:|\n";
  auto row = [&](const char* bound, const std::string& source, double fy, double mz_nmm) {
    out << "| " << bound << " | " << source << " | " << format("%.0f", fy) << " | "
        << format("%.0f", mz_nmm) << " | " << format("%+.1f", 100 * (fy / kContactExact.fy_n - 1))
        << " | " << format("%+.1f", 100 * (mz_nmm / kContactExact.mz_nmm - 1)) << " |\n";
  };
  row("-", kContactExact.method, kContactExact.fy_n, kContactExact.mz_nmm);
  const std::string default_grid =
      std::to_string(defaults.longitudinal_cells) + " x " + std::to_string(defaults.lateral_strips);
  double worst_to_extrapolated = 0;
  for (const TractionBound bound : {TractionBound::kParabolic, TractionBound::kElliptic}) {
    const int b = bound == TractionBound::kParabolic ? 0 : 1;
    const ContactRow& coarse_row = kContactFastsim[2 * b];
    const ContactRow& fine_row = kContactFastsim[2 * b + 1];
    const double fy_extrapolated = extrapolated(coarse_row.fy_n, fine_row.fy_n);
    const double mz_extrapolated = extrapolated(coarse_row.mz_nmm, fine_row.mz_nmm);
    row(boundName(bound), std::string("CONTACT ") + coarse_row.method, coarse_row.fy_n,
        coarse_row.mz_nmm);
    row(boundName(bound), std::string("CONTACT ") + fine_row.method, fine_row.fy_n,
        fine_row.mz_nmm);
    row(boundName(bound), "CONTACT, extrapolated", fy_extrapolated, mz_extrapolated);
    FastsimSettings at_default = defaults;
    at_default.bound = bound;
    const Fastsim fine(gridSettings(kReferenceCells, kReferenceCells, bound));
    const Fastsim coarse(at_default);
    for (const bool contact_flexibilities : {true, false}) {
      const Flexibilities& flexibilities = contact_flexibilities ? kContactFlexibilities : kalker;
      const std::string name = contact_flexibilities ? "CONTACT's L" : "Kalker's L";
      for (const bool on_fine_grid : {true, false}) {
        const CreepForces forces = (on_fine_grid ? fine : coarse)
                                       .evaluate(kTestVectorEllipse, kNormalForceN,
                                                 kTestVectorCreepages, kFriction, flexibilities);
        const double mz_nmm = 1e3 * forces.spin_moment_nm;
        row(boundName(bound),
            "Fastsim, " + name + ", " + (on_fine_grid ? std::string("200 x 200") : default_grid),
            forces.lateral_n, mz_nmm);
        if (contact_flexibilities && on_fine_grid) {
          worst_to_extrapolated =
              std::max({worst_to_extrapolated, std::abs(forces.lateral_n / fy_extrapolated - 1),
                        std::abs(mz_nmm / mz_extrapolated - 1)});
        }
      }
    }
  }
  out << "\nWith CONTACT's flexibilities, Fastsim on 200 x 200 differs from CONTACT's "
         "extrapolated FASTSIM by at most "
      << percent(worst_to_extrapolated)
      << " %. The gap to the exact theory is that of the simplified theory itself, not of the "
         "grid: the parabolic bound overestimates the lateral force and underestimates the "
         "spin moment much more than the elliptic bound.\n\n"
      << "Continuous-limit pure longitudinal curve (parabolic bound, one flexibility L1, "
         "`FASTSIM_parabolic_pure_longitudinal_exact.csv`, 14 points u = 0.05 to 4): largest "
         "|dF| / (mu N) "
      << percent(continuousLimitError(gridSettings(400, 400, TractionBound::kParabolic)))
      << " % on 400 x 400, " << percent(continuousLimitError(defaults))
      << " % on the default grid.\n";
  return out.str();
}

}  // namespace vtd::validation

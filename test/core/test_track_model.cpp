// The two-layer track: rail modes against the Euler beam formula, the DST block decoupling
// against the paper's dense assembly (Eq. 14-16) coded independently here, static deflection
// against an exact discrete-support beam, convergence in K, and the moving window.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"
#include "vehicle_track_dynamics/validation/discrete_support_beam.hpp"
#include "vehicle_track_dynamics/validation/window_check.hpp"

namespace vtd {
namespace {

using namespace track_dof;

TEST(TrackModel, RailModesMatchEulerBeamFormula) {
  // With vanishing supports the rail rows of each block are free simply supported beams.
  TrackParameters p;
  p.fastener = {1e-6, 0.0, 1e-6, 0.0};
  const TrackModel track(p);
  const double length = track.windowLength();
  const auto& rail = p.rail;
  for (const int k : {1, 7, 50, 100}) {
    const double kappa = k * M_PI / length;
    const double lateral = kappa * kappa *
                           std::sqrt(rail.youngs_modulus_pa * rail.lateral_bending_area_moment_m4 /
                                     rail.mass_per_length_kg_per_m) /
                           (2 * M_PI);
    const double vertical =
        kappa * kappa *
        std::sqrt(rail.youngs_modulus_pa * rail.vertical_bending_area_moment_m4 /
                  rail.mass_per_length_kg_per_m) /
        (2 * M_PI);
    const double torsion = kappa *
                           std::sqrt(rail.shear_modulus_pa * rail.torsion_constant_m4 /
                                     (rail.density_kg_per_m3 * rail.polar_area_moment_m4)) /
                           (2 * M_PI);
    const auto frequencies = track.blockFrequenciesHz(k);
    for (const double expected : {lateral, vertical, torsion}) {
      Eigen::Index nearest = 0;
      (frequencies.array() - expected).abs().minCoeff(&nearest);
      EXPECT_NEAR(frequencies(nearest), expected, 1e-6 * expected + 1e-6) << "k = " << k;
    }
  }
}

// The paper's form: rail modal coordinates (K per direction per rail) and physical sleepers
// (y, z, phi per sleeper), fastener and subgrade elements summed sleeper by sleeper.
struct DenseTrack {
  Eigen::VectorXd mass;
  Eigen::MatrixXd stiffness, damping;
  int modes, sleepers;
  double length;
  int rail(int side, int direction, int k) const { return (side * 3 + direction) * modes + k - 1; }
  int sleeper(int direction, int j) const { return 6 * modes + direction * sleepers + j - 1; }
};

DenseTrack assembleDense(const TrackParameters& p) {
  DenseTrack t;
  t.modes = p.modes_per_direction;
  t.sleepers = p.sleepers_in_window;
  const double bay = p.sleeper.spacing_m;
  t.length = (t.sleepers + 1) * bay;
  const int n = 6 * t.modes + 3 * t.sleepers;
  t.mass = Eigen::VectorXd::Zero(n);
  t.stiffness = Eigen::MatrixXd::Zero(n, n);
  t.damping = Eigen::MatrixXd::Zero(n, n);
  const auto& r = p.rail;
  for (int side = 0; side < 2; ++side) {
    for (int k = 1; k <= t.modes; ++k) {
      const double kappa = k * M_PI / t.length;
      const double half = t.length / 2;  // integral of sin^2 over the beam
      t.mass(t.rail(side, 0, k)) = r.mass_per_length_kg_per_m * half;
      t.mass(t.rail(side, 1, k)) = r.mass_per_length_kg_per_m * half;
      t.mass(t.rail(side, 2, k)) = r.density_kg_per_m3 * r.polar_area_moment_m4 * half;
      t.stiffness(t.rail(side, 0, k), t.rail(side, 0, k)) =
          r.youngs_modulus_pa * r.lateral_bending_area_moment_m4 * std::pow(kappa, 4) * half;
      t.stiffness(t.rail(side, 1, k), t.rail(side, 1, k)) =
          r.youngs_modulus_pa * r.vertical_bending_area_moment_m4 * std::pow(kappa, 4) * half;
      t.stiffness(t.rail(side, 2, k), t.rail(side, 2, k)) =
          r.shear_modulus_pa * r.torsion_constant_m4 * kappa * kappa * half;
    }
  }
  for (int j = 1; j <= t.sleepers; ++j) {
    t.mass(t.sleeper(0, j)) = p.sleeper.mass_kg;
    t.mass(t.sleeper(1, j)) = p.sleeper.mass_kg;
    t.mass(t.sleeper(2, j)) = p.sleeper.roll_inertia_kgm2;
    auto element = [&](const Eigen::VectorXd& g, double k, double c) {
      t.stiffness += k * g * g.transpose();
      t.damping += c * g * g.transpose();
    };
    const double x = j * bay;
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? 1.0 : -1.0;
      // Lateral fastener: rail foot y + a phi against the sleeper.
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      for (int k = 1; k <= t.modes; ++k) {
        const double shape = std::sin(k * M_PI * x / t.length);
        g(t.rail(side, 0, k)) = shape;
        g(t.rail(side, 2, k)) = r.foot_below_twist_centre_m * shape;
      }
      g(t.sleeper(0, j)) = -1.0;
      element(g, p.fastener.lateral_stiffness_n_per_m, p.fastener.lateral_damping_ns_per_m);
      for (const double sigma : {1.0, -1.0}) {
        g.setZero();
        for (int k = 1; k <= t.modes; ++k) {
          const double shape = std::sin(k * M_PI * x / t.length);
          g(t.rail(side, 1, k)) = shape;
          g(t.rail(side, 2, k)) = sigma * r.fastener_half_spacing_m * shape;
        }
        g(t.sleeper(1, j)) = -1.0;
        g(t.sleeper(2, j)) =
            -(s * r.half_distance_between_rails_m + sigma * r.fastener_half_spacing_m);
        element(g, p.fastener.vertical_stiffness_n_per_m / 2,
                p.fastener.vertical_damping_ns_per_m / 2);
      }
      g.setZero();
      g(t.sleeper(1, j)) = 1.0;
      g(t.sleeper(2, j)) = s * r.half_distance_between_rails_m;
      element(g, p.subgrade.vertical_stiffness_n_per_m, p.subgrade.vertical_damping_ns_per_m);
      g.setZero();
      g(t.sleeper(0, j)) = 1.0;
      element(g, p.subgrade.lateral_stiffness_n_per_m, p.subgrade.lateral_damping_ns_per_m);
    }
  }
  return t;
}

// Generalized force of the paper's Eq. (18) for a load on one rail.
Eigen::VectorXd denseForce(const DenseTrack& t, const RailLoad& load) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(t.mass.size());
  const int side = static_cast<int>(load.rail);
  for (int k = 1; k <= t.modes; ++k) {
    const double shape = std::sin(k * M_PI * load.x_m / t.length);
    f(t.rail(side, 0, k)) += load.lateral_n * shape;
    f(t.rail(side, 1, k)) += load.vertical_n * shape;
    f(t.rail(side, 2, k)) += load.torsion_nm * shape;
  }
  return f;
}

double denseRail(const DenseTrack& t, const Eigen::VectorXd& x, int side, int direction,
                 double at) {
  double value = 0.0;
  for (int k = 1; k <= t.modes; ++k)
    value += std::sin(k * M_PI * at / t.length) * x(t.rail(side, direction, k));
  return value;
}

class DenseCrossCheck : public ::testing::TestWithParam<int> {};

TEST_P(DenseCrossCheck, BlockModelEqualsPaperAssembly) {
  TrackParameters p;
  p.sleepers_in_window = 30;
  p.modes_per_direction = GetParam();
  const TrackModel track(p);
  const DenseTrack dense = assembleDense(p);
  TrackState state = track.restState(0.5 * track.windowLength());  // window origin at 0
  ASSERT_DOUBLE_EQ(state.window_origin_m, 0.0);

  // Static: a general load (lateral, vertical and torsion) between sleepers on the left rail.
  const RailLoad load{RailSide::kLeft, 7.3, 12e3, -50e3, -800.0};
  TrackBlock f(kPerMode, track.modes());
  track.assembleForce(state, std::array<RailLoad, 1>{load}, f);
  track.solveStatic(f, state);
  const Eigen::VectorXd x_dense = dense.stiffness.ldlt().solve(denseForce(dense, load));
  for (const double at : {3.1, 7.3, 11.0}) {
    for (int side = 0; side < 2; ++side) {
      const RailSectionMotion m = track.railMotion(state, static_cast<RailSide>(side), at);
      const double scale = std::abs(denseRail(dense, x_dense, 0, 1, 7.3));
      EXPECT_NEAR(m.lateral_m, denseRail(dense, x_dense, side, 0, at), 1e-9 * scale);
      EXPECT_NEAR(m.vertical_m, denseRail(dense, x_dense, side, 1, at), 1e-9 * scale);
      EXPECT_NEAR(m.roll_rad, denseRail(dense, x_dense, side, 2, at), 1e-9 * scale);
    }
  }
  // Sleeper 9 in physical coordinates.
  const Eigen::Vector3d sleeper = track.sleeperDisplacement(state, 9);
  for (int direction = 0; direction < 3; ++direction) {
    EXPECT_NEAR(sleeper(direction), x_dense(dense.sleeper(direction, 9)),
                1e-9 * x_dense.cwiseAbs().maxCoeff());
  }

  // Dynamic: a load moving at 200 km/h from rest, both models with Zhai's scheme, 3000 steps.
  const double dt = 1e-5, speed = 200 / 3.6;
  const ZhaiIntegrator integrator(dt);
  TrackState block_state = track.restState(0.5 * track.windowLength());
  SecondOrderState<Eigen::VectorXd> dense_state;
  const int n = static_cast<int>(dense.mass.size());
  dense_state.x = dense_state.v = dense_state.a = dense_state.a_prev = Eigen::VectorXd::Zero(n);
  struct DenseSystem {
    const DenseTrack& t;
    void computeAcceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                             const Eigen::VectorXd& f, Eigen::VectorXd& a) const {
      a = (f - t.stiffness * x - t.damping * v).cwiseQuotient(t.mass);
    }
  } dense_system{dense};
  RailLoad moving{RailSide::kRight, 5.0, 3e3, -60e3, 200.0};
  track.assembleForce(block_state, std::array<RailLoad, 1>{moving}, f);
  integrator.initialize(track, block_state, f);
  integrator.initialize(dense_system, dense_state, denseForce(dense, moving));
  double worst = 0.0, peak = 0.0;
  for (int step = 0; step < 3000; ++step) {
    integrator.advanceKinematics(block_state);
    integrator.advanceKinematics(dense_state);
    moving.x_m += speed * dt;
    track.assembleForce(block_state, std::array<RailLoad, 1>{moving}, f);
    integrator.completeStep(track, block_state, f);
    integrator.completeStep(dense_system, dense_state, denseForce(dense, moving));
    const double block_z = track.railMotion(block_state, RailSide::kRight, moving.x_m).vertical_m;
    const double dense_z = denseRail(dense, dense_state.x, 1, 1, moving.x_m);
    worst = std::max(worst, std::abs(block_z - dense_z));
    peak = std::max(peak, std::abs(dense_z));
  }
  EXPECT_LT(worst, 1e-9 * peak) << "peak " << peak;
}

INSTANTIATE_TEST_SUITE_P(ModesUpToSleepers, DenseCrossCheck, ::testing::Values(12, 30));

// Rail deflection under a 50 kN wheel load applied on both rails at x (m, positive down).
double modalDeflection(const TrackParameters& p, double x_local) {
  const TrackModel track(p);
  TrackState state = track.restState(0.5 * track.windowLength());
  const std::array<RailLoad, 2> loads = {RailLoad{RailSide::kLeft, x_local, 0.0, -50e3, 0.0},
                                         RailLoad{RailSide::kRight, x_local, 0.0, -50e3, 0.0}};
  TrackBlock f(kPerMode, track.modes());
  track.assembleForce(state, loads, f);
  track.solveStatic(f, state);
  return -track.railMotion(state, RailSide::kLeft, x_local).vertical_m;
}

TEST(TrackModel, StaticDeflectionMatchesDiscreteSupportBeam) {
  TrackParameters p;  // 100 sleepers, 100 modes
  const double bay = p.sleeper.spacing_m;
  for (const double x : {50 * bay, 50.5 * bay}) {  // over a sleeper and mid-bay
    const double reference = validation::discreteSupportDeflection(p, 50e3, x);
    const double modal = modalDeflection(p, x);
    RecordProperty(x == 50 * bay ? "over_sleeper_mm" : "mid_bay_mm", std::to_string(modal * 1e3));
    // K = N_s = 100 modes: the truncation leaves about 1 % (table in DeflectionConverges...).
    std::printf("x = %.4f m: modal %.4f mm, exact discrete-support beam %.4f mm\n", x, modal * 1e3,
                reference * 1e3);
    EXPECT_NEAR(modal, reference, 0.02 * reference) << "x = " << x;
    EXPECT_NEAR(reference, 0.5e-3, 0.15e-3);  // a ballasted track deflects about half a mm
  }
  // The continuous Winkler foundation is an approximation of the discrete supports.
  const double winkler = validation::winklerDeflection(p, 50e3);
  std::printf("Winkler (continuous foundation): %.4f mm\n", winkler * 1e3);
  EXPECT_NEAR(modalDeflection(p, 50 * bay), winkler, 0.05 * winkler);
}

TEST(TrackModel, DeflectionConvergesAsModesGrow) {
  TrackParameters p;
  const double x = 50.5 * p.sleeper.spacing_m;
  const double reference = validation::discreteSupportDeflection(p, 50e3, x);
  double previous_error = 1.0;
  std::printf("| K | deflection (mm) | error vs exact discrete-support beam |\n|---|---|---|\n");
  for (const int modes : {10, 20, 40, 60, 80, 100}) {
    p.modes_per_direction = modes;
    const double w = modalDeflection(p, x);
    const double error = std::abs(w - reference) / reference;
    std::printf("| %d | %.4f | %.2f %% |\n", modes, w * 1e3, 100 * error);
    if (modes >= 40) {
      EXPECT_LT(error, previous_error * 1.05) << "K = " << modes;
    }
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.015);  // measured 1.1 % at K = 100
}

TEST(TrackModel, LoadsOutsideTheWindowAreIgnored) {
  const TrackModel track{TrackParameters{}};
  const TrackState state = track.restState(0.0);
  TrackBlock f(kPerMode, track.modes());
  track.assembleForce(state,
                      std::array<RailLoad, 2>{RailLoad{RailSide::kLeft, 40.0, 1, 1, 1},
                                              RailLoad{RailSide::kRight, -40.0, 1, 1, 1}},
                      f);
  EXPECT_EQ(f.cwiseAbs().maxCoeff(), 0.0);
}

TEST(TrackModel, WindowShiftCausesNoJump) {
  const auto record = validation::runMovingWheelLoads(TrackParameters{}, 200 / 3.6, 0.5);
  ASSERT_GT(record.shifts, 40);
  ASSERT_EQ(static_cast<long>(record.before_m.size()), record.shifts);
  const double worst = record.worstRelativeJump();
  RecordProperty("worst_relative_jump", std::to_string(worst));
  EXPECT_LT(worst, 0.005);
}

TEST(TrackModel, SteadyStateDoesNotDriftOverManyShifts) {
  // A constant load pattern moving at constant speed reaches a steady state that repeats every
  // sleeper bay; after hundreds of window shifts it must be the same as after a few.
  const auto record = validation::runMovingWheelLoads(TrackParameters{}, 200 / 3.6, 4.0);
  ASSERT_GT(record.shifts, 380);  // about 220 m
  const double early = record.at_sleeper_m[40];
  const double late = record.at_sleeper_m.back();
  EXPECT_NEAR(late, early, 0.005 * std::abs(early));
}

}  // namespace
}  // namespace vtd

// The assembled 35-DOF vehicle: matrix structure (Eq. 4-6), static wheel loads through the load
// path, exactness of the static equilibrium, suspension frequencies against hand-derived
// formulas, and the force helpers.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_model.hpp"

namespace vtd {
namespace {

using namespace vehicle_dof;

const VehicleModel& crh2() {
  static const VehicleModel model{VehicleParameters{}};
  return model;
}

Eigen::Matrix<double, kPerBody, kPerBody> block(const VehicleMatrix& matrix, int row_body,
                                                int col_body) {
  return matrix.block<kPerBody, kPerBody>(row_body * kPerBody, col_body * kPerBody);
}

TEST(VehicleModel, StiffnessAndDampingAreSymmetric) {
  const auto& model = crh2();
  EXPECT_EQ((model.stiffness() - model.stiffness().transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((model.damping() - model.damping().transpose()).cwiseAbs().maxCoeff(), 0.0);
  // Positive semi-definite: springs only.
  const Eigen::SelfAdjointEigenSolver<VehicleMatrix> k(model.stiffness(), Eigen::EigenvaluesOnly);
  EXPECT_GT(k.eigenvalues().minCoeff(), -1e-6 * k.eigenvalues().maxCoeff());
}

TEST(VehicleModel, BlockPatternFollowsEquations5And6) {
  // Non-zero blocks of Eq. (5)-(6): car body-frames, frame-own wheelsets and the diagonal.
  const bool coupled[kBodies][kBodies] = {
      // c  t1 t2 w1 w2 w3 w4
      {1, 1, 1, 0, 0, 0, 0},  // c
      {1, 1, 0, 1, 1, 0, 0},  // t1
      {1, 0, 1, 0, 0, 1, 1},  // t2
      {0, 1, 0, 1, 0, 0, 0},  // w1
      {0, 1, 0, 0, 1, 0, 0},  // w2
      {0, 0, 1, 0, 0, 1, 0},  // w3
      {0, 0, 1, 0, 0, 0, 1},  // w4
  };
  for (const VehicleMatrix* matrix : {&crh2().stiffness(), &crh2().damping()}) {
    for (int i = 0; i < kBodies; ++i) {
      for (int j = 0; j < kBodies; ++j) {
        const double norm = block(*matrix, i, j).cwiseAbs().maxCoeff();
        if (coupled[i][j]) {
          EXPECT_GT(norm, 0.0) << "block " << i << "," << j;
        } else {
          EXPECT_EQ(norm, 0.0) << "block " << i << "," << j;
        }
      }
    }
  }
}

TEST(VehicleModel, MassMatrixIsDiagonalWithTable1Inertias) {
  const auto& m = crh2().mass();
  EXPECT_EQ((m - VehicleMatrix(m.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(m(index(kCarBody, kVertical), index(kCarBody, kVertical)), 28800.0);
  EXPECT_EQ(m(index(kCarBody, kYaw), index(kCarBody, kYaw)), 1331712.0);
  EXPECT_EQ(m(index(kFrame2, kRoll), index(kFrame2, kRoll)), 2106.0);
  EXPECT_EQ(m(index(wheelsetBody(3), kPitch), index(wheelsetBody(3), kPitch)), 115.0);
}

TEST(VehicleModel, WheelsetSpinIsFreeOfSuspension) {
  // Axle boxes do not turn with the wheelset, so its pitch (spin perturbation) has no spring.
  for (int w = 0; w < kWheelsets; ++w) {
    const int i = index(wheelsetBody(w), kPitch);
    EXPECT_EQ(crh2().stiffness().row(i).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(crh2().damping().row(i).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(VehicleModel, StaticWheelLoadsFollowTheLoadPath) {
  const auto& p = crh2().parameters();
  const double expected =
      (p.wheelset.mass_kg + p.frame.mass_kg / 2 + p.car_body.mass_kg / 4) * p.gravity_mps2 / 2;
  EXPECT_NEAR(expected, 50.17e3, 5.0);
  for (const auto& load : crh2().staticWheelLoads()) {
    EXPECT_NEAR(load.left_n, expected, 1e-3 * expected);
    EXPECT_NEAR(load.right_n, expected, 1e-3 * expected);
  }
}

TEST(VehicleModel, WheelLoadsFollowAChangedFrameMass) {
  VehicleParameters p;
  const VehicleModel symmetric(p);
  // A lighter frame: each of its wheelsets carries half of the mass difference.
  p.frame.mass_kg = 1000.0;
  const VehicleModel lighter(p);
  const double delta =
      symmetric.staticWheelLoads()[0].left_n - lighter.staticWheelLoads()[0].left_n;
  EXPECT_NEAR(delta, 1600.0 / 2.0 / 2.0 * p.gravity_mps2, 1e-6 * 50e3);
}

TEST(VehicleModel, StaticEquilibriumIsExact) {
  const auto& model = crh2();
  const ZhaiIntegrator integrator(1e-5);
  VehicleState state = model.equilibriumState();
  integrator.initialize(model, state, model.staticContactForce());
  for (int n = 0; n < 10000; ++n) {
    integrator.advanceKinematics(state);
    integrator.completeStep(model, state, model.staticContactForce());
  }
  EXPECT_EQ(state.x.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(state.v.cwiseAbs().maxCoeff(), 0.0);
}

// Eigenvalues (rad/s)^2 of a 2x2 symmetric stiffness over a diagonal mass.
Eigen::Vector2d twoDofFrequenciesHz(double k11, double k12, double k22, double m1, double m2) {
  Eigen::Matrix2d k;
  k << k11, k12, k12, k22;
  Eigen::Matrix2d m = Eigen::Vector2d(m1, m2).asDiagonal();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> solver(k, m);
  return solver.eigenvalues().cwiseSqrt() / (2 * M_PI);
}

double nearestFrequency(const Eigen::VectorXd& frequencies, double target) {
  Eigen::Index nearest = 0;
  (frequencies.array() - target).abs().minCoeff(&nearest);
  return frequencies(nearest);
}

TEST(VehicleModel, CarBodyBounceMatchesTwoDofFormula) {
  // Symmetric bounce: car body on 4 secondary springs, both frames in phase on 8 primary
  // springs, wheelsets clamped. Pure vertical translation stretches no other spring, so the
  // 2-DOF (z_c, z_t) system is an exact invariant subspace of the 35-DOF model.
  const auto& p = crh2().parameters();
  const double ks = 4 * p.secondary.vertical_stiffness_n_per_m;
  const double kp = 8 * p.primary.vertical_stiffness_n_per_m;
  const Eigen::Vector2d hand =
      twoDofFrequenciesHz(ks, -ks, ks + kp, p.car_body.mass_kg, 2 * p.frame.mass_kg);
  const Eigen::VectorXd model = crh2().naturalFrequenciesHz(true);
  RecordProperty("bounce_hz", std::to_string(hand(0)));
  EXPECT_NEAR(nearestFrequency(model, hand(0)), hand(0), 1e-9 * hand(0));
  EXPECT_NEAR(nearestFrequency(model, hand(1)), hand(1), 1e-9 * hand(1));
  EXPECT_NEAR(hand(0), 1.5, 0.5);  // passenger car bodies bounce at 1-2 Hz
}

TEST(VehicleModel, CarBodyPitchMatchesTwoDofFormula) {
  // Car body pitch with the frames bouncing in anti-phase (z_t1 = -z_t2 = u), wheelsets
  // clamped. Hand model: secondary vertical springs at +/- l_c, plus the secondary longitudinal
  // springs at h_cb below the car body centre; the frame pitch coupling through those
  // longitudinal springs is neglected (it shifts the frequency by < 0.1 %).
  const auto& p = crh2().parameters();
  const double ks = 2 * p.secondary.vertical_stiffness_n_per_m;  // per bogie
  const double kp = 4 * p.primary.vertical_stiffness_n_per_m;    // per frame
  const double lc = p.half_bogie_centre_distance_m;
  const double longitudinal =
      4 * p.secondary.longitudinal_stiffness_n_per_m * std::pow(p.car_body_cg_above_secondary_m, 2);
  // Coordinates (beta_c, u): front secondary elongation -beta lc - u, rear beta lc + u.
  const Eigen::Vector2d hand =
      twoDofFrequenciesHz(2 * ks * lc * lc + longitudinal, 2 * ks * lc, 2 * ks + 2 * kp,
                          p.car_body.pitch_inertia_kgm2, 2 * p.frame.mass_kg);
  const Eigen::VectorXd model = crh2().naturalFrequenciesHz(true);
  RecordProperty("pitch_hz", std::to_string(hand(0)));
  EXPECT_NEAR(nearestFrequency(model, hand(0)), hand(0), 1e-3 * hand(0));
}

TEST(VehicleModel, GyroscopicForcesDoNoWork) {
  const auto& model = crh2();
  VehicleVector v = VehicleVector::Random();
  VehicleVector f = VehicleVector::Zero();
  model.addGyroscopicForces(v, 200 / 3.6, f);
  EXPECT_NEAR(v.dot(f), 0.0, 1e-9 * f.norm() * v.norm());
  const double spin = 115.0 * (200 / 3.6) / 0.43;
  const int yaw = index(wheelsetBody(1), kYaw), roll = index(wheelsetBody(1), kRoll);
  EXPECT_NEAR(f(roll), spin * v(yaw), 1e-12 * spin);
  EXPECT_NEAR(f(yaw), -spin * v(roll), 1e-12 * spin);
}

TEST(VehicleModel, WheelForceMapsToGeneralizedForces) {
  const auto& model = crh2();
  VehicleVector f = VehicleVector::Zero();
  // A lateral and a vertical force at the left contact point (y = d0, z = -r0) of wheelset 3.
  model.addWheelsetForce(2, Eigen::Vector3d(0.0, 0.7465, -0.43), Eigen::Vector3d(1.0, 2.0, 3.0),
                         Eigen::Vector3d(0.0, 0.0, 0.5), f);
  const int i = wheelsetBody(2) * kPerBody;
  EXPECT_DOUBLE_EQ(f(i + kLateral), 2.0);
  EXPECT_DOUBLE_EQ(f(i + kVertical), 3.0);
  EXPECT_DOUBLE_EQ(f(i + kRoll), 0.7465 * 3.0 + 0.43 * 2.0);  // p x F about x
  EXPECT_DOUBLE_EQ(f(i + kPitch), -0.43 * 1.0);               // p x F about y
  EXPECT_DOUBLE_EQ(f(i + kYaw), -0.7465 * 1.0 + 0.5);         // p x F about z, plus moment
  EXPECT_EQ(f.head(i).cwiseAbs().maxCoeff(), 0.0);
}

TEST(VehicleModel, NaturalFrequenciesArePlausible) {
  const Eigen::VectorXd clamped = crh2().naturalFrequenciesHz(true);
  ASSERT_EQ(clamped.size(), 15);
  EXPECT_GT(clamped.minCoeff(), 0.3);  // car body lower sway
  EXPECT_LT(clamped.maxCoeff(), 50.0);
  const Eigen::VectorXd free = crh2().naturalFrequenciesHz(false);
  ASSERT_EQ(free.size(), 35);
  // Zero frequencies of the free vehicle (no contact): the four wheelset spins and the rigid
  // lateral, vertical, roll and yaw motions. Rigid pitch is not free: the bodies have no
  // longitudinal DOF, so pitching the whole vehicle stretches the longitudinal springs.
  EXPECT_EQ((free.array() < 1e-3).count(), 4 + 4) << free.transpose();
}

}  // namespace
}  // namespace vtd

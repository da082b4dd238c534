// Zhai's explicit scheme against closed-form solutions: a damped single-DOF oscillator and an
// undamped 2-DOF chain, the observed order of accuracy, the first-step form (psi = phi = 0) and
// the stability limit, checked by simulation on both sides of the computed bound.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"

namespace vtd {
namespace {

template <int N>
struct LinearSystem {
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  Matrix mass, damping, stiffness;
  void computeAcceleration(const Vector& x, const Vector& v, const Vector& f, Vector& a) const {
    a = mass.ldlt().solve(f - stiffness * x - damping * v);
  }
};

using Sdof = LinearSystem<1>;

Sdof dampedOscillator(double omega, double zeta) {
  Sdof system;
  system.mass << 1.0;
  system.stiffness << omega * omega;
  system.damping << 2.0 * zeta * omega;
  return system;
}

// Free vibration from x0 = 1, v0 = 0.
double dampedExact(double omega, double zeta, double t) {
  const double omega_d = omega * std::sqrt(1.0 - zeta * zeta);
  return std::exp(-zeta * omega * t) *
         (std::cos(omega_d * t) + zeta * omega / omega_d * std::sin(omega_d * t));
}

// Max |x - x_exact| over [0, duration].
double dampedError(double dt, double duration) {
  const double omega = 2.0 * M_PI * 2.0;
  const double zeta = 0.05;
  const Sdof system = dampedOscillator(omega, zeta);
  const ZhaiIntegrator integrator(dt);
  SecondOrderState<Sdof::Vector> state;
  state.x << 1.0;
  state.v << 0.0;
  const Sdof::Vector zero = Sdof::Vector::Zero();
  integrator.initialize(system, state, zero);
  double error = 0.0;
  const long steps = std::lround(duration / dt);
  for (long n = 0; n < steps; ++n) {
    integrator.advanceKinematics(state);
    integrator.completeStep(system, state, zero);
    error = std::max(error, std::abs(state.x(0) - dampedExact(omega, zeta, state.time_s)));
  }
  return error;
}

TEST(ZhaiIntegrator, DampedOscillatorMatchesClosedForm) {
  // 2 Hz, 5 % damping, 200 steps per period over 6 periods: the phase error of a second-order
  // scheme gives 3.3e-4 of the initial amplitude; the bound is 5e-4.
  EXPECT_LT(dampedError(1.0 / 400.0, 3.0), 5e-4);
}

TEST(ZhaiIntegrator, ObservedOrderIsTwo) {
  const double e1 = dampedError(1.0 / 100.0, 2.0);
  const double e2 = dampedError(1.0 / 200.0, 2.0);
  const double e4 = dampedError(1.0 / 400.0, 2.0);
  const double order_1 = std::log2(e1 / e2);
  const double order_2 = std::log2(e2 / e4);
  RecordProperty("observed_order", std::to_string(order_2));
  EXPECT_NEAR(order_1, 2.0, 0.15) << e1 << " " << e2;
  EXPECT_NEAR(order_2, 2.0, 0.1) << e2 << " " << e4;
}

TEST(ZhaiIntegrator, TwoDofChainMatchesModalSolution) {
  LinearSystem<2> system;
  const double m1 = 2.0, m2 = 1.0, k1 = 400.0, k2 = 200.0;
  system.mass << m1, 0.0, 0.0, m2;
  system.stiffness << k1 + k2, -k2, -k2, k2;
  system.damping.setZero();
  // Closed form: modes of (K, M) and free vibration from x0 = (0, 0.01), v0 = 0.
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> modes(system.stiffness,
                                                                        system.mass);
  const Eigen::Matrix2d shapes = modes.eigenvectors();  // mass-normalised
  const Eigen::Vector2d omegas = modes.eigenvalues().cwiseSqrt();
  const Eigen::Vector2d x0(0.0, 0.01);
  const Eigen::Vector2d q0 = shapes.transpose() * system.mass * x0;

  const double dt = 1e-4;
  const ZhaiIntegrator integrator(dt);
  SecondOrderState<Eigen::Vector2d> state;
  state.x = x0;
  state.v.setZero();
  const Eigen::Vector2d zero = Eigen::Vector2d::Zero();
  integrator.initialize(system, state, zero);
  double error = 0.0;
  for (int n = 0; n < 20000; ++n) {
    integrator.advanceKinematics(state);
    integrator.completeStep(system, state, zero);
    const Eigen::Vector2d q(q0(0) * std::cos(omegas(0) * state.time_s),
                            q0(1) * std::cos(omegas(1) * state.time_s));
    error = std::max(error, (state.x - shapes * q).cwiseAbs().maxCoeff());
  }
  // omega_max dt = 0.0025; 2 s of motion: error below 1e-5 of the 0.01 m amplitude.
  EXPECT_LT(error, 1e-7);
}

TEST(ZhaiIntegrator, FirstStepUsesZeroParameters) {
  const Sdof system = dampedOscillator(10.0, 0.1);
  const double dt = 0.01;
  const ZhaiIntegrator integrator(dt);
  SecondOrderState<Sdof::Vector> state;
  state.x << 0.3;
  state.v << -2.0;
  integrator.initialize(system, state, Sdof::Vector::Constant(5.0));
  const double a0 = state.a(0);
  EXPECT_DOUBLE_EQ(a0, 5.0 - 100.0 * 0.3 - 2.0 * -2.0);
  integrator.advanceKinematics(state);
  EXPECT_DOUBLE_EQ(state.x(0), 0.3 + -2.0 * dt + 0.5 * a0 * dt * dt);
  EXPECT_DOUBLE_EQ(state.v(0), -2.0 + a0 * dt);
  EXPECT_EQ(state.step, 1);
  // Second step: psi = phi = 1/2 with a_0 as the older acceleration.
  integrator.completeStep(system, state, Sdof::Vector::Constant(5.0));
  const double x1 = state.x(0), v1 = state.v(0), a1 = state.a(0);
  integrator.advanceKinematics(state);
  EXPECT_DOUBLE_EQ(state.x(0), x1 + v1 * dt + 1.0 * a1 * dt * dt - 0.5 * a0 * dt * dt);
  EXPECT_DOUBLE_EQ(state.v(0), v1 + 1.5 * a1 * dt - 0.5 * a0 * dt);
}

TEST(ZhaiIntegrator, DynamicStorageSwapsTheAccelerationsAndMatchesFixedStorage) {
  // With dynamic storage advanceKinematics() swaps a and a_prev instead of copying them: the
  // trajectory must be the fixed-size one bit for bit.
  LinearSystem<2> chain;
  chain.mass << 2.0, 0.0, 0.0, 1.0;
  chain.stiffness << 300.0, -100.0, -100.0, 100.0;
  chain.damping << 0.6, -0.2, -0.2, 0.2;
  struct DynamicSystem {
    const LinearSystem<2>& fixed;
    void computeAcceleration(const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                             const Eigen::VectorXd& f, Eigen::VectorXd& a) const {
      LinearSystem<2>::Vector fixed_a;
      fixed.computeAcceleration(x, v, f, fixed_a);
      a.resize(2);
      a.head<2>() = fixed_a;  // fixed size: GCC 12 misreads a dynamic copy's AVX path
    }
  };
  const DynamicSystem dynamic_system{chain};
  const ZhaiIntegrator integrator(1e-3);
  SecondOrderState<LinearSystem<2>::Vector> fixed;
  SecondOrderState<Eigen::VectorXd> dynamic;
  fixed.x << 0.01, -0.02;
  fixed.v << 0.3, 0.1;
  dynamic.x = fixed.x;
  dynamic.v = fixed.v;
  dynamic.a.setZero(2);
  dynamic.a_prev.setZero(2);
  const LinearSystem<2>::Vector force(1.0, -0.5);
  const Eigen::VectorXd dynamic_force = force;
  integrator.initialize(chain, fixed, force);
  integrator.initialize(dynamic_system, dynamic, dynamic_force);
  for (int n = 0; n < 500; ++n) {
    const double* const a_before = dynamic.a.data();
    integrator.advanceKinematics(fixed);
    integrator.advanceKinematics(dynamic);
    ASSERT_EQ(dynamic.a_prev.data(), a_before);  // swapped, not copied
    ASSERT_EQ(dynamic.a_prev(0), fixed.a_prev(0));
    integrator.completeStep(chain, fixed, force);
    integrator.completeStep(dynamic_system, dynamic, dynamic_force);
  }
  EXPECT_EQ(dynamic.x(0), fixed.x(0));
  EXPECT_EQ(dynamic.x(1), fixed.x(1));
  EXPECT_EQ(dynamic.v(0), fixed.v(0));
  EXPECT_EQ(dynamic.v(1), fixed.v(1));
}

double amplitudeAfter(double omega_dt, int steps) {
  const Sdof system = dampedOscillator(1.0, 0.0);
  const ZhaiIntegrator integrator(omega_dt);  // omega = 1
  SecondOrderState<Sdof::Vector> state;
  state.x << 1.0;
  state.v << 0.0;
  const Sdof::Vector zero = Sdof::Vector::Zero();
  integrator.initialize(system, state, zero);
  double amplitude = 0.0;
  for (int n = 0; n < steps; ++n) {
    integrator.advanceKinematics(state);
    integrator.completeStep(system, state, zero);
    amplitude = std::max(amplitude, std::abs(state.x(0)));
  }
  return amplitude;
}

TEST(ZhaiIntegrator, StabilityLimitSeparatesBoundedFromGrowingMotion) {
  const double limit = ZhaiIntegrator::stabilityLimitOmega();
  RecordProperty("stability_limit_omega_dt", std::to_string(limit));
  EXPECT_NEAR(limit, 2.0, 1e-6);  // psi = phi = 1/2 (Zhai 1996)
  EXPECT_LT(amplitudeAfter(0.98 * limit, 20000), 50.0);
  EXPECT_GT(amplitudeAfter(1.02 * limit, 20000), 1e6);
  EXPECT_DOUBLE_EQ(ZhaiIntegrator::stableTimeStep(2000.0), limit / 2000.0);
}

}  // namespace
}  // namespace vtd

// Zhai's explicit two-step integration (Zhai 1996; paper Eq. 28-29).
//
//   x_n = x_{n-1} + v_{n-1} h + (1/2 + psi) a_{n-1} h^2 - psi a_{n-2} h^2
//   v_n = v_{n-1} + (1 + phi) a_{n-1} h - phi a_{n-2} h
//   a_n = M^{-1} (F_n - K x_n - C v_n)
//
// with psi = phi = 1/2, and psi = phi = 0 on the first step. Because x_n and v_n do not depend
// on F_n, a step is split in two: advanceKinematics() (no forces needed) and completeStep(),
// which asks the subsystem for a_n given F_n. The coupling solver may call completeStep() as
// often as it iterates on F_n. An implicit scheme fits the same two calls (its completeStep()
// also corrects x_n and v_n).
#pragma once

#include <Eigen/Core>

#include "vehicle_track_dynamics/core/common/second_order_state.hpp"

namespace vtd {

/// Sets a_0 = M^-1 (F_0 - K x_0 - C v_0) and a_{-1} = a_0 before the first step: the start of
/// every integrator here.
template <class System, class Storage, class Force>
void initializeAcceleration(const System& system, SecondOrderState<Storage>& state,
                            const Force& f0) {
  system.computeAcceleration(state.x, state.v, f0, state.a);
  state.a_prev = state.a;
}

/// A subsystem usable by the integrators provides
///   void computeAcceleration(const Storage& x, const Storage& v, const Force& f, Storage& a)
///   const;
/// that writes a = M^{-1}(f - K x - C v) without allocating.
class ZhaiIntegrator {
 public:
  static constexpr double kPsi = 0.5;
  static constexpr double kPhi = 0.5;

  explicit ZhaiIntegrator(double dt_s) : dt_(dt_s) {}
  double dt() const { return dt_; }

  /// Sets a_0 from the initial x_0, v_0 and F_0 (before the first step).
  template <class System, class Storage, class Force>
  void initialize(const System& system, SecondOrderState<Storage>& state, const Force& f0) const {
    initializeAcceleration(system, state, f0);
  }

  /// Moves x and v from t_{n-1} to t_n; afterwards a_prev holds a_{n-1}, and a is stale until
  /// completeStep() (with dynamic storage the two buffers are swapped, not copied, so a then
  /// holds a_{n-2}).
  template <class Storage>
  void advanceKinematics(SecondOrderState<Storage>& state) const {
    const double h = dt_;
    const double psi = state.step == 0 ? 0.0 : kPsi;
    const double phi = state.step == 0 ? 0.0 : kPhi;
    const double x_by_a = (0.5 + psi) * h * h, x_by_a_prev = psi * h * h;
    const double v_by_a = (1.0 + phi) * h, v_by_a_prev = phi * h;
    // One pass over the four arrays instead of three, with the operations of
    // x += h v + x_by_a a - x_by_a_prev a_prev and v += v_by_a a - v_by_a_prev a_prev in
    // Eigen's order, so the result is the same bit for bit.
    double* __restrict__ x = state.x.data();
    double* __restrict__ v = state.v.data();
    const double* __restrict__ a = state.a.data();
    const double* __restrict__ a_prev = state.a_prev.data();
    const Eigen::Index size = state.x.size();
    for (Eigen::Index i = 0; i < size; ++i) {
      x[i] += (h * v[i] + x_by_a * a[i]) - x_by_a_prev * a_prev[i];
      v[i] += v_by_a * a[i] - v_by_a_prev * a_prev[i];
    }
    if constexpr (Storage::SizeAtCompileTime == Eigen::Dynamic) {
      state.a_prev.swap(state.a);
    } else {
      state.a_prev = state.a;
    }
    ++state.step;
    state.time_s += h;
  }

  /// Computes a_n from F_n. May be repeated with updated forces within the same step.
  template <class System, class Storage, class Force>
  void completeStep(const System& system, SecondOrderState<Storage>& state, const Force& f) const {
    system.computeAcceleration(state.x, state.v, f, state.a);
  }

  /// Largest stable Omega = omega * dt of the scheme for an undamped oscillator, found from the
  /// spectral radius of its amplification matrix (about 1.4 for psi = phi = 1/2; computed, not
  /// assumed).
  static double stabilityLimitOmega();

  /// Largest stable time step for a highest natural frequency omega_max (rad/s).
  static double stableTimeStep(double omega_max_rad_per_s) {
    return stabilityLimitOmega() / omega_max_rad_per_s;
  }

  /// Spectral radius of the scheme's amplification matrix for x'' = -Omega^2 x - Gamma x' with
  /// h = 1, i.e. Omega = omega dt and Gamma = gamma dt for a rate gamma = c / m (1/s).
  static double spectralRadius(double omega_dt, double gamma_dt);

  /// Largest time step at which an oscillator of frequency omega (rad/s) with the damping rate
  /// gamma = c / m (1/s) is stable. Damping treated explicitly is what limits the step where a
  /// stiff dashpot (the creep forces) acts on a small mass (the rail under the wheel):
  /// for omega = 0 the limit is gamma dt <= 1.
  static double stableTimeStep(double omega_rad_per_s, double gamma_per_s);

  /// Largest damping rate gamma = c / m (1/s) stable at the step dt_s beside a frequency omega
  /// (rad/s); 0 when omega dt alone is beyond the limit.
  static double stableDampingRate(double omega_rad_per_s, double dt_s);

 private:
  double dt_;
};

}  // namespace vtd

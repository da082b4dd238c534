// Implicit Newmark-beta integration, average acceleration (beta = 1/4, gamma = 1/2):
//
//   x_n = xt_n + beta h^2 a_n,   xt_n = x_{n-1} + h v_{n-1} + (1/2 - beta) h^2 a_{n-1}
//   v_n = vt_n + gamma h a_n,    vt_n = v_{n-1} + (1 - gamma) h a_{n-1}
//   (M + gamma h C + beta h^2 K) a_n = F_n - C vt_n - K xt_n
//
// It is unconditionally stable for linear systems and second-order accurate, without numerical
// damping. It keeps ZhaiIntegrator's two calls: advanceKinematics() forms the predictors
// (xt, vt) and a first estimate of x_n, v_n with a_n = a_{n-1}; completeStep() solves for a_n
// from F_n and corrects x_n and v_n. Unlike Zhai's scheme, x_n and v_n then depend on F_n, so
// the wheel-rail forces must be iterated. The effective matrices depend on h only and are
// factorised once, in the solver objects below.
#pragma once

#include <Eigen/Core>

#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_model.hpp"

namespace vtd {

/// The predictors xt_n and vt_n of one subsystem (plain data, part of the simulation state),
/// and the acceleration they give without the step's forces, -S^-1 (K xt + C vt) (for the
/// vehicle also -S^-1 F_static): formed once per step by the solver's respondToPredictor(), so
/// that each iteration of the step solves for its forces alone.
template <class Storage>
struct NewmarkPredictor {
  Storage x;
  Storage v;
  Storage free_acceleration;
};

/// Scratch of NewmarkTrackSolver::railResponse(): the rail rows of the modal force and of the
/// acceleration it causes. Kept in the simulation state, so that the solver stays immutable and
/// a step allocates nothing.
struct RailResponseWorkspace {
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> force;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> acceleration;
};

/// a = (M + gamma h C + beta h^2 K)^-1 (F - F_static - C vt - K xt) for the vehicle.
class NewmarkVehicleSolver {
 public:
  /// The wheelsets' DOFs, the last of the vehicle's: the wheel-rail forces act on them alone.
  static constexpr int kFirstWheelsetDof = vehicle_dof::index(vehicle_dof::kWheelset1, 0);
  static constexpr int kWheelsetDofs = vehicle_dof::kWheelsets * vehicle_dof::kPerBody;
  static_assert(kFirstWheelsetDof + kWheelsetDofs == vehicle_dof::kCount,
                "the wheelsets are the vehicle's last bodies");

  NewmarkVehicleSolver(const VehicleModel& vehicle, double dt_s);
  /// Sets predictor.free_acceleration from predictor.x and predictor.v.
  void respondToPredictor(NewmarkPredictor<VehicleVector>& predictor) const;
  /// a = S^-1 F + predictor.free_acceleration.
  void solveAcceleration(const NewmarkPredictor<VehicleVector>& predictor, const VehicleVector& f,
                         VehicleVector& a) const;
  /// The wheelsets' a, x and v of completeStep() for a force f that is zero outside the
  /// wheelsets' DOFs, which are all the wheel-rail model reads; the other bodies are left as
  /// they are. A 20 x 20 product instead of the 35 x 35 one and the full update.
  void respondAtWheelsets(const NewmarkPredictor<VehicleVector>& predictor, const VehicleVector& f,
                          VehicleState& state) const;

 private:
  double dt_;
  Eigen::Matrix<double, kWheelsetDofs, kWheelsetDofs> wheelset_inverse_;  // S^-1 of the wheelsets
  VehicleMatrix inverse_effective_;                                       // S^-1
  VehicleMatrix inverse_effective_stiffness_;                             // S^-1 K
  VehicleMatrix inverse_effective_damping_;                               // S^-1 C
  VehicleVector static_force_;
};

/// The same for the track, block by block: each wavenumber has its own 9x9 effective matrix.
class NewmarkTrackSolver {
 public:
  NewmarkTrackSolver(const TrackModel& track, double dt_s);
  /// Sets predictor.free_acceleration from predictor.x and predictor.v.
  void respondToPredictor(NewmarkPredictor<TrackBlock>& predictor) const;
  /// a = S^-1 F + predictor.free_acceleration, block by block.
  void solveAcceleration(const NewmarkPredictor<TrackBlock>& predictor, const TrackBlock& f,
                         TrackBlock& a) const;

  /// Both rails' motion at the sections of the vehicle's wheelsets, shapes.row(w)
  /// (rails[2 w + side]), without rail loads: x = xt + beta h^2 a_free, v = vt + gamma h a_free.
  /// Once per step.
  void freeRailMotions(const NewmarkPredictor<TrackBlock>& predictor, const ModeShapes& shapes,
                       RailSectionMotion* rails) const;
  /// The rails' motion at the same sections under the loads (2 w + side, each at its wheelset's
  /// section): free + the response of the rail DOFs alone, sum_k s_j(k) R_k f_k with R_k the
  /// rail rows and columns of S_k^-1 (the loads act on the rails only). It equals completeStep()
  /// with assembleWheelsetLoads() followed by railMotion(), to rounding, without the sleeper
  /// rows, the full state update or the 9 x 9 blocks.
  void railResponse(const ModeShapes& shapes, const RailLoad* loads, const RailSectionMotion* free,
                    RailResponseWorkspace& workspace, RailSectionMotion* rails) const;
  /// A workspace sized for railResponse().
  RailResponseWorkspace railResponseWorkspace() const;

 private:
  static constexpr int kRailDofs = 6;  // left y, z, phi; right y, z, phi: the first rows
  double dt_;
  double load_scale_;
  // Per block k, as rows over k (column k - 1), so that every product is a few vectorised
  // passes over the wavenumbers: entry (r, c) of S_k^-1 at row 9 r + c, and of
  // [S_k^-1 K_k | S_k^-1 C], which maps -(xt, vt) to the free acceleration, at row 18 r + c.
  using EntryRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  EntryRows inverse_entries_;
  EntryRows response_entries_;
};

class NewmarkIntegrator {
 public:
  static constexpr double kBeta = 0.25;
  static constexpr double kGamma = 0.5;

  explicit NewmarkIntegrator(double dt_s) : dt_(dt_s) {}
  double dt() const { return dt_; }

  /// Sets a_0 from the initial x_0, v_0 and F_0 (before the first step).
  template <class System, class Storage, class Force>
  void initialize(const System& system, SecondOrderState<Storage>& state, const Force& f0) const {
    initializeAcceleration(system, state, f0);
  }

  /// Forms the predictors from t_{n-1} and a first estimate of x_n, v_n (with a_n = a_{n-1}).
  template <class Storage>
  void advanceKinematics(SecondOrderState<Storage>& state,
                         NewmarkPredictor<Storage>& predictor) const {
    const double h = dt_;
    predictor.x = state.x + h * state.v + ((0.5 - kBeta) * h * h) * state.a;
    predictor.v = state.v + ((1.0 - kGamma) * h) * state.a;
    state.a_prev = state.a;
    state.x = predictor.x + (kBeta * h * h) * state.a;
    state.v = predictor.v + (kGamma * h) * state.a;
    ++state.step;
    state.time_s += h;
  }

  /// Solves a_n for F_n and corrects x_n, v_n. May be repeated within the same step, after the
  /// solver's respondToPredictor() for this step's predictor.
  template <class Solver, class Storage, class Force>
  void completeStep(const Solver& solver, SecondOrderState<Storage>& state,
                    const NewmarkPredictor<Storage>& predictor, const Force& f) const {
    const double h = dt_;
    solver.solveAcceleration(predictor, f, state.a);
    state.x = predictor.x + (kBeta * h * h) * state.a;
    state.v = predictor.v + (kGamma * h) * state.a;
  }

 private:
  double dt_;
};

}  // namespace vtd

#include "vehicle_track_dynamics/core/newmark_integrator.hpp"

#include <Eigen/LU>

namespace vtd {

NewmarkVehicleSolver::NewmarkVehicleSolver(const VehicleModel& vehicle, double dt_s) {
  const double h = dt_s;
  const VehicleMatrix effective = vehicle.mass() +
                                  NewmarkIntegrator::kGamma * h * vehicle.damping() +
                                  NewmarkIntegrator::kBeta * h * h * vehicle.stiffness();
  const Eigen::PartialPivLU<VehicleMatrix> lu(effective);
  inverse_effective_ = lu.inverse();
  inverse_effective_stiffness_ = inverse_effective_ * vehicle.stiffness();
  inverse_effective_damping_ = inverse_effective_ * vehicle.damping();
  static_force_ = vehicle.staticContactForce();
}

void NewmarkVehicleSolver::respondToPredictor(NewmarkPredictor<VehicleVector>& predictor) const {
  predictor.free_acceleration.noalias() = -(inverse_effective_ * static_force_);
  predictor.free_acceleration.noalias() -= inverse_effective_stiffness_ * predictor.x;
  predictor.free_acceleration.noalias() -= inverse_effective_damping_ * predictor.v;
}

void NewmarkVehicleSolver::solveAcceleration(const NewmarkPredictor<VehicleVector>& predictor,
                                             const VehicleVector& f, VehicleVector& a) const {
  a = predictor.free_acceleration;
  a.noalias() += inverse_effective_ * f;
}

NewmarkTrackSolver::NewmarkTrackSolver(const TrackModel& track, double dt_s) {
  constexpr int n = track_dof::kPerMode;
  const double h = dt_s;
  const TrackMatrix9 mass = track.blockMass().asDiagonal();
  const TrackMatrix9& damping = track.blockDamping();
  inverses_.resize(track.modes());
  responses_.resize(track.modes());
  for (int k = 1; k <= track.modes(); ++k) {
    const TrackMatrix9 stiffness = track.blockStiffness(k);
    const TrackMatrix9 effective = mass + NewmarkIntegrator::kGamma * h * damping +
                                   NewmarkIntegrator::kBeta * h * h * stiffness;
    const TrackMatrix9 inverse = Eigen::PartialPivLU<TrackMatrix9>(effective).inverse();
    inverses_[k - 1] = inverse;
    responses_[k - 1].leftCols<n>() = inverse * stiffness;
    responses_[k - 1].rightCols<n>() = inverse * damping;
  }
}

// The blocks' products take fixed-size copies of the strided columns of the row-major track
// arrays, which Eigen unrolls; on the strided blocks themselves it takes its general kernel.
void NewmarkTrackSolver::respondToPredictor(NewmarkPredictor<TrackBlock>& predictor) const {
  constexpr int n = track_dof::kPerMode;
  Eigen::Matrix<double, 2 * n, 1> stacked;
  for (int k = 0; k < static_cast<int>(responses_.size()); ++k) {
    stacked.head<n>() = -predictor.x.col(k);
    stacked.tail<n>() = -predictor.v.col(k);
    const Eigen::Matrix<double, n, 1> free = responses_[k].lazyProduct(stacked);
    predictor.free_acceleration.col(k) = free;
  }
}

void NewmarkTrackSolver::solveAcceleration(const NewmarkPredictor<TrackBlock>& predictor,
                                           const TrackBlock& f, TrackBlock& a) const {
  constexpr int n = track_dof::kPerMode;
  for (int k = 0; k < static_cast<int>(inverses_.size()); ++k) {
    const Eigen::Matrix<double, n, 1> force = f.col(k);
    const Eigen::Matrix<double, n, 1> response = inverses_[k].lazyProduct(force);
    a.col(k) = predictor.free_acceleration.col(k) + response;
  }
}

}  // namespace vtd

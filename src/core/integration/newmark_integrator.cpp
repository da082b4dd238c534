#include "vehicle_track_dynamics/core/integration/newmark_integrator.hpp"

#include <Eigen/LU>

namespace vtd {

NewmarkVehicleSolver::NewmarkVehicleSolver(const VehicleModel& vehicle, double dt_s) : dt_(dt_s) {
  const double h = dt_s;
  const VehicleMatrix effective = vehicle.mass() +
                                  NewmarkIntegrator::kGamma * h * vehicle.damping() +
                                  NewmarkIntegrator::kBeta * h * h * vehicle.stiffness();
  const Eigen::PartialPivLU<VehicleMatrix> lu(effective);
  inverse_effective_ = lu.inverse();
  inverse_effective_stiffness_ = inverse_effective_ * vehicle.stiffness();
  inverse_effective_damping_ = inverse_effective_ * vehicle.damping();
  static_force_ = vehicle.staticContactForce();
  wheelset_inverse_ = inverse_effective_.bottomRightCorner<kWheelsetDofs, kWheelsetDofs>();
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

void NewmarkVehicleSolver::respondAtWheelsets(const NewmarkPredictor<VehicleVector>& predictor,
                                              const VehicleVector& f, VehicleState& state) const {
  constexpr int n = kWheelsetDofs;
  const double h = dt_;
  const Eigen::Matrix<double, n, 1> force = f.tail<n>();
  const Eigen::Matrix<double, n, 1> a =
      predictor.free_acceleration.tail<n>() + wheelset_inverse_.lazyProduct(force);
  state.a.tail<n>() = a;
  state.x.tail<n>() = predictor.x.tail<n>() + (NewmarkIntegrator::kBeta * h * h) * a;
  state.v.tail<n>() = predictor.v.tail<n>() + (NewmarkIntegrator::kGamma * h) * a;
}

NewmarkTrackSolver::NewmarkTrackSolver(const TrackModel& track, double dt_s)
    : dt_(dt_s), load_scale_(track.modalLoadScale()) {
  constexpr int n = track_dof::kPerMode;
  const double h = dt_s;
  const TrackMatrix9 mass = track.blockMass().asDiagonal();
  const TrackMatrix9& damping = track.blockDamping();
  inverse_entries_.resize(n * n, track.modes());
  response_entries_.resize(2 * n * n, track.modes());
  for (int k = 1; k <= track.modes(); ++k) {
    const TrackMatrix9 stiffness = track.blockStiffness(k);
    const TrackMatrix9 effective = mass + NewmarkIntegrator::kGamma * h * damping +
                                   NewmarkIntegrator::kBeta * h * h * stiffness;
    const TrackMatrix9 inverse = Eigen::PartialPivLU<TrackMatrix9>(effective).inverse();
    const TrackMatrix9 inverse_stiffness = inverse * stiffness;
    const TrackMatrix9 inverse_damping = inverse * damping;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        inverse_entries_(n * r + c, k - 1) = inverse(r, c);
        response_entries_(2 * n * r + c, k - 1) = inverse_stiffness(r, c);
        response_entries_(2 * n * r + n + c, k - 1) = inverse_damping(r, c);
      }
    }
  }
}

// Row by row over the wavenumbers: each term is one vectorised pass over contiguous rows.
void NewmarkTrackSolver::respondToPredictor(NewmarkPredictor<TrackBlock>& predictor) const {
  constexpr int n = track_dof::kPerMode;
  for (int r = 0; r < n; ++r) {
    auto free = predictor.free_acceleration.row(r);
    const int e = 2 * n * r;
    free = -response_entries_.row(e).cwiseProduct(predictor.x.row(0));
    for (int c = 1; c < n; ++c)
      free -= response_entries_.row(e + c).cwiseProduct(predictor.x.row(c));
    for (int c = 0; c < n; ++c) {
      free -= response_entries_.row(e + n + c).cwiseProduct(predictor.v.row(c));
    }
  }
}

void NewmarkTrackSolver::solveAcceleration(const NewmarkPredictor<TrackBlock>& predictor,
                                           const TrackBlock& f, TrackBlock& a) const {
  constexpr int n = track_dof::kPerMode;
  for (int r = 0; r < n; ++r) {
    auto out = a.row(r);
    out = predictor.free_acceleration.row(r);
    for (int c = 0; c < n; ++c) out += inverse_entries_.row(n * r + c).cwiseProduct(f.row(c));
  }
}

namespace {

using RailVector = Eigen::Matrix<double, 6, 1>;

void setMotion(const RailVector& x, const RailVector& v, RailSectionMotion& left,
               RailSectionMotion& right) {
  left = {x(0), x(1), x(2), v(0), v(1), v(2)};
  right = {x(3), x(4), x(5), v(3), v(4), v(5)};
}

}  // namespace

void NewmarkTrackSolver::freeRailMotions(const NewmarkPredictor<TrackBlock>& predictor,
                                         const ModeShapes& shapes, RailSectionMotion* rails) const {
  const double h = dt_;
  const double beta_h2 = NewmarkIntegrator::kBeta * h * h, gamma_h = NewmarkIntegrator::kGamma * h;
  for (int w = 0; w < vehicle_dof::kWheelsets; ++w) {
    const auto shape = shapes.row(w);
    RailVector x, v;
    for (int r = 0; r < kRailDofs; ++r) {
      const double a = shape.dot(predictor.free_acceleration.row(r));
      x(r) = shape.dot(predictor.x.row(r)) + beta_h2 * a;
      v(r) = shape.dot(predictor.v.row(r)) + gamma_h * a;
    }
    setMotion(x, v, rails[2 * w], rails[2 * w + 1]);
  }
}

RailResponseWorkspace NewmarkTrackSolver::railResponseWorkspace() const {
  const Eigen::Index modes = inverse_entries_.cols();
  RailResponseWorkspace workspace;
  workspace.force.setZero(kRailDofs, modes);
  workspace.acceleration.setZero(kRailDofs, modes);
  return workspace;
}

void NewmarkTrackSolver::railResponse(const ModeShapes& shapes, const RailLoad* loads,
                                      const RailSectionMotion* free,
                                      RailResponseWorkspace& workspace,
                                      RailSectionMotion* rails) const {
  constexpr int wheelsets = vehicle_dof::kWheelsets;
  static_assert(wheelsets == 4, "the modal force below sums four wheelsets");
  const double h = dt_;
  // Each wheelset's loads in the rail DOFs' order, scaled to modal force: column w.
  Eigen::Matrix<double, kRailDofs, wheelsets> load;
  for (int w = 0; w < wheelsets; ++w) {
    for (int side = 0; side < 2; ++side) {
      const RailLoad& l = loads[2 * w + side];
      load.col(w).segment<3>(3 * side) << l.lateral_n, l.vertical_n, l.torsion_nm;
    }
  }
  load *= load_scale_;
  auto& force = workspace.force;
  auto& acceleration = workspace.acceleration;
  for (int r = 0; r < kRailDofs; ++r) {
    force.row(r) = load(r, 0) * shapes.row(0) + load(r, 1) * shapes.row(1) +
                   load(r, 2) * shapes.row(2) + load(r, 3) * shapes.row(3);
  }
  for (int r = 0; r < kRailDofs; ++r) {
    const int e = track_dof::kPerMode * r;  // R_k is the top-left corner of S_k^-1
    acceleration.row(r) = inverse_entries_.row(e).cwiseProduct(force.row(0)) +
                          inverse_entries_.row(e + 1).cwiseProduct(force.row(1)) +
                          inverse_entries_.row(e + 2).cwiseProduct(force.row(2)) +
                          inverse_entries_.row(e + 3).cwiseProduct(force.row(3)) +
                          inverse_entries_.row(e + 4).cwiseProduct(force.row(4)) +
                          inverse_entries_.row(e + 5).cwiseProduct(force.row(5));
  }
  for (int w = 0; w < wheelsets; ++w) {
    RailVector response;
    for (int r = 0; r < kRailDofs; ++r) response(r) = shapes.row(w).dot(acceleration.row(r));
    const RailSectionMotion& left = free[2 * w];
    const RailSectionMotion& right = free[2 * w + 1];
    RailVector x, v;
    x << left.lateral_m, left.vertical_m, left.roll_rad, right.lateral_m, right.vertical_m,
        right.roll_rad;
    v << left.lateral_mps, left.vertical_mps, left.roll_radps, right.lateral_mps,
        right.vertical_mps, right.roll_radps;
    x += (NewmarkIntegrator::kBeta * h * h) * response;
    v += (NewmarkIntegrator::kGamma * h) * response;
    setMotion(x, v, rails[2 * w], rails[2 * w + 1]);
  }
}

}  // namespace vtd

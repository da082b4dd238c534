// Newmark's reduced responses against the full solve they stand for: within a step the
// subsystems are affine in the wheel-rail forces, so the wheelsets' motion and the rails' motion
// at the wheels from respondAtWheelsets() and railResponse() must equal completeStep() followed
// by reading those motions, for any predictor, loads and wheelset positions.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <random>

#include "vehicle_track_dynamics/core/integration/newmark_integrator.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"
#include "vehicle_track_dynamics/core/track/track_parameters.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_model.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_parameters.hpp"

namespace vtd {
namespace {

constexpr double kDt = 1e-4;

std::mt19937& generator() {
  static std::mt19937 engine(20171218);
  return engine;
}

double uniform(double scale) {
  return std::uniform_real_distribution<double>(-scale, scale)(generator());
}

template <class Matrix>
void randomize(Matrix& m, double scale) {
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = uniform(scale);
}

// |a - b| within tol of the larger magnitude among the compared values (their natural scale).
void expectMotionNear(const RailSectionMotion& a, const RailSectionMotion& b, double x_scale,
                      double v_scale) {
  constexpr double kRelative = 1e-12;
  EXPECT_NEAR(a.lateral_m, b.lateral_m, kRelative * x_scale);
  EXPECT_NEAR(a.vertical_m, b.vertical_m, kRelative * x_scale);
  EXPECT_NEAR(a.roll_rad, b.roll_rad, kRelative * x_scale);
  EXPECT_NEAR(a.lateral_mps, b.lateral_mps, kRelative * v_scale);
  EXPECT_NEAR(a.vertical_mps, b.vertical_mps, kRelative * v_scale);
  EXPECT_NEAR(a.roll_radps, b.roll_radps, kRelative * v_scale);
}

TEST(NewmarkTrackSolver, RailResponseEqualsTheFullSolveAtTheWheels) {
  const TrackModel track{TrackParameters{}};
  const NewmarkTrackSolver solver(track, kDt);
  const NewmarkIntegrator integrator(kDt);
  const int modes = track.modes();

  TrackState state = track.restState(0.0);
  NewmarkPredictor<TrackBlock> predictor{TrackBlock(track_dof::kPerMode, modes),
                                         TrackBlock(track_dof::kPerMode, modes),
                                         TrackBlock(track_dof::kPerMode, modes)};
  randomize(predictor.x, 1e-4);
  randomize(predictor.v, 1e-2);
  solver.respondToPredictor(predictor);

  // Wheelsets somewhere in the window, not at sleepers; loads of wheel-rail size.
  ModeShapes shapes(vehicle_dof::kWheelsets, modes);
  std::array<double, vehicle_dof::kWheelsets> x_m{};
  for (int w = 0; w < vehicle_dof::kWheelsets; ++w) {
    x_m[w] = state.window_origin_m + track.windowLength() * (0.3 + 0.11 * w + 0.003 * uniform(1));
  }
  track.modeShapes(state, x_m.data(), vehicle_dof::kWheelsets, shapes);
  std::array<RailLoad, 2 * vehicle_dof::kWheelsets> loads{};
  for (int i = 0; i < 2 * vehicle_dof::kWheelsets; ++i) {
    loads[i] = {static_cast<RailSide>(i % 2), x_m[i / 2], uniform(2e4), -7e4 + uniform(1e4),
                uniform(2e3)};
  }

  std::array<RailSectionMotion, 2 * vehicle_dof::kWheelsets> free{}, reduced{}, full{};
  solver.freeRailMotions(predictor, shapes, free.data());
  RailResponseWorkspace workspace = solver.railResponseWorkspace();
  solver.railResponse(shapes, loads.data(), free.data(), workspace, reduced.data());

  // The oracle: loads and motions through the public point-load forms, which evaluate the mode
  // shapes themselves, and the full block solve.
  TrackBlock force = TrackBlock::Zero(track_dof::kPerMode, modes);
  for (const RailLoad& load : loads) track.addLoad(state, load, force);
  integrator.completeStep(solver, state, predictor, force);
  for (int i = 0; i < 2 * vehicle_dof::kWheelsets; ++i) {
    full[i] = track.railMotion(state, static_cast<RailSide>(i % 2), x_m[i / 2]);
  }

  // The loads must move the rails, or the comparison would only check the free part.
  double moved = 0.0;
  for (int i = 0; i < 2 * vehicle_dof::kWheelsets; ++i) {
    moved = std::max(moved, std::abs(full[i].vertical_m - free[i].vertical_m));
  }
  EXPECT_GT(moved, 1e-7);
  const double x_scale = state.x.cwiseAbs().maxCoeff() * modes;
  const double v_scale = state.v.cwiseAbs().maxCoeff() * modes;
  for (int i = 0; i < 2 * vehicle_dof::kWheelsets; ++i) {
    SCOPED_TRACE(i);
    expectMotionNear(reduced[i], full[i], x_scale, v_scale);
  }
}

TEST(NewmarkVehicleSolver, WheelsetResponseEqualsTheFullSolve) {
  const VehicleModel vehicle{VehicleParameters{}};
  const NewmarkVehicleSolver solver(vehicle, kDt);
  const NewmarkIntegrator integrator(kDt);
  NewmarkPredictor<VehicleVector> predictor;
  randomize(predictor.x, 1e-3);
  randomize(predictor.v, 1e-1);
  solver.respondToPredictor(predictor);
  VehicleVector force = VehicleVector::Zero();
  Eigen::Matrix<double, NewmarkVehicleSolver::kWheelsetDofs, 1> wheelset_force;
  randomize(wheelset_force, 5e4);
  force.tail<NewmarkVehicleSolver::kWheelsetDofs>() = wheelset_force;

  VehicleState full, reduced;
  full.x = full.v = full.a = full.a_prev = VehicleVector::Zero();
  reduced = full;
  integrator.completeStep(solver, full, predictor, force);
  solver.respondAtWheelsets(predictor, force, reduced);

  constexpr int first = NewmarkVehicleSolver::kFirstWheelsetDof;
  for (int i = first; i < vehicle_dof::kCount; ++i) {
    SCOPED_TRACE(vehicle_dof::name(i));
    EXPECT_NEAR(reduced.a(i), full.a(i), 1e-12 * full.a.cwiseAbs().maxCoeff());
    EXPECT_NEAR(reduced.x(i), full.x(i), 1e-12 * full.x.cwiseAbs().maxCoeff());
    EXPECT_NEAR(reduced.v(i), full.v(i), 1e-12 * full.v.cwiseAbs().maxCoeff());
  }
  // The other bodies are left alone.
  EXPECT_TRUE(reduced.x.head<first>().isZero(0.0));
  // And the wheelsets did respond to the force.
  EXPECT_GT((full.a - predictor.free_acceleration)
                .tail<NewmarkVehicleSolver::kWheelsetDofs>()
                .cwiseAbs()
                .maxCoeff(),
            1e-3);
}

}  // namespace
}  // namespace vtd

#include "vehicle_track_dynamics/core/contact/rigid_wheelset_contact.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vtd {

RigidWheelsetContact solveRigidWheelset(const WheelRailGeometry& geometry, double lateral_m,
                                        double yaw_rad) {
  // Gaps change exactly by the vertical shift, so only the roll needs iterating: secant on
  // gap_left - gap_right = 0, then the vertical position closes both gaps.
  WheelsetPose pose;
  pose.lateral_m = lateral_m;
  pose.yaw_rad = yaw_rad;
  auto imbalance = [&](double roll) {
    pose.roll_rad = roll;
    return geometry.solve(WheelSide::kLeft, pose, {}).vertical_gap_m -
           geometry.solve(WheelSide::kRight, pose, {}).vertical_gap_m;
  };
  double roll0 = 0.0, roll1 = 1e-4;
  double f0 = imbalance(roll0), f1 = imbalance(roll1);
  for (int iteration = 0; iteration < 60 && std::abs(f1) > 1e-11; ++iteration) {
    if (f1 == f0) break;
    const double roll2 = roll1 - f1 * (roll1 - roll0) / (f1 - f0);
    roll0 = roll1;
    f0 = f1;
    roll1 = std::clamp(roll2, -0.05, 0.05);
    f1 = imbalance(roll1);
  }
  RigidWheelsetContact result;
  result.lateral_m = lateral_m;
  result.roll_rad = roll1;
  pose.roll_rad = roll1;
  const double gap = geometry.solve(WheelSide::kLeft, pose, {}).vertical_gap_m;
  pose.vertical_m = -gap;
  result.vertical_m = pose.vertical_m;
  result.left = geometry.solve(WheelSide::kLeft, pose, {});
  result.right = geometry.solve(WheelSide::kRight, pose, {});
  return result;
}

double equivalentConicity(const WheelRailGeometry& geometry, double amplitude_m) {
  // Delta r(y) on a fine grid, then the Klingel motion by a fixed-step integration in distance.
  const double range = amplitude_m * 1.05 + 1e-4;
  const int points = 401;
  std::vector<double> ys(points), dr(points);
  for (int i = 0; i < points; ++i) {
    ys[i] = -range + 2.0 * range * i / (points - 1);
    dr[i] = solveRigidWheelset(geometry, ys[i]).rollingRadiusDifference();
  }
  auto deltaR = [&](double y) {
    const double f = std::clamp((y + range) / (2.0 * range) * (points - 1), 0.0, points - 1.0001);
    const int i = static_cast<int>(f);
    return dr[i] + (f - i) * (dr[i + 1] - dr[i]);
  };
  const RigidWheelsetContact centred = solveRigidWheelset(geometry, 0.0);
  const double e0 = 0.5 * (centred.left.wheel_point_m.y() - centred.right.wheel_point_m.y());
  const double r0 = geometry.settings().nominal_wheel_radius_m;
  // y'' = -dr / (2 r0 e0) from y = A, y' = 0; the first return to y' = 0 with y < 0 and the next
  // one with y > 0 give the wavelength (velocity Verlet in the distance x).
  double y = amplitude_m, v = 0.0, x = 0.0;
  const double h = 1e-3;  // m of track
  double previous_v = 0.0;
  std::vector<double> turning;
  double accel = -deltaR(y) / (2 * r0 * e0);
  while (x < 2000.0 && turning.size() < 3) {
    const double v_half = v + 0.5 * h * accel;
    y += h * v_half;
    accel = -deltaR(y) / (2 * r0 * e0);
    v = v_half + 0.5 * h * accel;
    x += h;
    if (previous_v != 0.0 && (previous_v < 0.0) != (v < 0.0)) {
      // Linear interpolation of the zero crossing of y'.
      turning.push_back(x - h * v / (v - previous_v));
    }
    previous_v = v;
  }
  if (turning.size() < 2) return 0.0;  // no oscillation: no restoring conicity
  const double wavelength = 2.0 * (turning[1] - turning[0]);
  return r0 * e0 * std::pow(2.0 * M_PI / wavelength, 2);
}

}  // namespace vtd

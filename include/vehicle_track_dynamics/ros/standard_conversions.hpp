// Core state to standard ROS messages (geometry_msgs/WrenchStamped, sensor_msgs/Imu), for tools
// that know no package message. Free functions like message_conversions.hpp: they overwrite
// messages in place, so a caller that keeps its messages does not allocate per sample. Stamps
// are simulation time.
#pragma once

#include <geometry_msgs/WrenchStamped.h>
#include <sensor_msgs/Imu.h>

#include <Eigen/Core>
#include <array>
#include <string>

#include "vehicle_track_dynamics/core/coupling/simulation.hpp"

namespace vtd {
namespace ros_conversions {

/// Wheel id of wheel i (2 w + side, 0 left): "1L", "1R", ..., "4R".
std::string wheelId(int wheel);
/// Frame of wheel i's contact point (published by the visualizer): "contact_1L", ...
std::string contactFrame(int wheel);

/// The wheel-rail force on wheel i (N) and its moment about the contact point (N m), in track
/// axes (x forward, y left, z up), in the frame contact_<id>, whose axes are the track's.
void toWrench(const SimulationState& state, int wheel, geometry_msgs::WrenchStamped& message);

/// Where an IMU sits: on a body of the 35-DOF model, at an offset from its centre of mass.
struct ImuSite {
  std::string name;      ///< topic under imu/: "car_body", "bogie_1", "axlebox_1L", ...
  std::string frame_id;  ///< the body's frame as the visualizer names it
  int body = 0;          ///< vehicle_dof body index
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< from the body's centre, body axes
  /// False for an axlebox: it rides on the wheelset but does not turn with its pitch (spin).
  bool follows_pitch = true;
};

constexpr int kImuSites = 3 + kWheels;

/// The car body and both bogie frames at their centres of mass, and an axlebox on each
/// journal: at the wheelset centre +-d_w laterally (half_primary_lateral_distance, where the
/// primary springs sit on the axleboxes), left first.
std::array<ImuSite, kImuSites> imuSites(const Simulation& simulation);

/// REP-145 reading of an ideal IMU at `site`: orientation of the body relative to the track
/// frame; angular velocity the body's roll, pitch and yaw rates; linear acceleration the
/// specific force a - g in the body axes (+g up at rest), with the rotational term alpha x r at
/// the offset. Rigid-body kinematics to first order in the angular rates (no centripetal term).
void toImu(const Simulation& simulation, const SimulationState& state, const ImuSite& site,
           sensor_msgs::Imu& message);

}  // namespace ros_conversions
}  // namespace vtd

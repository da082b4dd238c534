#include "vehicle_track_dynamics/ros/standard_conversions.hpp"

#include <Eigen/Geometry>

#include "vehicle_track_dynamics/ros/message_conversions.hpp"

namespace vtd {
namespace ros_conversions {
namespace {

namespace dof = vehicle_dof;

void copy(const Eigen::Vector3d& from, geometry_msgs::Vector3& to) {
  to.x = from.x();
  to.y = from.y();
  to.z = from.z();
}

Eigen::Vector3d bodyVector(const VehicleVector& values, int body, bool follows_pitch) {
  return {values(dof::index(body, dof::kRoll)),
          follows_pitch ? values(dof::index(body, dof::kPitch)) : 0.0,
          values(dof::index(body, dof::kYaw))};
}

}  // namespace

std::string wheelId(int wheel) {
  return std::to_string(wheel / 2 + 1) + (wheel % 2 == 0 ? "L" : "R");
}

std::string contactFrame(int wheel) { return "contact_" + wheelId(wheel); }

void toWrench(const SimulationState& state, int wheel, geometry_msgs::WrenchStamped& message) {
  const WheelContact& c = state.contacts[wheel];
  message.header.stamp = toRosTime(state.vehicle.time_s);
  // Named once: assigning an equal string does not allocate, building one would.
  static const std::array<std::string, kWheels> frames = [] {
    std::array<std::string, kWheels> names;
    for (int i = 0; i < kWheels; ++i) names[i] = contactFrame(i);
    return names;
  }();
  if (message.header.frame_id != frames[wheel]) message.header.frame_id = frames[wheel];
  copy(c.force_on_wheel_n, message.wrench.force);
  copy(c.moment_on_wheel_nm, message.wrench.torque);
}

std::array<ImuSite, kImuSites> imuSites(const Simulation& simulation) {
  const double d_w = simulation.models().vehicle.parameters().half_primary_lateral_distance_m;
  std::array<ImuSite, kImuSites> sites;
  sites[0] = {"car_body", "car_body", dof::kCarBody, Eigen::Vector3d::Zero(), true};
  sites[1] = {"bogie_1", "frame_1", dof::kFrame1, Eigen::Vector3d::Zero(), true};
  sites[2] = {"bogie_2", "frame_2", dof::kFrame2, Eigen::Vector3d::Zero(), true};
  for (int i = 0; i < kWheels; ++i) {
    const int w = i / 2;
    sites[3 + i] = {"axlebox_" + wheelId(i), "wheelset_" + std::to_string(w + 1),
                    dof::wheelsetBody(w), Eigen::Vector3d(0.0, i % 2 == 0 ? d_w : -d_w, 0.0),
                    false};
  }
  return sites;
}

void toImu(const Simulation& simulation, const SimulationState& state, const ImuSite& site,
           sensor_msgs::Imu& message) {
  const VehicleState& s = state.vehicle;
  const double g = simulation.models().vehicle.parameters().gravity_mps2;
  message.header.stamp = toRosTime(s.time_s);
  if (message.header.frame_id != site.frame_id) message.header.frame_id = site.frame_id;

  const Eigen::Vector3d angles = bodyVector(s.x, site.body, site.follows_pitch);
  const Eigen::Vector3d rates = bodyVector(s.v, site.body, site.follows_pitch);
  const Eigen::Vector3d angular_acceleration = bodyVector(s.a, site.body, site.follows_pitch);
  // REP-103 ZYX order, as the visualizer's TF (without its motion scale).
  const Eigen::Quaterniond q = Eigen::AngleAxisd(angles.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(angles.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(angles.x(), Eigen::Vector3d::UnitX());
  message.orientation.w = q.w();
  message.orientation.x = q.x();
  message.orientation.y = q.y();
  message.orientation.z = q.z();
  copy(rates, message.angular_velocity);

  // The bodies run at constant speed on the tangent track: no longitudinal acceleration.
  const Eigen::Vector3d centre(0.0, s.a(dof::index(site.body, dof::kLateral)),
                               s.a(dof::index(site.body, dof::kVertical)));
  const Eigen::Vector3d at_site = centre + angular_acceleration.cross(site.offset_m);
  const Eigen::Vector3d specific_force = at_site + Eigen::Vector3d(0.0, 0.0, g);
  copy(q.conjugate() * specific_force, message.linear_acceleration);

  // Noise-free values with no noise model: all-zero covariances, which sensor_msgs/Imu reads
  // as "covariance unknown" (-1 would mean the quantity is not provided).
  message.orientation_covariance.fill(0.0);
  message.angular_velocity_covariance.fill(0.0);
  message.linear_acceleration_covariance.fill(0.0);
}

}  // namespace ros_conversions
}  // namespace vtd

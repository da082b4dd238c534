// The standard messages of the simulator without a ROS master: the wrenches carry the contact
// forces in the contact frames, the IMUs read the specific force (g up at rest, g + a under a
// vertical acceleration, the lever arm of an angular acceleration at the axleboxes, gravity
// tilted into a rolled body), refilling them does not allocate, and the diagnostics levels
// follow the node's status.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

// The models' headers come first: the counter redeclares posix_memalign, which mm_malloc.h
// (pulled in by Eigen) declares with a different exception specifier.
#include "vehicle_track_dynamics/core/coupling/scenario_models.hpp"
#include "vehicle_track_dynamics/ros/node_diagnostics.hpp"
#include "vehicle_track_dynamics/ros/standard_conversions.hpp"
// clang-format off
#include "../core/allocation_counter.hpp"
// clang-format on

namespace vtd {
namespace {

namespace dof = vehicle_dof;
using ros_conversions::imuSites;
using ros_conversions::toImu;

constexpr double kG = 9.81;

struct Fixture {
  explicit Fixture(const std::vector<std::string>& overrides = {})
      : loaded(loadScenarioAndModels(VTD_SOURCE_DIR "/config/scenarios/smooth_track_short.yaml",
                                     overrides)),
        simulation(*loaded.models, loaded.scenario),
        state(simulation.initialState()),
        sites(imuSites(simulation)) {}
  /// Every body at rest in its equilibrium, for the closed forms (the initial state has the
  /// wheelsets' small accelerations on the flexible track).
  void rest() {
    state.vehicle.x.setZero();
    state.vehicle.v.setZero();
    state.vehicle.a.setZero();
  }
  sensor_msgs::Imu read(int site) const {
    sensor_msgs::Imu message;
    toImu(simulation, state, sites[site], message);
    return message;
  }
  LoadedScenario loaded;
  Simulation simulation;
  SimulationState state;
  std::array<ros_conversions::ImuSite, ros_conversions::kImuSites> sites;
};

int siteIndex(const Fixture& f, const std::string& name) {
  for (std::size_t k = 0; k < f.sites.size(); ++k) {
    if (f.sites[k].name == name) return static_cast<int>(k);
  }
  ADD_FAILURE() << "no IMU site " << name;
  return 0;
}

TEST(StandardMessages, SitesAreNamedAfterTheBodiesAndWheels) {
  const Fixture f;
  std::set<std::string> names, frames;
  for (const auto& site : f.sites) {
    names.insert(site.name);
    frames.insert(site.frame_id);
  }
  EXPECT_EQ(names, (std::set<std::string>{"car_body", "bogie_1", "bogie_2", "axlebox_1L",
                                          "axlebox_1R", "axlebox_2L", "axlebox_2R", "axlebox_3L",
                                          "axlebox_3R", "axlebox_4L", "axlebox_4R"}));
  EXPECT_EQ(frames, (std::set<std::string>{"car_body", "frame_1", "frame_2", "wheelset_1",
                                           "wheelset_2", "wheelset_3", "wheelset_4"}));
  const auto& left = f.sites[siteIndex(f, "axlebox_3L")];
  EXPECT_EQ(left.body, dof::wheelsetBody(2));
  EXPECT_DOUBLE_EQ(left.offset_m.y(), 1.0);  // crh2.yaml: half_primary_lateral_distance
  EXPECT_DOUBLE_EQ(f.sites[siteIndex(f, "axlebox_3R")].offset_m.y(), -1.0);
}

TEST(StandardMessages, CarBodyImuReadsGravityUpOnSmoothTrack) {
  Fixture f({"duration_s=0.05"});
  for (long n = 0; n < f.loaded.scenario.steps(); ++n) f.simulation.step(f.state);
  ASSERT_GT(f.state.vehicle.time_s, 0.049);
  const sensor_msgs::Imu car = f.read(siteIndex(f, "car_body"));
  EXPECT_NEAR(car.linear_acceleration.z, kG, 0.05);
  EXPECT_NEAR(car.linear_acceleration.x, 0.0, 0.05);
  EXPECT_NEAR(car.linear_acceleration.y, 0.0, 0.05);
  EXPECT_NEAR(car.orientation.w, 1.0, 1e-6);
  EXPECT_EQ(car.header.frame_id, "car_body");
  EXPECT_NEAR(car.header.stamp.toSec(), f.state.vehicle.time_s, 1e-9);
  // Covariances unknown (all zero), not "not provided" (-1 in element 0).
  EXPECT_EQ(car.orientation_covariance[0], 0.0);
  EXPECT_EQ(car.angular_velocity_covariance[0], 0.0);
  EXPECT_EQ(car.linear_acceleration_covariance[0], 0.0);
}

TEST(StandardMessages, VerticalAccelerationAddsToGravity) {
  Fixture f;
  f.rest();
  f.state.vehicle.a(dof::index(dof::kCarBody, dof::kVertical)) = 2.0;
  f.state.vehicle.a(dof::index(dof::kFrame2, dof::kLateral)) = -0.7;
  EXPECT_NEAR(f.read(siteIndex(f, "car_body")).linear_acceleration.z, kG + 2.0, 1e-12);
  const sensor_msgs::Imu bogie = f.read(siteIndex(f, "bogie_2"));
  EXPECT_NEAR(bogie.linear_acceleration.y, -0.7, 1e-12);
  EXPECT_NEAR(bogie.linear_acceleration.z, kG, 1e-12);
}

TEST(StandardMessages, AxleboxesFeelTheWheelsetRollAtTheirLeverArm) {
  Fixture f;
  f.rest();
  const int w = 1;
  f.state.vehicle.a(dof::index(dof::wheelsetBody(w), dof::kRoll)) = 3.0;    // rad/s^2
  f.state.vehicle.a(dof::index(dof::wheelsetBody(w), dof::kPitch)) = 50.0;  // spin: not felt
  f.state.vehicle.v(dof::index(dof::wheelsetBody(w), dof::kRoll)) = 0.2;    // rad/s
  f.state.vehicle.v(dof::index(dof::wheelsetBody(w), dof::kPitch)) = 9.0;
  const sensor_msgs::Imu left = f.read(siteIndex(f, "axlebox_2L"));
  const sensor_msgs::Imu right = f.read(siteIndex(f, "axlebox_2R"));
  EXPECT_NEAR(left.linear_acceleration.z, kG + 3.0 * 1.0, 1e-12);
  EXPECT_NEAR(right.linear_acceleration.z, kG - 3.0 * 1.0, 1e-12);
  EXPECT_NEAR(left.linear_acceleration.x, 0.0, 1e-12);
  EXPECT_NEAR(left.angular_velocity.x, 0.2, 1e-12);
  EXPECT_NEAR(left.angular_velocity.y, 0.0, 1e-12);
  EXPECT_EQ(left.header.frame_id, "wheelset_2");
  // The other wheelsets' axleboxes are at rest.
  EXPECT_NEAR(f.read(siteIndex(f, "axlebox_1L")).linear_acceleration.z, kG, 1e-12);
}

TEST(StandardMessages, GravityTiltsIntoARolledAndPitchedBody) {
  Fixture f;
  f.rest();
  const double roll = 0.02, pitch = -0.01, yaw = 0.03;
  f.state.vehicle.x(dof::index(dof::kCarBody, dof::kRoll)) = roll;
  const sensor_msgs::Imu rolled = f.read(siteIndex(f, "car_body"));
  EXPECT_NEAR(rolled.linear_acceleration.y, kG * std::sin(roll), 1e-12);
  EXPECT_NEAR(rolled.linear_acceleration.z, kG * std::cos(roll), 1e-12);
  EXPECT_NEAR(rolled.orientation.x, std::sin(0.5 * roll), 1e-12);
  EXPECT_NEAR(rolled.orientation.w, std::cos(0.5 * roll), 1e-12);

  f.state.vehicle.x(dof::index(dof::kCarBody, dof::kRoll)) = 0.0;
  f.state.vehicle.x(dof::index(dof::kCarBody, dof::kPitch)) = pitch;
  f.state.vehicle.x(dof::index(dof::kCarBody, dof::kYaw)) = yaw;
  const sensor_msgs::Imu pitched = f.read(siteIndex(f, "car_body"));
  // Pitch about +y turns x toward -z: the body's x axis sees -g sin(pitch); yaw changes nothing.
  EXPECT_NEAR(pitched.linear_acceleration.x, -kG * std::sin(pitch), 1e-12);
  EXPECT_NEAR(pitched.linear_acceleration.y, 0.0, 1e-12);
  EXPECT_NEAR(pitched.linear_acceleration.z, kG * std::cos(pitch), 1e-12);
}

TEST(StandardMessages, WrenchIsTheContactForceInItsContactFrame) {
  Fixture f;
  for (int i = 0; i < kWheels; ++i) {
    f.state.contacts[i].force_on_wheel_n = Eigen::Vector3d(100.0 + i, -2000.0 - i, 50000.0 + i);
    f.state.contacts[i].moment_on_wheel_nm = Eigen::Vector3d(1.0, 2.0, -30.0 - i);
  }
  const char* frames[] = {"contact_1L", "contact_1R", "contact_2L", "contact_2R",
                          "contact_3L", "contact_3R", "contact_4L", "contact_4R"};
  geometry_msgs::WrenchStamped message;
  for (int i = 0; i < kWheels; ++i) {
    ros_conversions::toWrench(f.state, i, message);  // one message reused for every wheel
    EXPECT_EQ(message.header.frame_id, frames[i]);
    EXPECT_EQ(message.wrench.force.x, 100.0 + i);
    EXPECT_EQ(message.wrench.force.y, -2000.0 - i);
    EXPECT_EQ(message.wrench.force.z, 50000.0 + i);
    EXPECT_EQ(message.wrench.torque.z, -30.0 - i);
    EXPECT_EQ(message.wrench.torque.x, 1.0);
  }
}

TEST(StandardMessages, RefillingTheMessagesDoesNotAllocate) {
  Fixture f;
  std::array<geometry_msgs::WrenchStamped, kWheels> wrenches;
  std::array<sensor_msgs::Imu, ros_conversions::kImuSites> imus;
  for (int i = 0; i < kWheels; ++i) ros_conversions::toWrench(f.state, i, wrenches[i]);
  for (int k = 0; k < ros_conversions::kImuSites; ++k)
    toImu(f.simulation, f.state, f.sites[k], imus[k]);
  allocations = 0;
  counting = true;
  for (int n = 0; n < 100; ++n) {
    f.simulation.step(f.state);
    for (int i = 0; i < kWheels; ++i) ros_conversions::toWrench(f.state, i, wrenches[i]);
    for (int k = 0; k < ros_conversions::kImuSites; ++k) {
      toImu(f.simulation, f.state, f.sites[k], imus[k]);
    }
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  // Guards against a hook that counts nothing: a string beyond the short-string buffer
  // (15 characters) allocates.
  allocations = 0;
  counting = true;
  {
    sensor_msgs::Imu fresh;
    fresh.header.frame_id = "a frame name longer than fifteen characters";
  }
  counting = false;
  EXPECT_GE(allocations.load(), 1);
}

unsigned char level(const NodeStatus& status) {
  diagnostic_updater::DiagnosticStatusWrapper out;
  diagnose(status, out);
  return out.level;
}

TEST(StandardMessages, DiagnosticsLevels) {
  using diagnostic_msgs::DiagnosticStatus;
  NodeStatus s;
  s.requested_factor = 0.2;
  s.achieved_factor = 0.199;
  EXPECT_EQ(level(s), DiagnosticStatus::OK);
  s.achieved_factor = 0.15;
  EXPECT_EQ(level(s), DiagnosticStatus::WARN);
  s.paused = true;  // a paused node is not slow
  EXPECT_EQ(level(s), DiagnosticStatus::OK);
  s.paused = false;
  s.requested_factor = 0.0;  // as fast as possible: any speed is enough
  EXPECT_EQ(level(s), DiagnosticStatus::OK);
  s.failure = "diverged";
  EXPECT_EQ(level(s), DiagnosticStatus::ERROR);
  diagnostic_updater::DiagnosticStatusWrapper out;
  s.failure.clear();
  s.live_skipped = 7;
  diagnose(s, out);
  bool found = false;
  for (const auto& kv : out.values) {
    if (kv.key == "live samples skipped") found = kv.value == "7";
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace vtd

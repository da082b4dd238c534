// The simulator's standard-message topics: a geometry_msgs/WrenchStamped per wheel
// (wheels/<id>/wrench) and a sensor_msgs/Imu per site (imu/<site>), relative to the node's
// namespace. Nineteen topics share one publisher thread, after RealtimePublisher: the physics
// loop try-locks the preallocated messages, fills them in place and hands them over; a group
// due while the thread is still sending the previous one is skipped, never waited for.
#pragma once

#include <ros/ros.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "vehicle_track_dynamics/ros/standard_conversions.hpp"

namespace vtd {

class StandardTopics {
 public:
  /// Advertises the topics and fills every message once from `prototype`, so that the loop
  /// only overwrites them.
  StandardTopics(ros::NodeHandle& node, const Simulation& simulation,
                 const SimulationState& prototype, std::uint32_t queue_size);
  ~StandardTopics() { stop(); }
  StandardTopics(const StandardTopics&) = delete;
  StandardTopics& operator=(const StandardTopics&) = delete;

  /// Real-time side: fill and hand over the eight wrenches, or the IMU readings. False (and
  /// counted in skipped()) when the publisher thread still holds them.
  bool publishWrenches(const SimulationState& state);
  bool publishImus(const SimulationState& state);

  /// Samples skipped so far (a group of topics counts once).
  long skipped() const { return skipped_.load(std::memory_order_relaxed); }

  /// Publishes what is pending and joins the thread; idempotent.
  void stop();

 private:
  enum Group { kWrenches = 1, kImus = 2 };
  bool trylock(Group group);
  void unlockAndPublish(Group group);
  void publishLoop();

  const Simulation& simulation_;
  std::array<ros::Publisher, kWheels> wrench_publishers_;
  std::array<geometry_msgs::WrenchStamped, kWheels> wrenches_;
  std::array<ros_conversions::ImuSite, ros_conversions::kImuSites> sites_;
  std::array<ros::Publisher, ros_conversions::kImuSites> imu_publishers_;
  std::array<sensor_msgs::Imu, ros_conversions::kImuSites> imus_;
  std::mutex mutex_;
  std::condition_variable wake_;
  int pending_ = 0;  // Group bits
  bool stopping_ = false;
  std::atomic<long> skipped_{0};
  std::thread thread_;  // last: starts after the members it uses exist
};

}  // namespace vtd

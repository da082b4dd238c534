#include "vehicle_track_dynamics/ros/standard_topics.hpp"

namespace vtd {

StandardTopics::StandardTopics(ros::NodeHandle& node, const Simulation& simulation,
                               const SimulationState& prototype, std::uint32_t queue_size)
    : simulation_(simulation), sites_(ros_conversions::imuSites(simulation)) {
  for (int i = 0; i < kWheels; ++i) {
    wrench_publishers_[i] = node.advertise<geometry_msgs::WrenchStamped>(
        "wheels/" + ros_conversions::wheelId(i) + "/wrench", queue_size);
    ros_conversions::toWrench(prototype, i, wrenches_[i]);
  }
  for (std::size_t k = 0; k < sites_.size(); ++k) {
    imu_publishers_[k] = node.advertise<sensor_msgs::Imu>("imu/" + sites_[k].name, queue_size);
    ros_conversions::toImu(simulation, prototype, sites_[k], imus_[k]);
  }
  thread_ = std::thread(&StandardTopics::publishLoop, this);
}

bool StandardTopics::trylock(Group group) {
  if (mutex_.try_lock()) {
    if ((pending_ & group) == 0) return true;
    mutex_.unlock();
  }
  skipped_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void StandardTopics::unlockAndPublish(Group group) {
  pending_ |= group;
  mutex_.unlock();
  wake_.notify_one();
}

bool StandardTopics::publishWrenches(const SimulationState& state) {
  if (!trylock(kWrenches)) return false;
  for (int i = 0; i < kWheels; ++i) ros_conversions::toWrench(state, i, wrenches_[i]);
  unlockAndPublish(kWrenches);
  return true;
}

bool StandardTopics::publishImus(const SimulationState& state) {
  if (!trylock(kImus)) return false;
  for (std::size_t k = 0; k < sites_.size(); ++k) {
    ros_conversions::toImu(simulation_, state, sites_[k], imus_[k]);
  }
  unlockAndPublish(kImus);
  return true;
}

void StandardTopics::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void StandardTopics::publishLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return pending_ != 0 || stopping_; });
    // Published under the lock, as in RealtimePublisher: a skipped sample costs less than a
    // copy (allocation) of every message.
    if (pending_ & kWrenches) {
      for (int i = 0; i < kWheels; ++i) wrench_publishers_[i].publish(wrenches_[i]);
    }
    if (pending_ & kImus) {
      for (std::size_t k = 0; k < sites_.size(); ++k) imu_publishers_[k].publish(imus_[k]);
    }
    pending_ = 0;
    if (stopping_) return;
  }
}

}  // namespace vtd

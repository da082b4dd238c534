#include "vehicle_track_dynamics/ros/live_parameters.hpp"

#include <utility>

namespace vtd {

LiveParameters::LiveParameters(const ros::NodeHandle& private_node, const RunControls& initial,
                               double real_time_factor, SpeedCheck check_speed)
    : check_speed_(std::move(check_speed)),
      pending_(initial),
      real_time_factor_(real_time_factor),
      server_(server_mutex_, private_node) {
  // The run starts from the scenario's values, not from values an earlier run left on the
  // parameter server: they are set before the callback sees its first configuration.
  vehicle_track_dynamics::SimulatorConfig config;
  server_.getConfigDefault(config);
  config.mu = initial.friction_coefficient;
  config.speed_mps = initial.target_speed_mps;
  config.speed_ramp_mps2 = initial.speed_ramp_mps2;
  config.real_time_factor = real_time_factor;
  server_.updateConfig(config);
  server_.setCallback([this](vehicle_track_dynamics::SimulatorConfig& changed, uint32_t level) {
    reconfigure(changed, level);
  });
}

void LiveParameters::reconfigure(vehicle_track_dynamics::SimulatorConfig& config, uint32_t) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (config.speed_mps != pending_.target_speed_mps) {
    const std::string refused = check_speed_(config.speed_mps);
    if (!refused.empty()) {
      ROS_WARN("speed_mps %g m/s refused: %s; keeping %g m/s", config.speed_mps, refused.c_str(),
               pending_.target_speed_mps);
      config.speed_mps = pending_.target_speed_mps;  // the server reports the value kept
    }
  }
  const bool changed = config.mu != pending_.friction_coefficient ||
                       config.speed_mps != pending_.target_speed_mps ||
                       config.speed_ramp_mps2 != pending_.speed_ramp_mps2;
  if (changed) {
    ROS_INFO("live parameters: mu %g, speed %g m/s (ramp %g m/s^2)", config.mu, config.speed_mps,
             config.speed_ramp_mps2);
    pending_.friction_coefficient = config.mu;
    pending_.target_speed_mps = config.speed_mps;
    pending_.speed_ramp_mps2 = config.speed_ramp_mps2;
    controls_changed_.store(true, std::memory_order_release);
  }
  if (config.real_time_factor != real_time_factor_.load(std::memory_order_relaxed)) {
    ROS_INFO("live parameters: real-time factor %g", config.real_time_factor);
    real_time_factor_.store(config.real_time_factor, std::memory_order_relaxed);
    real_time_factor_changed_.store(true, std::memory_order_release);
  }
}

bool LiveParameters::takeControls(RunControls& controls) {
  if (!controls_changed_.load(std::memory_order_acquire)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  controls = pending_;
  controls_changed_.store(false, std::memory_order_relaxed);
  return true;
}

RunControls LiveParameters::controls() {
  std::lock_guard<std::mutex> lock(mutex_);
  controls_changed_.store(false, std::memory_order_relaxed);
  return pending_;
}

double LiveParameters::realTimeFactor(bool& changed) {
  changed = real_time_factor_changed_.exchange(false, std::memory_order_acq_rel);
  return real_time_factor_.load(std::memory_order_relaxed);
}

}  // namespace vtd

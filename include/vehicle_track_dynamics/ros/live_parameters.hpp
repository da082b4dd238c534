// The simulator node's live parameters through dynamic_reconfigure (cfg/Simulator.cfg): the
// friction coefficient, the running speed and its ramp, and the real-time factor. The server's
// callback runs on the node's spinner thread; the physics loop takes the changes between steps
// without waiting for it.
#pragma once

#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <string>

#include "vehicle_track_dynamics/SimulatorConfig.h"
#include "vehicle_track_dynamics/core/coupling/simulation.hpp"

namespace vtd {

class LiveParameters {
 public:
  /// Why a running speed (m/s) cannot be run from now on; empty when it can.
  using SpeedCheck = std::function<std::string(double speed_mps)>;

  /// Serves the parameters under `private_node` (e.g. /vehicle_track/simulator), starting from
  /// the run's controls and real-time factor.
  LiveParameters(const ros::NodeHandle& private_node, const RunControls& initial,
                 double real_time_factor, SpeedCheck check_speed);

  /// The controls as last set (for a restart, which keeps them).
  RunControls controls();
  /// Copies a pending change into `controls`; true when there was one.
  bool takeControls(RunControls& controls);
  /// The requested real-time factor; `changed` is set when it changed since the last call.
  double realTimeFactor(bool& changed);
  /// The requested real-time factor, for readers other than the pacing.
  double requestedRealTimeFactor() const {
    return real_time_factor_.load(std::memory_order_relaxed);
  }

 private:
  void reconfigure(vehicle_track_dynamics::SimulatorConfig& config, uint32_t level);

  SpeedCheck check_speed_;
  std::mutex mutex_;  // guards pending_
  RunControls pending_;
  std::atomic<bool> controls_changed_{false};
  std::atomic<double> real_time_factor_;
  std::atomic<bool> real_time_factor_changed_{false};
  boost::recursive_mutex server_mutex_;
  dynamic_reconfigure::Server<vehicle_track_dynamics::SimulatorConfig> server_;
};

}  // namespace vtd

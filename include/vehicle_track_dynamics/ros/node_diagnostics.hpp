// The simulator's status on /diagnostics (diagnostic_msgs/DiagnosticArray) through
// diagnostic_updater: one status "<node>: simulation" with the real-time factor requested and
// achieved, the lag behind the wall clock, the coupling's evaluations and residual, the bag
// queue and the live samples skipped. OK while the node keeps up, WARN when it cannot reach the
// requested real-time factor, ERROR once the run has failed (kept until the node exits).
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <mutex>
#include <string>

namespace vtd {

/// One sample of the node's health, gathered by the node from its own counters.
struct NodeStatus {
  double requested_factor = 1.0;  ///< ~real_time_factor (0: as fast as possible)
  double achieved_factor = 0.0;   ///< simulated s per wall s over the last interval; 0 unmeasured
  double lag_s = 0.0;             ///< wall time behind the paced schedule, s
  double simulated_time_s = 0.0;
  double duration_s = 0.0;
  double steps_per_second = 0.0;  ///< wall-clock rate of time steps, 1/s
  int evaluations = 0;            ///< force evaluations in the last step
  double residual = 0.0;          ///< coupling residual of the last step (0 for direct)
  double tolerance = 0.0;         ///< the coupling iteration's tolerance
  bool paused = false;
  bool recording = false;
  long bag_queued = 0;  ///< samples between the physics loop and the bag writer
  long bag_capacity = 0;
  long bag_waits = 0;     ///< times the physics loop waited for the bag writer
  long live_skipped = 0;  ///< live samples dropped because a publisher was still busy
  std::string failure;    ///< why the run stopped with an error; empty while it runs
};

/// Below this share of the requested real-time factor the status is WARN.
constexpr double kKeepUpRatio = 0.95;
constexpr double kConnectWaitS = 3.0;
constexpr double kFailureWaitS = 0.5;

/// Fills `out`'s level, message and values from `status`.
void diagnose(const NodeStatus& status, diagnostic_updater::DiagnosticStatusWrapper& out);

class NodeDiagnostics {
 public:
  /// Publishes on /diagnostics of `node`'s master; `hardware_id` names the simulated vehicle.
  NodeDiagnostics(ros::NodeHandle node, const std::string& hardware_id);
  NodeDiagnostics(const NodeDiagnostics&) = delete;
  NodeDiagnostics& operator=(const NodeDiagnostics&) = delete;

  /// Publishes `status` now (any thread). Once a status with a failure has been published,
  /// later ones keep its ERROR. The first failure waits up to kConnectWaitS for the
  /// subscribers the master knows of to connect, then kFailureWaitS for roscpp to send it,
  /// since the node exits next.
  void publish(const NodeStatus& status);

 private:
  void fill(diagnostic_updater::DiagnosticStatusWrapper& out);

  std::mutex mutex_;  // serialises publish(): the monitor and a failing physics loop
  NodeStatus status_;
  diagnostic_updater::Updater updater_;
  ros::Publisher subscribers_;  // the Updater's topic, to count its subscribers
};

}  // namespace vtd

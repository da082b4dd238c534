#include "vehicle_track_dynamics/ros/node_diagnostics.hpp"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_msgs/DiagnosticStatus.h>

namespace vtd {
namespace {

/// Subscribers of `topic` registered with the master (connected or not); 0 if it cannot tell.
int registeredSubscribers(const std::string& topic) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", request, response, payload, false)) return 0;
  if (payload.getType() != XmlRpc::XmlRpcValue::TypeArray || payload.size() < 2) return 0;
  XmlRpc::XmlRpcValue& subscribed = payload[1];  // [[topic, [node, ...]], ...]
  for (int i = 0; i < subscribed.size(); ++i) {
    if (static_cast<std::string>(subscribed[i][0]) == topic) return subscribed[i][1].size();
  }
  return 0;
}

}  // namespace

void diagnose(const NodeStatus& s, diagnostic_updater::DiagnosticStatusWrapper& out) {
  using diagnostic_msgs::DiagnosticStatus;
  const bool converged = s.residual <= s.tolerance;
  if (!s.failure.empty()) {
    out.summary(DiagnosticStatus::ERROR, s.failure);
  } else if (s.paused) {
    out.summary(DiagnosticStatus::OK, "paused");
  } else if (s.requested_factor > 0.0 && s.achieved_factor > 0.0 &&
             s.achieved_factor < kKeepUpRatio * s.requested_factor) {
    out.summaryf(DiagnosticStatus::WARN,
                 "cannot keep up with real-time factor %g: achieved %.3f, %.3f s behind",
                 s.requested_factor, s.achieved_factor, s.lag_s);
  } else if (s.achieved_factor <= 0.0) {
    out.summary(DiagnosticStatus::OK, "starting: real-time factor not measured yet");
  } else {
    out.summaryf(DiagnosticStatus::OK, "running at real-time factor %.3f", s.achieved_factor);
  }
  out.add("requested real-time factor (0: as fast as possible)", s.requested_factor);
  out.add("achieved real-time factor", s.achieved_factor);
  out.add("lag behind the wall clock (s)", s.lag_s);
  out.add("simulated time (s)", s.simulated_time_s);
  out.add("scenario duration (s)", s.duration_s);
  out.add("steps per wall second (1/s)", s.steps_per_second);
  out.add("force evaluations in the last step", s.evaluations);
  out.add("coupling residual", s.residual);
  out.add("coupling tolerance", s.tolerance);
  out.add("coupling converged", converged ? "true" : "false");
  out.add("recording", s.recording ? "true" : "false");
  out.add("bag queue fill (samples)", s.bag_queued);
  out.add("bag queue capacity (samples)", s.bag_capacity);
  out.add("physics waits for the bag writer", s.bag_waits);
  out.add("live samples skipped", s.live_skipped);
}

NodeDiagnostics::NodeDiagnostics(ros::NodeHandle node, const std::string& hardware_id)
    : updater_(node),
      subscribers_(node.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1)) {
  updater_.setHardwareID(hardware_id);
  updater_.add("simulation", this, &NodeDiagnostics::fill);
}

void NodeDiagnostics::publish(const NodeStatus& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string failure = status_.failure;
  status_ = status;
  if (status_.failure.empty()) status_.failure = failure;
  const bool first_failure = failure.empty() && !status_.failure.empty();
  if (first_failure) {
    // A subscriber learns of the topic from the master and then connects: a node failing in
    // its first steps would otherwise publish before its listeners are connected.
    const int registered = registeredSubscribers("/diagnostics");
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kConnectWaitS);
    while (static_cast<int>(subscribers_.getNumSubscribers()) < registered &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.01).sleep();
    }
  }
  updater_.force_update();
  // roscpp sends from its own threads: leave them time before the node exits.
  if (first_failure) ros::WallDuration(kFailureWaitS).sleep();
}

void NodeDiagnostics::fill(diagnostic_updater::DiagnosticStatusWrapper& out) {
  diagnose(status_, out);
}

}  // namespace vtd

// The `simulator` node: advances the coupled simulation of a scenario in real, accelerated or
// as-fast-as-possible time, publishes the package's messages and /clock stamped with
// simulation time, records a bag losslessly, and serves pause, resume and reset.
//
// Threads: the physics loop runs in run() (the main thread); each package topic has a publisher
// thread (RealtimePublisher), the standard wrench and IMU topics share one (StandardTopics), the
// bag has a writer thread (RecordingQueue), and one spinner thread serves the services and the
// wall-clock monitor, which also publishes /diagnostics (NodeDiagnostics). The physics loop neither
// allocates nor blocks, except to pace itself and when the bag writer's queue is full.
#pragma once

#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/Trigger.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/coupling/simulation.hpp"
#include "vehicle_track_dynamics/ros/live_parameters.hpp"
#include "vehicle_track_dynamics/ros/message_conversions.hpp"
#include "vehicle_track_dynamics/ros/node_diagnostics.hpp"
#include "vehicle_track_dynamics/ros/realtime_publisher.hpp"
#include "vehicle_track_dynamics/ros/recording_queue.hpp"
#include "vehicle_track_dynamics/ros/standard_topics.hpp"

namespace vtd {

/// The node's own private parameters (docs/ROS.md lists them with units). Every other private
/// parameter is a scenario override: `~solver/method` sets the scenario key `solver.method`.
struct SimulatorOptions {
  std::string scenario;
  std::vector<std::string> overrides;  ///< "key=value", in the loader's dotted keys
  double real_time_factor = 1.0;       ///< 1 real time, k > 1 faster, 0 as fast as possible
  bool loop = false;
  bool record = false;
  std::string bag;
  double bag_rate_hz = 2000.0;  ///< samples per simulated second
  bool bag_lz4 = false;
  int bag_queue_size = 1024;         ///< samples buffered between the physics loop and the writer
  double wheelsets_rate_hz = 100.0;  ///< publish rates, per simulated second
  double contacts_rate_hz = 100.0;
  double vehicle_rate_hz = 100.0;
  double solver_rate_hz = 10.0;
  double clock_rate_hz = 1000.0;
  double wrench_rate_hz = 100.0;  ///< wheels/<id>/wrench; contacts_rate_hz unless set
  double imu_rate_hz = 100.0;     ///< imu/<site>; vehicle_rate_hz unless set
};

/// Names of the node's own private parameters (without '~').
const std::vector<std::string>& simulatorParameterNames();

/// Reads the private parameters. Throws ConfigError listing every bad one by its name.
/// `default_scenario` is used when ~scenario is not set.
SimulatorOptions readSimulatorOptions(const ros::NodeHandle& private_node,
                                      const std::string& default_scenario);

class SimulatorNode {
 public:
  /// Loads the scenario and builds the models (ConfigError, ModelError), opens the bag
  /// (vtd::Error), advertises the topics and services. `stop_requested` is set by the signal
  /// handlers.
  SimulatorNode(ros::NodeHandle node, const SimulatorOptions& options,
                const std::atomic<bool>& stop_requested);
  ~SimulatorNode();
  SimulatorNode(const SimulatorNode&) = delete;
  SimulatorNode& operator=(const SimulatorNode&) = delete;

  /// Runs until the scenario ends (without ~loop), a stop is requested or ROS shuts down.
  /// Returns kExitOk or kExitInterrupted; throws DivergenceError,
  /// ConvergenceError or vtd::Error (bag) after closing the outputs.
  int run();

 private:
  void restart(const char* why);
  void publishDue(long step);
  void record();
  void pace();
  void measure();
  void waitWhilePaused();
  void closeOutputs();
  void closeRecording();
  bool pauseService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response);
  bool resumeService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response);
  bool resetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response);
  void monitor(const ros::WallTimerEvent&);
  /// Why the run cannot go on at `speed_mps` (empty when it can): Zhai's step limit at that
  /// speed, and the irregularity built for the scenario's length.
  std::string speedRefusal(double speed_mps) const;
  NodeStatus status() const;
  void reportFailure();

  using Clock = std::chrono::steady_clock;

  ros::NodeHandle node_;
  SimulatorOptions options_;
  const std::atomic<bool>& stop_requested_;
  Scenario scenario_;
  std::unique_ptr<const ScenarioModels> models_;
  std::unique_ptr<Simulation> simulation_;
  SimulationState state_;
  long steps_ = 0;

  long wheelsets_every_ = 1, contacts_every_ = 1, vehicle_every_ = 1, solver_every_ = 1;
  long clock_every_ = 1, bag_every_ = 1, pace_every_ = 1, measure_every_ = 1;
  long wrench_every_ = 1, imu_every_ = 1;

  std::unique_ptr<RealtimePublisher<rosgraph_msgs::Clock>> clock_;
  std::unique_ptr<RealtimePublisher<vehicle_track_dynamics::WheelsetStates>> wheelsets_;
  std::unique_ptr<RealtimePublisher<vehicle_track_dynamics::WheelRailContacts>> contacts_;
  std::unique_ptr<RealtimePublisher<vehicle_track_dynamics::VehicleState>> vehicle_;
  std::unique_ptr<RealtimePublisher<vehicle_track_dynamics::SolverStatus>> solver_;
  std::unique_ptr<RecordingQueue> recording_;
  std::unique_ptr<LiveParameters> live_;
  std::unique_ptr<StandardTopics> standard_topics_;
  std::unique_ptr<NodeDiagnostics> diagnostics_;
  /// Latched: the scenario is loaded once, and a reset restarts the same one.
  ros::Publisher scenario_publisher_;

  ros::ServiceServer pause_server_, resume_server_, reset_server_;
  ros::WallTimer monitor_timer_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;

  // Requests from the service thread, read by the physics loop.
  std::atomic<bool> paused_{false};
  std::atomic<bool> reset_requested_{false};
  std::mutex pause_mutex_;
  std::condition_variable pause_changed_;

  // Pacing: simulation time `pace_base_time_s_` was due at wall time `pace_base_wall_`.
  Clock::time_point pace_base_wall_;
  double pace_base_time_s_ = 0.0;
  // Achieved factor over the last measurement interval, for SolverStatus and the monitor.
  Clock::time_point measure_wall_;
  double measure_time_s_ = 0.0;
  long measure_step_ = 0;
  std::atomic<double> achieved_factor_{0.0};
  std::atomic<double> steps_per_second_{0.0};
  std::atomic<double> simulated_time_s_{0.0};
  std::atomic<double> distance_m_{0.0};  // run by the car body, for the live speed's check
  Clock::time_point last_slow_warning_, last_progress_;
  // For /diagnostics, written by the physics loop (pace(), record()), read by the monitor.
  double resynced_lag_s_ = 0.0;  // lag given up when pace() re-based its schedule
  std::atomic<double> lag_s_{0.0};
  std::atomic<int> evaluations_{0};
  std::atomic<double> residual_{0.0};
  std::atomic<long> bag_queued_{0}, bag_waits_{0};
  bool slow_warned_ = false;
};

/// The node's whole life after ros::init: reads the parameters, runs, catches once, logs
/// ROS_FATAL and returns its ExitCode (core/common/exit_code.hpp).
int runSimulatorNode(const std::atomic<bool>& stop_requested);

}  // namespace vtd

#include "vehicle_track_dynamics/ros/simulator_node.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <thread>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/common/exit_code.hpp"
#include "vehicle_track_dynamics/core/coupling/coupling_iteration.hpp"
#include "vehicle_track_dynamics/core/coupling/scenario_description.hpp"
#include "vehicle_track_dynamics/core/coupling/step_limit.hpp"

#ifndef VTD_DEFAULT_SCENARIO
#define VTD_DEFAULT_SCENARIO "config/scenarios/periodic_alignment.yaml"
#endif

namespace vtd {
namespace {

namespace msg = vehicle_track_dynamics;

constexpr std::uint32_t kTopicQueueSize = 100;
/// Behind the wall-clock schedule by more than this, the node stops trying to catch up (which
/// would run in bursts) and paces from where it is.
constexpr std::chrono::milliseconds kMaxLag{200};
/// The achieved factor is averaged over at least this wall time.
constexpr double kMeasureIntervalS = 0.5;
constexpr double kSlowWarningIntervalS = 10.0;
constexpr double kProgressIntervalS = 10.0;

/// A scalar parameter as the text a scenario file would hold; empty for lists and maps.
std::string scalarText(XmlRpc::XmlRpcValue& value) {
  char buffer[64];
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(value) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(value));
    case XmlRpc::XmlRpcValue::TypeDouble:
      std::snprintf(buffer, sizeof buffer, "%.15g", static_cast<double>(value));
      return buffer;
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(value);
    default:
      return "";
  }
}

/// The value as the user wrote it, for messages.
std::string describe(const XmlRpc::XmlRpcValue& value) {
  XmlRpc::XmlRpcValue copy = value;  // the accessors are not const
  const std::string text = scalarText(copy);
  if (copy.getType() == XmlRpc::XmlRpcValue::TypeString) return "'" + text + "'";
  return text.empty() ? copy.toXml() : text;
}

class ParameterReader {
 public:
  explicit ParameterReader(const ros::NodeHandle& node) : node_(node) {}

  void number(const char* name, double& value, double min, bool min_inclusive) {
    XmlRpc::XmlRpcValue raw;
    if (!node_.getParam(name, raw)) return;
    if (raw.getType() == XmlRpc::XmlRpcValue::TypeInt) {
      value = static_cast<int>(raw);
    } else if (raw.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
      value = static_cast<double>(raw);
    } else {
      problem(name, describe(raw), "expected a number");
      return;
    }
    if (!std::isfinite(value) || value < min || (!min_inclusive && value == min)) {
      char range[64];
      std::snprintf(range, sizeof range, "must be %s %g", min_inclusive ? ">=" : ">", min);
      problem(name, describe(raw), range);
    }
  }
  void integer(const char* name, int& value, int min) {
    XmlRpc::XmlRpcValue raw;
    if (!node_.getParam(name, raw)) return;
    if (raw.getType() != XmlRpc::XmlRpcValue::TypeInt) {
      problem(name, describe(raw), "expected an integer");
      return;
    }
    value = static_cast<int>(raw);
    if (value < min) problem(name, describe(raw), "must be >= " + std::to_string(min));
  }
  void boolean(const char* name, bool& value) {
    XmlRpc::XmlRpcValue raw;
    if (!node_.getParam(name, raw)) return;
    if (raw.getType() != XmlRpc::XmlRpcValue::TypeBoolean) {
      problem(name, describe(raw), "expected true or false");
      return;
    }
    value = static_cast<bool>(raw);
  }
  void text(const char* name, std::string& value) {
    XmlRpc::XmlRpcValue raw;
    if (!node_.getParam(name, raw)) return;
    if (raw.getType() != XmlRpc::XmlRpcValue::TypeString) {
      problem(name, describe(raw), "expected a string");
      return;
    }
    value = static_cast<std::string>(raw);
  }
  void problem(const std::string& name, const std::string& value, const std::string& why) {
    errors_.add("parameter '~" + name + "' (value " + value + "): " + why);
  }
  ErrorCollector& errors() { return errors_; }

 private:
  const ros::NodeHandle& node_;
  ErrorCollector errors_;
};

double seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

const std::vector<std::string>& simulatorParameterNames() {
  static const std::vector<std::string> names = {
      "scenario", "real_time_factor", "loop", "record", "bag", "bag_rate_hz", "bag_lz4",
      "bag_queue_size", "wheelsets_rate_hz", "contacts_rate_hz", "vehicle_rate_hz",
      "solver_rate_hz", "clock_rate_hz",
      // live parameters (cfg/Simulator.cfg)
      "mu", "speed_mps", "speed_ramp_mps2", "wrench_rate_hz", "imu_rate_hz"};
  return names;
}

SimulatorOptions readSimulatorOptions(const ros::NodeHandle& private_node,
                                      const std::string& default_scenario) {
  SimulatorOptions options;
  options.scenario = default_scenario;
  ParameterReader read(private_node);
  read.text("scenario", options.scenario);
  read.number("real_time_factor", options.real_time_factor, 0.0, true);
  read.boolean("loop", options.loop);
  read.boolean("record", options.record);
  read.text("bag", options.bag);
  read.number("bag_rate_hz", options.bag_rate_hz, 0.0, false);
  read.boolean("bag_lz4", options.bag_lz4);
  read.integer("bag_queue_size", options.bag_queue_size, 2);
  read.number("wheelsets_rate_hz", options.wheelsets_rate_hz, 0.0, false);
  read.number("contacts_rate_hz", options.contacts_rate_hz, 0.0, false);
  read.number("vehicle_rate_hz", options.vehicle_rate_hz, 0.0, false);
  read.number("solver_rate_hz", options.solver_rate_hz, 0.0, false);
  read.number("clock_rate_hz", options.clock_rate_hz, 0.0, false);
  // The standard topics follow the package topics they mirror unless set.
  options.wrench_rate_hz = options.contacts_rate_hz;
  options.imu_rate_hz = options.vehicle_rate_hz;
  read.number("wrench_rate_hz", options.wrench_rate_hz, 0.0, false);
  read.number("imu_rate_hz", options.imu_rate_hz, 0.0, false);
  if (options.record && options.bag.empty()) {
    read.problem("bag", "''", "a bag path is required when ~record is true");
  }

  // Every other private parameter overrides the scenario key of the same path.
  std::vector<std::string> all_names;
  ros::param::getParamNames(all_names);
  std::sort(all_names.begin(), all_names.end());
  const std::string prefix = private_node.getNamespace() + "/";
  const auto& own = simulatorParameterNames();
  for (const std::string& full : all_names) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string name = full.substr(prefix.size());
    if (std::find(own.begin(), own.end(), name) != own.end()) continue;
    XmlRpc::XmlRpcValue raw;
    if (!ros::param::get(full, raw)) continue;
    const std::string value = scalarText(raw);
    std::string key = name;
    std::replace(key.begin(), key.end(), '/', '.');
    if (value.empty() && raw.getType() != XmlRpc::XmlRpcValue::TypeString) {
      read.problem(name, describe(raw), "scenario key '" + key + "' needs a single value");
      continue;
    }
    options.overrides.push_back(key + "=" + value);
  }
  read.errors().throwIfAny();
  return options;
}

SimulatorNode::SimulatorNode(ros::NodeHandle node, const SimulatorOptions& options,
                             const std::atomic<bool>& stop_requested)
    : node_(node), options_(options), stop_requested_(stop_requested) {
  for (const std::string& assignment : options_.overrides) {
    ROS_INFO("scenario override %s", assignment.c_str());
  }
  LoadedScenario loaded = loadScenarioAndModels(options_.scenario, options_.overrides);
  scenario_ = std::move(loaded.scenario);
  models_ = std::move(loaded.models);
  simulation_ = std::make_unique<Simulation>(*models_, scenario_);
  state_ = simulation_->initialState();
  steps_ = scenario_.steps();

  ErrorCollector errors;
  auto every = [&](double rate_hz, const char* name) {
    const double exact = 1.0 / (rate_hz * scenario_.dt_s);
    const long n = std::lround(exact);
    if (n < 1) {
      errors.add("parameter '~" + std::string(name) + "' (value " + std::to_string(rate_hz) +
                 "): above one sample per time step (1 / dt_s = " +
                 std::to_string(1.0 / scenario_.dt_s) + " Hz)");
      return 1L;
    }
    if (std::abs(exact - n) > 1e-6 * exact) {
      ROS_WARN(
          "~%s = %g Hz is not a whole number of time steps of %g s: using every %ld steps "
          "(%g Hz)",
          name, rate_hz, scenario_.dt_s, n, 1.0 / (n * scenario_.dt_s));
    }
    return n;
  };
  wheelsets_every_ = every(options_.wheelsets_rate_hz, "wheelsets_rate_hz");
  contacts_every_ = every(options_.contacts_rate_hz, "contacts_rate_hz");
  vehicle_every_ = every(options_.vehicle_rate_hz, "vehicle_rate_hz");
  solver_every_ = every(options_.solver_rate_hz, "solver_rate_hz");
  clock_every_ = every(options_.clock_rate_hz, "clock_rate_hz");
  bag_every_ = every(options_.bag_rate_hz, "bag_rate_hz");
  wrench_every_ = every(options_.wrench_rate_hz, "wrench_rate_hz");
  imu_every_ = every(options_.imu_rate_hz, "imu_rate_hz");
  errors.throwIfAny();
  // Pace and measure once per millisecond of simulated time: fine enough for 5 % tracking,
  // rare enough that reading the clock costs nothing.
  pace_every_ = std::max(1L, std::lround(1e-3 / scenario_.dt_s));

  clock_ = std::make_unique<RealtimePublisher<rosgraph_msgs::Clock>>(node_, "/clock", 10);
  wheelsets_ = std::make_unique<RealtimePublisher<msg::WheelsetStates>>(node_, topics::kWheelsets,
                                                                        kTopicQueueSize);
  contacts_ = std::make_unique<RealtimePublisher<msg::WheelRailContacts>>(node_, topics::kContacts,
                                                                          kTopicQueueSize);
  vehicle_ = std::make_unique<RealtimePublisher<msg::VehicleState>>(node_, topics::kVehicle,
                                                                    kTopicQueueSize);
  solver_ = std::make_unique<RealtimePublisher<msg::SolverStatus>>(node_, topics::kSolver,
                                                                   kTopicQueueSize);
  // Size the messages' arrays and strings now so that the loop only overwrites them.
  ros_conversions::toMessage(*simulation_, state_, wheelsets_->message());
  ros_conversions::toMessage(*simulation_, state_, contacts_->message());
  ros_conversions::toMessage(*simulation_, state_, vehicle_->message());
  ros_conversions::toMessage(*simulation_, state_, 0.0, 0.0, solver_->message());
  standard_topics_ = std::make_unique<StandardTopics>(node_, *simulation_, state_, kTopicQueueSize);
  diagnostics_ = std::make_unique<NodeDiagnostics>(node_, scenario_.source);

  const msg::ScenarioDescription description =
      ros_conversions::toMessage(describeScenario(scenario_));
  scenario_publisher_ = node_.advertise<msg::ScenarioDescription>(topics::kScenario, 1, true);
  scenario_publisher_.publish(description);

  if (options_.record) {
    BagRecorder::Options bag;
    bag.scenario = description;
    bag.path = options_.bag;
    bag.lz4 = options_.bag_lz4;
    // The bag's topics are the live ones, so that playback feeds the same subscribers.
    bag.topic_namespace = node_.getNamespace() == "/" ? "" : node_.getNamespace();
    recording_ = std::make_unique<RecordingQueue>(
        bag, static_cast<std::size_t>(options_.bag_queue_size), *simulation_, state_);
  }

  pause_server_ = node_.advertiseService("pause", &SimulatorNode::pauseService, this);
  resume_server_ = node_.advertiseService("resume", &SimulatorNode::resumeService, this);
  reset_server_ = node_.advertiseService("reset", &SimulatorNode::resetService, this);
  monitor_timer_ = node_.createWallTimer(ros::WallDuration(1.0), &SimulatorNode::monitor, this);
  live_ = std::make_unique<LiveParameters>(
      ros::NodeHandle("~"), state_.controls, options_.real_time_factor,
      [this](double speed_mps) { return speedRefusal(speed_mps); });
  spinner_ = std::make_unique<ros::AsyncSpinner>(1);
}

std::string SimulatorNode::speedRefusal(double speed_mps) const {
  std::ostringstream why;
  if (scenario_.solver.integrator == IntegratorKind::kZhai && scenario_.solver.stability_check) {
    // The creep forces' damping grows as the speed falls, and with it Zhai's step limit shrinks.
    const WheelRailContactModel contact(models_->vehicle, models_->track, models_->geometry,
                                        wheelRailContactSettings(models_->track.parameters()));
    const StepLimits limits =
        zhaiStepLimits(models_->vehicle, models_->track, contact, speed_mps, 1.0);
    if (scenario_.dt_s > limits.limit_s) {
      why << "Zhai's step limit at " << speed_mps << " m/s is " << limits.limit_s << " s ("
          << limits.governing() << "), below dt_s = " << scenario_.dt_s << " s";
      return why.str();
    }
  }
  const IrregularityType type = scenario_.irregularity.type;
  if (type == IrregularityType::kSpectrum || type == IrregularityType::kFile) {
    // The irregularity covers the scenario's distance; faster, the rest of the run would
    // leave it.
    const double remaining_s = std::max(0.0, scenario_.duration_s - simulated_time_s_.load());
    const double covered_m = scenario_.speed_mps * scenario_.duration_s;
    const double needed_m = distance_m_.load() + speed_mps * remaining_s;
    if (needed_m > covered_m) {
      why << "the irregularity covers " << covered_m << " m and the rest of the run at "
          << speed_mps << " m/s would need " << needed_m << " m";
      return why.str();
    }
  }
  return "";
}

SimulatorNode::~SimulatorNode() {
  if (spinner_) spinner_->stop();
  monitor_timer_.stop();
  try {
    closeOutputs();
  } catch (...) {
    // run() closes the outputs and reports; this is the path of an exception from run().
  }
}

int SimulatorNode::run() {
  spinner_->start();
  ROS_INFO(
      "simulating '%s': %.3f s in %ld steps of %g s, method %s, integrator %s, "
      "real-time factor %g%s%s",
      scenario_.source.c_str(), scenario_.duration_s, steps_, scenario_.dt_s,
      methodName(scenario_.solver.method), integratorName(scenario_.solver.integrator),
      options_.real_time_factor, options_.real_time_factor == 0.0 ? " (as fast as possible)" : "",
      options_.loop ? ", looping" : "");
  ROS_INFO(
      "time step %g s%s; Zhai's stability limit at this speed %g s (%s%s); %d contact "
      "thread%s",
      scenario_.dt_s, scenario_.automatic_time_step ? " (dt_s: auto)" : "", scenario_.step_limit_s,
      scenario_.step_limit_mechanism.c_str(),
      scenario_.solver.integrator == IntegratorKind::kNewmark ? ", not binding on Newmark" : "",
      simulation_->threads(), simulation_->threads() == 1 ? "" : "s");
  if (recording_) {
    ROS_INFO("recording to '%s' at %g Hz%s", recording_->path().c_str(),
             1.0 / (bag_every_ * scenario_.dt_s), options_.bag_lz4 ? " (LZ4)" : "");
  }
  pace_base_wall_ = measure_wall_ = last_slow_warning_ = last_progress_ = Clock::now();
  pace_base_time_s_ = measure_time_s_ = state_.vehicle.time_s;
  measure_step_ = state_.vehicle.step;

  int exit_code = kExitOk;
  try {
    for (;;) {
      if (stop_requested_.load(std::memory_order_relaxed) || !ros::ok()) {
        exit_code = kExitInterrupted;
        break;
      }
      if (reset_requested_.load(std::memory_order_acquire)) restart("reset");
      if (paused_.load(std::memory_order_relaxed)) {
        waitWhilePaused();
        continue;
      }
      if (state_.vehicle.step >= steps_) {
        if (!options_.loop) break;
        restart("end of scenario, looping");
        continue;
      }
      live_->takeControls(state_.controls);
      simulation_->step(state_);
      const long n = state_.vehicle.step;
      publishDue(n);
      if (recording_ && n % bag_every_ == 0) record();
      if (n % pace_every_ == 0) pace();
    }
  } catch (...) {
    ROS_ERROR("stopped at t = %.6f s (step %ld); closing the outputs", state_.vehicle.time_s,
              state_.vehicle.step);
    reportFailure();
    closeOutputs();
    throw;
  }
  try {
    closeOutputs();
  } catch (...) {
    reportFailure();
    throw;
  }
  ROS_INFO("%s: simulated_time_s=%.6f steps=%ld",
           exit_code == kExitOk ? "scenario finished" : "interrupted", state_.vehicle.time_s,
           state_.vehicle.step);
  return exit_code;
}

void SimulatorNode::restart(const char* why) {
  if (recording_) {
    // Time restarts at zero: a bag with two passes would interleave them on playback.
    closeRecording();
    ROS_INFO("%s: the bag holds the first pass only", why);
  }
  state_ = simulation_->initialState();
  state_.controls = live_->controls();  // a restart keeps the live parameters
  reset_requested_.store(false, std::memory_order_release);
  pace_base_wall_ = measure_wall_ = Clock::now();
  pace_base_time_s_ = measure_time_s_ = state_.vehicle.time_s;
  measure_step_ = state_.vehicle.step;
  simulated_time_s_ = state_.vehicle.time_s;
  distance_m_ = 0.0;
  resynced_lag_s_ = 0.0;
  ROS_INFO("%s: simulation time back to 0", why);
}

void SimulatorNode::publishDue(long step) {
  using ros_conversions::toMessage;
  if (step % clock_every_ == 0 && clock_->trylock()) {
    clock_->message().clock = ros_conversions::toRosTime(state_.vehicle.time_s);
    clock_->unlockAndPublish();
  }
  if (step % wheelsets_every_ == 0 && wheelsets_->trylock()) {
    toMessage(*simulation_, state_, wheelsets_->message());
    wheelsets_->unlockAndPublish();
  }
  if (step % contacts_every_ == 0 && contacts_->trylock()) {
    toMessage(*simulation_, state_, contacts_->message());
    contacts_->unlockAndPublish();
  }
  if (step % vehicle_every_ == 0 && vehicle_->trylock()) {
    toMessage(*simulation_, state_, vehicle_->message());
    vehicle_->unlockAndPublish();
  }
  if (step % solver_every_ == 0 && solver_->trylock()) {
    toMessage(*simulation_, state_, achieved_factor_.load(std::memory_order_relaxed),
              steps_per_second_.load(std::memory_order_relaxed), solver_->message());
    solver_->unlockAndPublish();
  }
  if (step % wrench_every_ == 0) standard_topics_->publishWrenches(state_);
  if (step % imu_every_ == 0) standard_topics_->publishImus(state_);
}

void SimulatorNode::record() {
  using ros_conversions::toMessage;
  RecordedSample& sample = recording_->acquire();
  toMessage(*simulation_, state_, sample.wheelsets);
  toMessage(*simulation_, state_, sample.contacts);
  toMessage(*simulation_, state_, sample.vehicle);
  toMessage(*simulation_, state_, achieved_factor_.load(std::memory_order_relaxed),
            steps_per_second_.load(std::memory_order_relaxed), sample.solver);
  recording_->commit();
  bag_queued_.store(static_cast<long>(recording_->queued()), std::memory_order_relaxed);
  bag_waits_.store(recording_->waits(), std::memory_order_relaxed);
}

void SimulatorNode::pace() {
  const Clock::time_point now = Clock::now();
  const double time_s = state_.vehicle.time_s;
  simulated_time_s_.store(time_s, std::memory_order_relaxed);
  distance_m_.store(simulation_->distance(state_), std::memory_order_relaxed);
  evaluations_.store(state_.evaluations, std::memory_order_relaxed);
  residual_.store(state_.residual.value, std::memory_order_relaxed);
  const double measured_s = seconds(now - measure_wall_);
  if (measured_s >= kMeasureIntervalS) {
    achieved_factor_.store((time_s - measure_time_s_) / measured_s, std::memory_order_relaxed);
    steps_per_second_.store(static_cast<double>(state_.vehicle.step - measure_step_) / measured_s,
                            std::memory_order_relaxed);
    measure_wall_ = now;
    measure_time_s_ = time_s;
    measure_step_ = state_.vehicle.step;
  }
  bool factor_changed = false;
  const double factor = live_->realTimeFactor(factor_changed);
  if (factor_changed) {
    // A new factor paces from now on.
    pace_base_wall_ = now;
    pace_base_time_s_ = time_s;
  }
  if (factor <= 0.0) return;
  const Clock::time_point due =
      pace_base_wall_ + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>((time_s - pace_base_time_s_) / factor));
  double lag_s = 0.0;
  if (now < due) {
    std::this_thread::sleep_until(due);
  } else {
    lag_s = seconds(now - due);
    if (now - due > kMaxLag) {
      pace_base_wall_ = now;
      pace_base_time_s_ = time_s;
      resynced_lag_s_ += lag_s;
      lag_s = 0.0;
    }
  }
  lag_s_.store(resynced_lag_s_ + lag_s, std::memory_order_relaxed);
}

void SimulatorNode::waitWhilePaused() {
  {
    std::unique_lock<std::mutex> lock(pause_mutex_);
    // Timed: a signal handler can only set a flag, it cannot notify.
    pause_changed_.wait_for(lock, std::chrono::milliseconds(100), [this] {
      return !paused_.load() || reset_requested_.load() || stop_requested_.load();
    });
  }
  if (!paused_.load()) {
    // Resumed: pace and measure from now, not from before the pause.
    pace_base_wall_ = measure_wall_ = Clock::now();
    pace_base_time_s_ = measure_time_s_ = state_.vehicle.time_s;
    measure_step_ = state_.vehicle.step;
    resynced_lag_s_ = 0.0;
  }
}

void SimulatorNode::closeOutputs() {
  if (clock_) clock_->stop();
  if (wheelsets_) wheelsets_->stop();
  if (contacts_) contacts_->stop();
  if (vehicle_) vehicle_->stop();
  if (solver_) solver_->stop();
  if (standard_topics_) standard_topics_->stop();
  closeRecording();
}

void SimulatorNode::closeRecording() {
  if (recording_) {
    std::unique_ptr<RecordingQueue> recording = std::move(recording_);
    recording->close();
    ROS_INFO("bag '%s' closed: %ld samples (bag_samples=%ld)%s", recording->path().c_str(),
             recording->samplesWritten(), recording->samplesWritten(),
             recording->waits() > 0 ? "; the physics waited for the disk" : "");
  }
}

bool SimulatorNode::pauseService(std_srvs::Trigger::Request&,
                                 std_srvs::Trigger::Response& response) {
  paused_ = true;
  pause_changed_.notify_all();
  response.success = true;
  response.message = "paused at t = " + std::to_string(simulated_time_s_.load()) + " s";
  ROS_INFO("%s", response.message.c_str());
  return true;
}

bool SimulatorNode::resumeService(std_srvs::Trigger::Request&,
                                  std_srvs::Trigger::Response& response) {
  paused_ = false;
  pause_changed_.notify_all();
  response.success = true;
  response.message = "resumed at t = " + std::to_string(simulated_time_s_.load()) + " s";
  ROS_INFO("%s", response.message.c_str());
  return true;
}

bool SimulatorNode::resetService(std_srvs::Trigger::Request&,
                                 std_srvs::Trigger::Response& response) {
  reset_requested_.store(true, std::memory_order_release);
  pause_changed_.notify_all();
  // Answer once the physics loop has taken the reset, so that a caller sees t = 0 after it.
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (reset_requested_.load(std::memory_order_acquire) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  response.success = !reset_requested_.load();
  response.message = response.success ? "reset to t = 0" : "reset still pending after 5 s";
  return true;
}

void SimulatorNode::monitor(const ros::WallTimerEvent&) {
  diagnostics_->publish(status());
  if (paused_.load()) return;
  const Clock::time_point now = Clock::now();
  const double achieved = achieved_factor_.load(std::memory_order_relaxed);
  const double wanted = live_->requestedRealTimeFactor();
  if (wanted > 0.0 && achieved > 0.0 && achieved < 0.95 * wanted &&
      (!slow_warned_ || seconds(now - last_slow_warning_) >= kSlowWarningIntervalS)) {
    ROS_WARN("cannot keep up with real_time_factor %g: achieved %.3f; carrying on", wanted,
             achieved);
    last_slow_warning_ = now;
    slow_warned_ = true;
  }
  if (seconds(now - last_progress_) >= kProgressIntervalS) {
    ROS_INFO("t = %.3f s of %.3f s, real-time factor %.3f", simulated_time_s_.load(),
             scenario_.duration_s, achieved);
    last_progress_ = now;
  }
}

NodeStatus SimulatorNode::status() const {
  NodeStatus s;
  s.requested_factor = options_.real_time_factor;
  s.achieved_factor = achieved_factor_.load(std::memory_order_relaxed);
  s.lag_s = lag_s_.load(std::memory_order_relaxed);
  s.simulated_time_s = simulated_time_s_.load(std::memory_order_relaxed);
  s.duration_s = scenario_.duration_s;
  s.steps_per_second = steps_per_second_.load(std::memory_order_relaxed);
  s.evaluations = evaluations_.load(std::memory_order_relaxed);
  s.residual = residual_.load(std::memory_order_relaxed);
  s.tolerance = scenario_.solver.coupling.tolerance;
  s.paused = paused_.load();
  s.recording = options_.record;
  s.bag_queued = bag_queued_.load(std::memory_order_relaxed);
  s.bag_capacity = options_.record ? std::max(options_.bag_queue_size, 2) : 0;
  s.bag_waits = bag_waits_.load(std::memory_order_relaxed);
  s.live_skipped = clock_->skipped() + wheelsets_->skipped() + contacts_->skipped() +
                   vehicle_->skipped() + solver_->skipped() + standard_topics_->skipped();
  return s;
}

void SimulatorNode::reportFailure() {
  NodeStatus s = status();
  try {
    throw;
  } catch (const DivergenceError& e) {
    s.failure = std::string("diverged: ") + e.what();
  } catch (const ConvergenceError& e) {
    s.failure = e.what();  // "coupling iteration did not converge at t = ..."
  } catch (const std::exception& e) {
    s.failure = std::string("failed: ") + e.what();
  } catch (...) {
    s.failure = "failed: unknown error";
  }
  diagnostics_->publish(s);
}

int runSimulatorNode(const std::atomic<bool>& stop_requested) {
  // Started here, not by the first NodeHandle: otherwise destroying the handles during
  // stack unwinding would shut ROS (and its logging) down before ROS_FATAL is written.
  ros::start();
  bool running = false;
  try {
    ros::NodeHandle node;
    ros::NodeHandle private_node("~");
    const SimulatorOptions options = readSimulatorOptions(private_node, VTD_DEFAULT_SCENARIO);
    SimulatorNode simulator(node, options, stop_requested);
    running = true;
    return simulator.run();
  } catch (const ConfigError& e) {
    ROS_FATAL("invalid input:\n%s", e.what());
    return exitCodeOf(e, RunPhase::kSetUp);
  } catch (const DivergenceError& e) {
    ROS_FATAL("diverged at t = %.6f s, step %ld, quantity %s; outputs closed: %s", e.time_s(),
              e.step(), e.quantity().c_str(), e.what());
    return exitCodeOf(e, RunPhase::kRunning);
  } catch (const ConvergenceError& e) {
    ROS_FATAL("the coupling iteration did not converge at t = %.6f s, step %ld; outputs closed: %s",
              e.time_s(), e.step(), e.what());
    return exitCodeOf(e, RunPhase::kRunning);
  } catch (const ModelError& e) {
    ROS_FATAL("%s: %s", running ? "the model failed" : "no model can be built", e.what());
    return exitCodeOf(e, running ? RunPhase::kRunning : RunPhase::kSetUp);
  } catch (const std::exception& e) {
    ROS_FATAL("%s", e.what());
    return exitCodeOf(e, running ? RunPhase::kRunning : RunPhase::kSetUp);
  }
}

}  // namespace vtd

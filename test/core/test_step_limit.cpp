// The time step: Zhai's stability limit with the creep forces' damping (step_limit.hpp), the
// checks that keep a run from giving a bounded wrong answer beyond it, and dt_s: auto against
// the reference configuration (Zhai, dt = 1e-5 s).
//
// Oracles: the closed form of the scheme's damped stability boundary (gamma dt = 1 - (omega
// dt)^2 / 4, from its eigenvalue -1), and the simulation itself, which must stay within the
// reference's tolerance just below the estimated limit and leave it just above.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scenario_fixture.hpp"
#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/coupling/step_limit.hpp"
#include "vehicle_track_dynamics/core/integration/zhai_integrator.hpp"

namespace vtd {
namespace {

// The reference's tolerance (issue 13): 0.05 % of the static wheel load on Q and P of every
// wheel, and 1 % of each car-body acceleration's largest value.
constexpr double kForceToleranceN = 25.0;
constexpr double kAccelerationTolerance = 0.01;
// Below this an acceleration is round-off (the profile case's lateral one), held to the floor.
constexpr double kAccelerationFloor = 1e-6;  // m/s^2
constexpr double kSamplePeriodS = 1e-3;

struct Sample {
  ForceChannels forces{};
  double lateral_acceleration = 0.0;
  double vertical_acceleration = 0.0;
};

/// A run sampled every millisecond (dt must divide it).
std::vector<Sample> sampledRun(const std::string& name, const std::vector<std::string>& overrides,
                               double dt_s = 0.0) {
  Scenario scenario = testing::scenario(name, overrides);
  if (dt_s > 0.0) scenario.dt_s = dt_s;
  const Simulation simulation(testing::modelsOf(name), scenario);
  SimulationState state = simulation.initialState();
  const long per_sample = std::lround(kSamplePeriodS / scenario.dt_s);
  EXPECT_NEAR(per_sample * scenario.dt_s, kSamplePeriodS, 1e-12) << "dt " << scenario.dt_s;
  std::vector<Sample> samples;
  for (long n = 1; n <= scenario.steps(); ++n) {
    simulation.step(state);
    if (n % per_sample != 0) continue;
    Sample sample;
    for (int i = 0; i < kWheels; ++i) {
      sample.forces[lateralChannel(i)] = state.contacts[i].lateral_force_n();
      sample.forces[verticalChannel(i)] = state.contacts[i].vertical_force_n();
    }
    const int body = vehicle_dof::kCarBody;
    sample.lateral_acceleration = state.vehicle.a(vehicle_dof::index(body, vehicle_dof::kLateral));
    sample.vertical_acceleration =
        state.vehicle.a(vehicle_dof::index(body, vehicle_dof::kVertical));
    samples.push_back(sample);
  }
  return samples;
}

struct Difference {
  double force_n = 0.0;  ///< max abs over every wheel's Q and P
  double lateral_acceleration =
      0.0;  ///< max abs over the reference's max abs (at least 1e-4 m/s^2)
  double vertical_acceleration = 0.0;
};

Difference difference(const std::vector<Sample>& reference, const std::vector<Sample>& run) {
  EXPECT_EQ(reference.size(), run.size());
  Difference d;
  double max_ay = 0.0, max_az = 0.0, diff_ay = 0.0, diff_az = 0.0;
  for (size_t k = 0; k < std::min(reference.size(), run.size()); ++k) {
    for (int c = 0; c < kForceChannels; ++c) {
      d.force_n = std::max(d.force_n, std::abs(run[k].forces[c] - reference[k].forces[c]));
    }
    max_ay = std::max(max_ay, std::abs(reference[k].lateral_acceleration));
    max_az = std::max(max_az, std::abs(reference[k].vertical_acceleration));
    diff_ay = std::max(diff_ay,
                       std::abs(run[k].lateral_acceleration - reference[k].lateral_acceleration));
    diff_az = std::max(diff_az,
                       std::abs(run[k].vertical_acceleration - reference[k].vertical_acceleration));
  }
  // As a fraction of the tolerance's allowance, so that 1 is the limit either way.
  d.lateral_acceleration = diff_ay / std::max(max_ay, kAccelerationFloor / kAccelerationTolerance);
  d.vertical_acceleration = diff_az / std::max(max_az, kAccelerationFloor / kAccelerationTolerance);
  return d;
}

/// The step 1 ms / n closest to `dt_s` from below (below = true) or above.
double onSampleGrid(double dt_s, bool below) {
  const double n = kSamplePeriodS / dt_s;
  return kSamplePeriodS / (below ? std::ceil(n) : std::floor(n));
}

TEST(ZhaiIntegrator, DampedStabilityBoundaryIsTheClosedForm) {
  // Pure damping: Zhai's velocity update is the two-step Adams-Bashforth rule, stable for
  // gamma dt <= 1.
  EXPECT_NEAR(ZhaiIntegrator::stableTimeStep(0.0, 2.0e4), 1.0 / 2.0e4, 1e-12 / 2.0e4);
  EXPECT_NEAR(ZhaiIntegrator::stableDampingRate(0.0, 1e-4) * 1e-4, 1.0, 1e-9);
  for (const double omega_dt : {0.2, 0.6, 1.0, 1.3}) {
    const double dt = 1e-5;
    EXPECT_NEAR(ZhaiIntegrator::stableDampingRate(omega_dt / dt, dt) * dt,
                1.0 - 0.25 * omega_dt * omega_dt, 1e-9)
        << "omega dt " << omega_dt;
  }
  // The undamped limit is where the boundary meets gamma = 0 ... and no damping rate is stable
  // beyond it.
  EXPECT_EQ(ZhaiIntegrator::stableDampingRate(1.01 * ZhaiIntegrator::stabilityLimitOmega(), 1.0),
            0.0);
  EXPECT_GT(ZhaiIntegrator::spectralRadius(0.5, 1.01 * (1.0 - 0.25 * 0.25)), 1.0);
  EXPECT_LE(ZhaiIntegrator::spectralRadius(0.5, 0.99 * (1.0 - 0.25 * 0.25)), 1.0 + 1e-12);
}

TEST(StepLimit, CreepDampingSetsThePaperScenariosLimitAndScalesWithTheSpeed) {
  const Scenario slow = testing::scenario("paper_periodic_alignment_short");
  const Scenario fast = testing::scenario("paper_random_200kmh_short");
  EXPECT_EQ(slow.step_limit_mechanism, "creep damping");
  EXPECT_EQ(fast.step_limit_mechanism, "creep damping");
  // c = G a b C22 / V: half the speed, twice the damping, about half the step.
  EXPECT_NEAR(fast.step_limit_s / slow.step_limit_s, 2.0, 0.25);
  // Far below the limit of the natural frequencies alone, which let 1e-4 s through.
  const ScenarioModels& models = testing::modelsOf("paper_random_200kmh_short");
  const WheelRailContactModel contact(models.vehicle, models.track, models.geometry,
                                      wheelRailContactSettings(models.track.parameters()));
  const StepLimits limits =
      zhaiStepLimits(models.vehicle, models.track, contact, fast.speed_mps, 1.0);
  EXPECT_GT(limits.frequency_limit_s, 1e-4);
  EXPECT_LT(limits.creep_limit_s, 0.6 * limits.frequency_limit_s);
  ::testing::Test::RecordProperty("creep_limit_200kmh_s", std::to_string(limits.creep_limit_s));
  ::testing::Test::RecordProperty("creep_damping_rate_200kmh_per_s",
                                  std::to_string(limits.creep_damping_rate_per_s));
  // Heavier wheels, larger patches, stiffer dashpots: the auto step's load factor lowers it.
  const StepLimits loaded =
      zhaiStepLimits(models.vehicle, models.track, contact, fast.speed_mps, kAutoStepLoadFactor);
  EXPECT_LT(loaded.creep_limit_s, limits.creep_limit_s);
}

// The estimate is checked against the simulation it bounds: just below the limit the run stays
// within the reference's tolerance, just above it the creep forces ring and saturate.
void expectLimitSeparatesStableFromUnstable(const std::string& name) {
  const Scenario scenario = testing::scenario(name);
  const std::vector<std::string> unchecked = {"solver.method=direct",
                                              "solver.stability_check=false"};
  const auto reference = sampledRun(name, {"solver.method=direct"}, 1e-5);
  const double below = onSampleGrid(scenario.step_limit_s, true);
  const double above = onSampleGrid(1.08 * scenario.step_limit_s, false);
  ASSERT_LT(below, scenario.step_limit_s);
  ASSERT_GT(above, scenario.step_limit_s);
  const Difference stable = difference(reference, sampledRun(name, unchecked, below));
  const Difference unstable = difference(reference, sampledRun(name, unchecked, above));
  EXPECT_LT(stable.force_n, kForceToleranceN) << name << " at dt " << below;
  EXPECT_GT(unstable.force_n, 1000.0) << name << " at dt " << above;
  ::testing::Test::RecordProperty(name + "_below_dt_s", std::to_string(below));
  ::testing::Test::RecordProperty(name + "_below_max_force_difference_n",
                                  std::to_string(stable.force_n));
  ::testing::Test::RecordProperty(name + "_above_dt_s", std::to_string(above));
  ::testing::Test::RecordProperty(name + "_above_max_force_difference_n",
                                  std::to_string(unstable.force_n));
}

TEST(StepLimit, SeparatesStableFromUnstableStepsAt200KmH) {
  expectLimitSeparatesStableFromUnstable("paper_random_200kmh_short");
}

TEST(StepLimit, SeparatesStableFromUnstableStepsAt100KmH) {
  expectLimitSeparatesStableFromUnstable("paper_periodic_alignment_short");
}

TEST(StepLimit, ValidationRejectsTheRandomRunAtATenthOfAMillisecondWithItsLimit) {
  // The step that ran to exit 0 with Q near mu P: now rejected, with the computed limit.
  try {
    testing::scenario("paper_random_200kmh", {"solver.method=direct", "dt_s=1e-4"});
    FAIL() << "dt_s = 1e-4 s was accepted";
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("key 'dt_s': value 0.0001 s is out of range; valid range (0, 5."),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("e-05] s at 200 km/h: Zhai's explicit scheme integrates the creep "
                           "forces as a dashpot on the rail under the wheel, with the damping "
                           "rate c/m = "),
              std::string::npos)
        << message;
  }
}

TEST(StepLimit, TheRunStopsWhenAWheelsCreepDampingIsBeyondTheStep) {
  // A step beyond the limit that bypasses the validation (set after loading) is stopped by the
  // simulation itself within a few steps, naming the wheel and the limit.
  Scenario scenario = testing::scenario("paper_random_200kmh_short", {"solver.method=direct"});
  scenario.dt_s = 1e-4;
  const Simulation simulation(testing::modelsOf("paper_random_200kmh_short"), scenario);
  SimulationState state = simulation.initialState();
  try {
    for (int n = 0; n < 1000; ++n) simulation.step(state);
    FAIL() << "the run went on at dt = 1e-4 s";
  } catch (const DivergenceError& error) {
    const std::string message = error.what();
    EXPECT_LT(error.step(), 50);
    EXPECT_NE(message.find("unstable step at t = "), std::string::npos) << message;
    EXPECT_NE(message.find("): creep forces of wheel "), std::string::npos) << message;
    EXPECT_NE(message.find("1/s that dt_s = 0.0001 s keeps stable"), std::string::npos) << message;
  }
  // solver.stability_check false lets it run (for studying the instability): bounded by mu N.
  scenario.solver.stability_check = false;
  const Simulation unchecked(testing::modelsOf("paper_random_200kmh_short"), scenario);
  state = unchecked.initialState();
  for (int n = 0; n < 1000; ++n) unchecked.step(state);
  EXPECT_GT(std::abs(state.contacts[0].lateral_force_n()), 3000.0);
}

TEST(StepLimit, ABriefExcursionBeyondTheLimitIsLetThrough) {
  // An initial lateral offset of 3 mm starts with an impact (normal forces of several hundred
  // kN for a few steps), beyond the automatic step's limit while it lasts; the run goes on.
  const Scenario scenario = testing::scenario(
      "smooth_track", {"speed_kmh=200", "duration_s=0.05", "initial.wheelset_lateral_m=0.003"});
  ASSERT_TRUE(scenario.automatic_time_step);
  const Simulation simulation(testing::modelsOf("smooth_track"), scenario);
  SimulationState state = simulation.initialState();
  EXPECT_GT(
      state.contacts[0].creep_damping_rate_per_s,
      ZhaiIntegrator::stableDampingRate(
          testing::modelsOf("smooth_track").track.highestNaturalFrequencyRadPerS(), scenario.dt_s));
  EXPECT_NO_THROW(for (long n = 0; n < scenario.steps(); ++n) simulation.step(state));
}

TEST(StepLimit, AutomaticStepIsTheLargestOnTheOutputGridWithinTheMargin) {
  for (const char* name : {"paper_random_200kmh_short", "paper_periodic_alignment_short"}) {
    const Scenario scenario = testing::scenario(name, {"dt_s=auto", "solver.method=direct"});
    EXPECT_TRUE(scenario.automatic_time_step);
    const double per_sample = 1.0 / (scenario.output_rate_hz * scenario.dt_s);
    EXPECT_NEAR(per_sample, std::round(per_sample), 1e-9) << name;
    const ScenarioModels& models = testing::modelsOf(name);
    const WheelRailContactModel contact(models.vehicle, models.track, models.geometry,
                                        wheelRailContactSettings(models.track.parameters()));
    const double limit = zhaiStepLimits(models.vehicle, models.track, contact, scenario.speed_mps,
                                        kAutoStepLoadFactor)
                             .limit_s;
    EXPECT_LE(scenario.dt_s, kAutoStepMargin * limit) << name;
    // One more step per sample would be beyond the margin.
    EXPECT_GT(1.0 / (scenario.output_rate_hz * (std::round(per_sample) - 1)),
              kAutoStepMargin * limit)
        << name;
    RecordProperty(std::string(name) + "_auto_dt_s", std::to_string(scenario.dt_s));
  }
  EXPECT_THROW(testing::scenario("paper_random_200kmh_short", {"dt_s=automatic"}), ConfigError);
}

// Point 1 of issue 13 on the short scenarios: dt_s: auto, direct, against Zhai at 1e-5 s.
void expectAutomaticStepWithinTheReferenceTolerance(const std::string& name) {
  const auto reference = sampledRun(name, {"solver.method=direct"}, 1e-5);
  const Scenario automatic = testing::scenario(name, {"solver.method=direct", "dt_s=auto"});
  const Difference d =
      difference(reference, sampledRun(name, {"solver.method=direct", "dt_s=auto"}));
  EXPECT_LT(d.force_n, kForceToleranceN) << name << " at dt " << automatic.dt_s;
  EXPECT_LT(d.lateral_acceleration, kAccelerationTolerance) << name;
  EXPECT_LT(d.vertical_acceleration, kAccelerationTolerance) << name;
  ::testing::Test::RecordProperty(name + "_auto_dt_s", std::to_string(automatic.dt_s));
  ::testing::Test::RecordProperty(name + "_max_force_difference_n", std::to_string(d.force_n));
}

TEST(AutomaticStep, ProfileWithinTheReferenceTolerance) {
  expectAutomaticStepWithinTheReferenceTolerance("paper_periodic_profile_short");
}

TEST(AutomaticStep, AlignmentWithinTheReferenceTolerance) {
  expectAutomaticStepWithinTheReferenceTolerance("paper_periodic_alignment_short");
}

TEST(AutomaticStep, RandomWithinTheReferenceTolerance) {
  expectAutomaticStepWithinTheReferenceTolerance("paper_random_200kmh_short");
}

}  // namespace
}  // namespace vtd

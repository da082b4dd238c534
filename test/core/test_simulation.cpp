// The coupled simulation: the steady wheel load on a smooth track is the static load, a
// symmetric input gives a symmetric response, the three coupling methods agree, direct uses one
// force evaluation per step, the WLSE start saves evaluations, Newmark agrees with Zhai, a lateral
// kick decays below the critical speed, and failures name the time, the step and the quantity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "scenario_fixture.hpp"
#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

using testing::modelsOf;
using testing::scenario;

constexpr int kCarBody = vehicle_dof::kCarBody;

double staticLoad() { return modelsOf("smooth_track").vehicle.staticWheelLoads()[0].left_n; }

/// Q and P of every wheel at every step.
struct History {
  std::vector<ForceChannels> forces;
  long evaluations = 0;
  IterationHistogram histogram;
};

History run(const std::string& name, const std::vector<std::string>& overrides) {
  const Scenario s = scenario(name, overrides);
  const Simulation simulation(modelsOf(name), s);
  SimulationState state = simulation.initialState();
  History history;
  for (long n = 0; n < s.steps(); ++n) {
    simulation.step(state);
    history.forces.push_back(state.converged);
    history.evaluations += state.evaluations;
    history.histogram.add(state.evaluations);
  }
  return history;
}

double maxDifference(const History& a, const History& b) {
  double worst = 0.0;
  for (std::size_t n = 0; n < a.forces.size(); ++n) {
    for (int c = 0; c < kForceChannels; ++c) {
      worst = std::max(worst, std::abs(a.forces[n][c] - b.forces[n][c]));
    }
  }
  return worst;
}

TEST(Simulation, TheSpeedRampsToItsTargetAndTheCarBodyRunsAtIt) {
  // Controls set between steps: 1 m/s more at 0.5 m/s^2 takes 2 s; after 0.2 s the speed has
  // risen by 0.1 m/s, and the car body has run the sum of the steps' speeds, v0 t + a t (t + dt)
  // / 2 (each step runs at the speed it has ramped to).
  const Scenario s = scenario("smooth_track", {"duration_s=0.2", "speed_ramp_mps2=0.5"});
  const Simulation simulation(modelsOf("smooth_track"), s);
  SimulationState state = simulation.initialState();
  EXPECT_EQ(state.conditions.speed_mps, s.speed_mps);
  EXPECT_EQ(state.controls.speed_ramp_mps2, 0.5);
  state.controls.target_speed_mps = s.speed_mps + 1.0;
  const double start_m = simulation.distance(state);
  for (long n = 0; n < s.steps(); ++n) simulation.step(state);
  const double t = state.vehicle.time_s;
  EXPECT_NEAR(state.conditions.speed_mps, s.speed_mps + 0.5 * t, 1e-9);
  EXPECT_NEAR(simulation.distance(state) - start_m, s.speed_mps * t + 0.25 * t * (t + s.dt_s),
              1e-9);
  // Down to the target, not past it.
  state.controls.target_speed_mps = s.speed_mps;
  for (long n = 0; n < s.steps(); ++n) simulation.step(state);
  EXPECT_EQ(state.conditions.speed_mps, s.speed_mps);
}

TEST(Simulation, ALowerFrictionCoefficientSaturatesTheCreepForces) {
  // A 1 mm kick makes creep forces of kilonewtons; with mu = 0.05 set live, every wheel's
  // tangential force stays within mu N (FASTSIM's saturation), which it exceeded before.
  const Scenario s =
      scenario("smooth_track", {"duration_s=0.05", "initial.wheelset_lateral_m=0.001"});
  const Simulation simulation(modelsOf("smooth_track"), s);
  auto worstRatio = [&](double mu) {
    SimulationState state = simulation.initialState();
    state.controls.friction_coefficient = mu;
    double worst = 0.0;
    for (long n = 0; n < s.steps(); ++n) {
      simulation.step(state);
      EXPECT_EQ(state.conditions.friction_coefficient, mu);
      for (const WheelContact& c : state.contacts) {
        if (c.normal_force_n <= 0.0) continue;
        worst =
            std::max(worst, std::hypot(c.creep_forces.longitudinal_n, c.creep_forces.lateral_n) /
                                c.normal_force_n);
      }
    }
    return worst;
  };
  EXPECT_GT(worstRatio(0.35), 0.05);
  EXPECT_LE(worstRatio(0.05), 0.05 * (1.0 + 1e-9));
}

TEST(Simulation, SteadyWheelLoadOnASmoothTrackIsTheStaticLoad) {
  const Scenario s = scenario("smooth_track", {"duration_s=0.4"});
  const Simulation simulation(modelsOf("smooth_track"), s);
  SimulationState state = simulation.initialState();
  std::array<double, kWheels> mean{};
  std::array<double, kWheels> low{}, high{};
  low.fill(1e300);
  high.fill(-1e300);
  double deflection = 0.0;
  long samples = 0;
  for (long n = 0; n < s.steps(); ++n) {
    simulation.step(state);
    if (state.vehicle.time_s < 0.1) continue;
    ++samples;
    for (int i = 0; i < kWheels; ++i) {
      const double p = state.contacts[i].vertical_force_n();
      mean[i] += p;
      low[i] = std::min(low[i], p);
      high[i] = std::max(high[i], p);
    }
    deflection += state.contacts[0].rail.vertical_m;
  }
  // The acceptance: 50.17 kN +- 0.5 %; the model holds it to 0.1 %.
  EXPECT_NEAR(staticLoad(), 50.17e3, 0.005 * 50.17e3);
  for (int i = 0; i < kWheels; ++i) {
    EXPECT_NEAR(mean[i] / samples, staticLoad(), 1e-3 * staticLoad()) << channelName(2 * i + 1);
    // Sleeper passing modulates the load by well under 1 %.
    EXPECT_LT(high[i] - low[i], 0.01 * staticLoad()) << channelName(2 * i + 1);
  }
  // The rail under the wheel sits at the static deflection of the loaded track (about 0.5 mm).
  EXPECT_NEAR(deflection / samples, -0.5e-3, 0.1e-3);
  EXPECT_GT(state.track.window_shifts, 15);
}

TEST(Simulation, SymmetricInputGivesSymmetricResponse) {
  const Scenario s = scenario("smooth_track", {"speed_kmh=200"});
  const Simulation simulation(modelsOf("smooth_track"), s);
  SimulationState state = simulation.initialState();
  // A vertical disturbance of the car body: left and right must stay mirror images and no
  // lateral, roll or yaw motion may appear.
  state.vehicle.v(vehicle_dof::index(kCarBody, vehicle_dof::kVertical)) = 0.05;
  for (int n = 0; n < 20000; ++n) simulation.step(state);
  double asymmetric = 0.0;
  for (int body = 0; body < vehicle_dof::kBodies; ++body) {
    for (const int dof : {vehicle_dof::kLateral, vehicle_dof::kRoll, vehicle_dof::kYaw}) {
      asymmetric = std::max(asymmetric, std::abs(state.vehicle.x(vehicle_dof::index(body, dof))));
    }
  }
  EXPECT_LT(asymmetric, 1e-12);
  for (int w = 0; w < 4; ++w) {
    const double p = state.contacts[2 * w].vertical_force_n();
    EXPECT_NEAR(p, state.contacts[2 * w + 1].vertical_force_n(), 1e-9 * p);
    EXPECT_NEAR(state.contacts[2 * w].lateral_force_n(),
                -state.contacts[2 * w + 1].lateral_force_n(), 1e-9 * p);
  }
  // The disturbance did reach the wheels.
  EXPECT_GT(std::abs(state.vehicle.x(vehicle_dof::index(kCarBody, vehicle_dof::kVertical))), 1e-5);
}

class ThreeCouplingMethods : public ::testing::TestWithParam<const char*> {};

TEST_P(ThreeCouplingMethods, AgreeAndDirectEvaluatesOncePerStep) {
  // A paper scenario with the paper's criterion, 0.3 s. Acceptance: max |dQ|, |dP| between the
  // methods <= 0.1 % of the static wheel load at every step. The alignment case crosses the
  // transition between the two nearly equal gap minima (0.20-0.235 s), where the single contact
  // point chattered and the methods differed by kilonewtons (docs/MODEL.md 5.9).
  const std::vector<std::string> common = {"duration_s=0.3", "solver.criterion=paper"};
  auto with = [&](const char* method) {
    std::vector<std::string> overrides = common;
    overrides.push_back(std::string("solver.method=") + method);
    return run(GetParam(), overrides);
  };
  const History direct = with("direct");
  const History conventional = with("conventional");
  const History wlse = with("wlse");
  const long steps = static_cast<long>(direct.forces.size());
  EXPECT_EQ(direct.evaluations, steps);
  EXPECT_EQ(direct.histogram.steps[0], steps);
  EXPECT_LE(maxDifference(direct, conventional), 1e-3 * staticLoad());
  EXPECT_LE(maxDifference(direct, wlse), 1e-3 * staticLoad());
  EXPECT_LE(maxDifference(conventional, wlse), 1e-3 * staticLoad());
  // The paper's headline: the predicted start saves at least 25 % of the force evaluations.
  EXPECT_LE(static_cast<double>(wlse.evaluations), 0.75 * conventional.evaluations)
      << "wlse " << wlse.evaluations << " conventional " << conventional.evaluations;
  EXPECT_GT(conventional.evaluations, steps);  // the iteration did iterate
  RecordProperty("max_difference_N", std::to_string(std::max({maxDifference(direct, conventional),
                                                              maxDifference(direct, wlse),
                                                              maxDifference(conventional, wlse)})));
  RecordProperty("evaluations_conventional", std::to_string(conventional.evaluations));
  RecordProperty("evaluations_wlse", std::to_string(wlse.evaluations));
}

INSTANTIATE_TEST_SUITE_P(PaperScenarios, ThreeCouplingMethods,
                         ::testing::Values("paper_periodic_profile_short",
                                           "paper_periodic_alignment_short"));

TEST(Simulation, NewmarkAgreesWithZhaiAtThePapersStep) {
  const std::vector<std::string> common = {"duration_s=0.2", "solver.method=wlse"};
  auto with = [&](const char* integrator) {
    std::vector<std::string> overrides = common;
    overrides.push_back(std::string("solver.integrator=") + integrator);
    return run("paper_periodic_profile_short", overrides);
  };
  const History zhai = with("zhai");
  const History newmark = with("newmark");
  EXPECT_LE(maxDifference(zhai, newmark), 1e-3 * staticLoad());
}

TEST(Simulation, NewmarkUpdatesConvergeThroughTheWindowWhereRandomTrackStalled) {
  // Newmark at 1e-4 s on the random track stalled at t = 0.9593 s under aitken and
  // quasi_newton: a 5 N cycle of Q_1L between two applied forces, because FASTSIM switched
  // from projection to the Moebius update inside a cell as the previous cell began to slide
  // (a jump of the creep force; Fastsim.MoebiusForcesAreContinuousInTheCreepages). With the
  // continuous update both pass that window, in fewer evaluations than relaxation.
  const std::vector<std::string> common = {"duration_s=0.97", "dt_s=1e-4",
                                           "solver.integrator=newmark", "solver.method=wlse",
                                           "solver.criterion=mixed"};
  auto evaluationsWith = [&](const char* update) {
    std::vector<std::string> overrides = common;
    overrides.push_back(std::string("solver.update=") + update);
    return run("paper_random_200kmh", overrides).evaluations;
  };
  const long relaxation = evaluationsWith("relaxation");
  long aitken = 0, quasi_newton = 0;
  EXPECT_NO_THROW(aitken = evaluationsWith("aitken"));
  EXPECT_NO_THROW(quasi_newton = evaluationsWith("quasi_newton"));
  EXPECT_LT(aitken, relaxation);
  EXPECT_LT(quasi_newton, aitken);
}

TEST(Simulation, LateralKickDecaysOnASmoothTrackBelowTheCriticalSpeed) {
  // 3 mm initial offset of every wheelset at 200 km/h: the wheelsets return to the centre.
  const Scenario s = scenario(
      "smooth_track", {"speed_kmh=200", "duration_s=2.5", "initial.wheelset_lateral_m=0.001"});
  const Simulation simulation(modelsOf("smooth_track"), s);
  SimulationState state = simulation.initialState();
  const int lateral = vehicle_dof::index(vehicle_dof::wheelsetBody(0), vehicle_dof::kLateral);
  double late_peak = 0.0;
  for (long n = 0; n < s.steps(); ++n) {
    simulation.step(state);
    if (state.vehicle.time_s > 2.0)
      late_peak = std::max(late_peak, std::abs(state.vehicle.x(lateral)));
  }
  EXPECT_LT(late_peak, 0.3e-3) << "wheelset 1 still moves " << late_peak << " m after 2 s";
}

TEST(Simulation, DivergenceNamesTimeStepAndQuantity) {
  Scenario s = scenario("smooth_track");
  s.dt_s = 4e-4;  // twice the stability limit of the track; loadScenario would reject it
  s.solver.stability_check = false;  // or the creep check would stop it before the first step
  const Simulation simulation(modelsOf("smooth_track"), s);
  SimulationState state = simulation.initialState();
  try {
    for (int n = 0; n < 2500; ++n) simulation.step(state);
    FAIL() << "the run did not diverge";
  } catch (const DivergenceError& error) {
    const std::string message = error.what();
    EXPECT_GT(error.step(), 1);
    EXPECT_NEAR(error.time_s(), error.step() * 4e-4, 1e-9);
    EXPECT_NE(message.find("non-finite state at t = "), std::string::npos) << message;
    EXPECT_NE(message.find("(step " + std::to_string(error.step()) + ")"), std::string::npos);
    EXPECT_FALSE(error.quantity().empty());
  }
}

TEST(Simulation, IterationLimitNamesStepResidualAndTolerance) {
  const Scenario s = scenario("paper_periodic_profile_short",
                              {"solver.method=conventional", "solver.max_iterations=2",
                               "solver.tolerance=1e-9", "solver.criterion=paper"});
  const Simulation simulation(modelsOf("paper_periodic_profile_short"), s);
  SimulationState state = simulation.initialState();
  try {
    for (int n = 0; n < 1000; ++n) simulation.step(state);
    FAIL() << "the iteration always converged within 2 evaluations";
  } catch (const ConvergenceError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.evaluations(), 2);
    EXPECT_GT(error.residual(), 1e-9);
    EXPECT_NE(message.find("(step " + std::to_string(error.step()) + ")"), std::string::npos)
        << message;
    EXPECT_NE(message.find("above the tolerance 1e-09 (paper relative criterion)"),
              std::string::npos)
        << message;
  }
}

TEST(Simulation, MeasuredIrregularityFileDrivesTheRun) {
  // The synthetic record of config/irregularities/ (1.2 mm vertical, 0.8 mm lateral): the
  // wheel loads and lateral forces respond, and a record shorter than the run is rejected.
  const std::vector<std::string> file = {"irregularity.type=file",
                                         "irregularity.file=../irregularities/"
                                         "example_measured_synthetic.csv",
                                         "duration_s=0.4", "lead_in_m=2"};
  const LoadedScenario loaded = loadScenarioAndModels(testing::scenarioPath("smooth_track"), file);
  const Scenario& s = loaded.scenario;
  const ScenarioModels& models = *loaded.models;
  const Simulation simulation(models, s);
  SimulationState state = simulation.initialState();
  double p_range = 0.0, q_max = 0.0;
  double p_low = 1e300, p_high = -1e300;
  for (long n = 0; n < s.steps(); ++n) {
    simulation.step(state);
    if (simulation.distance(state) < 5.0) continue;
    p_low = std::min(p_low, state.contacts[0].vertical_force_n());
    p_high = std::max(p_high, state.contacts[0].vertical_force_n());
    q_max = std::max(q_max, std::abs(state.contacts[0].lateral_force_n()));
  }
  p_range = p_high - p_low;
  EXPECT_GT(p_range, 200.0);  // a smooth track modulates P by well under 100 N (sleepers)
  EXPECT_GT(q_max, 100.0);
  std::vector<std::string> too_long = file;
  too_long.push_back("duration_s=10");  // 278 m at 100 km/h against a 200 m record
  try {
    // The loader builds the models, so it finds the short record before any run.
    scenario("smooth_track", too_long);
    FAIL() << "a 200 m record was accepted for a 278 m run";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("example_measured_synthetic.csv"), std::string::npos)
        << error.what();
  }
}

TEST(Simulation, ChannelNamesFollowTheCsvColumns) {
  EXPECT_EQ(channelName(lateralChannel(0)), "Q_1L_N");
  EXPECT_EQ(channelName(verticalChannel(1)), "P_1R_N");
  EXPECT_EQ(channelName(verticalChannel(7)), "P_4R_N");
}

}  // namespace
}  // namespace vtd

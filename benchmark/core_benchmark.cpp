// Google Benchmark cases for the core subsystems. Each case builds its model once, warms up,
// and resets the state outside the timed region so that every iteration does the same work.
#include <benchmark/benchmark.h>

#include <array>
#include <string>

#include "vehicle_track_dynamics/core/common/worker_team.hpp"
#include "vehicle_track_dynamics/core/coupling/simulation.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"
#include "vehicle_track_dynamics/core/vehicle/vehicle_model.hpp"
#include "vehicle_track_dynamics/validation/default_models.hpp"

namespace {

using namespace vtd;

constexpr double kTimeStep = 1e-5;
constexpr int kStepsPerIteration = 1000;

// One vehicle step: Zhai kinematics plus M^-1 (F - K x - C v) for the 35 DOF.
void BM_VehicleStep(benchmark::State& bench) {
  const VehicleModel vehicle{VehicleParameters{}};
  const ZhaiIntegrator integrator(kTimeStep);
  VehicleState initial = vehicle.equilibriumState();
  initial.v(vehicle_dof::index(vehicle_dof::kCarBody, vehicle_dof::kVertical)) = 0.01;
  integrator.initialize(vehicle, initial, vehicle.staticContactForce());
  VehicleState state = initial;
  const VehicleVector force = vehicle.staticContactForce();
  for (int i = 0; i < kStepsPerIteration; ++i) {  // warm-up
    integrator.advanceKinematics(state);
    integrator.completeStep(vehicle, state, force);
  }
  for (auto _ : bench) {
    bench.PauseTiming();
    state = initial;
    bench.ResumeTiming();
    for (int i = 0; i < kStepsPerIteration; ++i) {
      integrator.advanceKinematics(state);
      integrator.completeStep(vehicle, state, force);
    }
    benchmark::DoNotOptimize(state.x.data());
  }
  bench.SetItemsProcessed(bench.iterations() * kStepsPerIteration);
}
BENCHMARK(BM_VehicleStep)->Unit(benchmark::kMicrosecond);

// One track step at the default window (100 sleepers, 100 modes per direction) with 8 wheel
// loads: mode shapes at the 4 wheelsets, 8 rail look-ups, force assembly, Zhai kinematics,
// accelerations and window following.
void BM_TrackStep(benchmark::State& bench) {
  TrackParameters parameters;
  parameters.modes_per_direction = static_cast<int>(bench.range(0));
  parameters.sleepers_in_window = static_cast<int>(bench.range(1));
  const TrackModel track(parameters);
  const ZhaiIntegrator integrator(kTimeStep);
  const double speed = 200.0 / 3.6;
  const std::array<double, 4> offsets = {10.0, 7.5, -7.5, -10.0};
  std::array<RailLoad, 8> loads{};
  std::array<double, 4> positions{};
  ModeShapes shapes(4, track.modes());
  TrackBlock force(track_dof::kPerMode, track.modes());
  TrackState initial = track.restState(0.0);
  integrator.initialize(track, initial, TrackBlock::Zero(track_dof::kPerMode, track.modes()));
  TrackState state = initial;
  double centre = 0.0;
  double sink = 0.0;
  auto run = [&](int steps) {
    for (int i = 0; i < steps; ++i) {
      integrator.advanceKinematics(state);
      centre += speed * kTimeStep;
      track.followVehicle(state, centre);
      for (int w = 0; w < 4; ++w) positions[w] = centre + offsets[w];
      track.modeShapes(state, positions.data(), 4, shapes);
      force.setZero();
      for (int w = 0; w < 4; ++w) {
        for (int side = 0; side < 2; ++side) {
          RailLoad& load = loads[2 * w + side];
          load.rail = static_cast<RailSide>(side);
          load.x_m = positions[w];
          load.vertical_n = -50e3;
          load.lateral_n = 1e3;
          load.torsion_nm = -100.0;
          sink += track.railMotion(state, load.rail, shapes.row(w)).vertical_m;
          track.addLoad(load, shapes.row(w), force);
        }
      }
      integrator.completeStep(track, state, force);
    }
  };
  run(kStepsPerIteration);  // warm-up
  for (auto _ : bench) {
    bench.PauseTiming();
    state = initial;
    centre = 0.0;
    bench.ResumeTiming();
    run(kStepsPerIteration);
    benchmark::DoNotOptimize(sink);
  }
  bench.SetItemsProcessed(bench.iterations() * kStepsPerIteration);
}
BENCHMARK(BM_TrackStep)
    ->Args({100, 100})
    ->Args({50, 100})
    ->Args({127, 127})
    ->Unit(benchmark::kMicrosecond);

const DefaultModels& defaultModels() {
  static const DefaultModels models(VTD_SOURCE_DIR);
  return models;
}

// One wheel's contact geometry at a tread position: the tabulated fast path and the online
// search (the reference).
void BM_ContactGeometry(benchmark::State& bench) {
  const WheelRailGeometry& geometry = defaultModels().geometry;
  const ContactTable& table = defaultModels().table;
  const bool tabulated = bench.range(0) == 1;
  WheelsetPose pose;
  RailPose rail;
  rail.vertical_m = -0.5e-3;
  double sink = 0.0;
  long i = 0;
  for (auto _ : bench) {
    pose.lateral_m = 2e-3 + 1e-9 * (i++ % 1000);
    const ContactGeometry g = tabulated ? table.lookup(WheelSide::kLeft, pose, rail)
                                        : geometry.solve(WheelSide::kLeft, pose, rail);
    sink += g.vertical_gap_m;
  }
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_ContactGeometry)->Arg(1)->Arg(0)->ArgNames({"tabulated"});

// Times kStepsPerIteration steps from `warm` per iteration, resetting the state untimed.
void timeStepsFrom(benchmark::State& bench, const Simulation& simulation,
                   const SimulationState& warm, SimulationState& state) {
  for (auto _ : bench) {
    bench.PauseTiming();
    state = warm;
    bench.ResumeTiming();
    for (int i = 0; i < kStepsPerIteration; ++i) simulation.step(state);
    benchmark::DoNotOptimize(state.vehicle.x.data());
  }
  bench.SetItemsProcessed(bench.iterations() * kStepsPerIteration);
}

// The coupled step (vehicle + track + full wheel-rail interaction) of the random 200 km/h
// scenario, per coupling method (0 direct, 1 conventional, 2 wlse), with the paper's criterion.
void BM_CoupledStep(benchmark::State& bench) {
  static const char* const methods[] = {"direct", "conventional", "wlse"};
  const std::string path =
      std::string(VTD_SOURCE_DIR) + "/config/scenarios/paper_random_200kmh_short.yaml";
  static const LoadedScenario loaded = loadScenarioAndModels(path);
  const ScenarioModels& models = *loaded.models;
  const Scenario scenario =
      loadScenario(path, {std::string("solver.method=") + methods[bench.range(0)]});
  const Simulation simulation(models, scenario);
  SimulationState state = simulation.initialState();
  for (int i = 0; i < 2000; ++i) simulation.step(state);  // warm-up past the start
  const SimulationState warm = state;
  timeStepsFrom(bench, simulation, warm, state);
  bench.counters["evaluations_per_step"] = benchmark::Counter(
      static_cast<double>(state.total_evaluations - warm.total_evaluations) / kStepsPerIteration);
}
BENCHMARK(BM_CoupledStep)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgNames({"method"})
    ->Unit(benchmark::kMicrosecond);

// The direct coupled step on the full random 200 km/h scenario after its 50 m lead-in, at full
// irregularity: the wheels often sit in the table's jump cells there, where the look-up falls
// back to the online search. Warms up for 1.5 s of simulated time (about 5 s of wall time).
void BM_CoupledStepIrregular(benchmark::State& bench) {
  const std::string path =
      std::string(VTD_SOURCE_DIR) + "/config/scenarios/paper_random_200kmh.yaml";
  static const LoadedScenario loaded = loadScenarioAndModels(path);
  const ScenarioModels& models = *loaded.models;
  const Scenario scenario = loadScenario(path, {"solver.method=direct"});
  const Simulation simulation(models, scenario);
  SimulationState state = simulation.initialState();
  for (int i = 0; i < 150000; ++i) simulation.step(state);
  const SimulationState warm = state;
  timeStepsFrom(bench, simulation, warm, state);
}
BENCHMARK(BM_CoupledStepIrregular)->Unit(benchmark::kMicrosecond);

// The hand-off of one empty job to a team of two (solver.threads = 2): what a step pays for
// sharing its contact, before any of the work.
void BM_WorkerTeamHandOff(benchmark::State& bench) {
  WorkerTeam team(2);
  std::array<int, 2> runs{};  // one slot per member
  for (auto _ : bench) {
    team.run([](void* context, int member) { ++static_cast<int*>(context)[member]; }, runs.data());
    benchmark::DoNotOptimize(runs);
  }
  bench.counters["members"] = team.size();
}
BENCHMARK(BM_WorkerTeamHandOff)->Unit(benchmark::kMicrosecond);

}  // namespace

// The constants the report's prose quotes go into the JSON's context, so that it computes them.
int main(int argc, char** argv) {
  benchmark::AddCustomContext("time_step_s", std::to_string(kTimeStep));
  benchmark::AddCustomContext("steps_per_iteration", std::to_string(kStepsPerIteration));
  benchmark::AddCustomContext("wheels", std::to_string(kWheels));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

// Google Benchmark cases for the Hertz contact ellipse; linked into the core benchmark binary
// (no BENCHMARK_MAIN here).
#include <benchmark/benchmark.h>

#include <array>

#include "vehicle_track_dynamics/core/contact/hertz_ellipse.hpp"

namespace {

using namespace vtd;

// One evaluate() call. Inputs cycle through 64 tread and flange geometries and loads, so the
// compiler cannot fold them and the table is read at scattered intervals.
void BM_HertzEllipseEvaluate(benchmark::State& bench) {
  const HertzEllipseSolver solver;
  const ElasticMaterial steel;
  constexpr int kCases = 64;
  std::array<ContactCurvatures, kCases> curvatures{};
  std::array<double, kCases> normal_forces_n{};
  for (int i = 0; i < kCases; ++i) {
    curvatures[i].wheel_longitudinal_per_m = 1.0 / (0.40 + 0.002 * i);
    curvatures[i].wheel_lateral_per_m = i % 4 == 3 ? -1.0 / 0.02 : 0.0;  // flange root
    curvatures[i].rail_lateral_per_m = i % 4 == 3 ? 1.0 / 0.013 : 1.0 / (0.05 + 0.01 * i);
    normal_forces_n[i] = 20e3 + 1.5e3 * i;
  }
  int i = 0;
  for (auto _ : bench) {
    HertzContact contact = solver.evaluate(curvatures[i], normal_forces_n[i], steel, steel);
    benchmark::DoNotOptimize(contact);
    i = (i + 1) % kCases;
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_HertzEllipseEvaluate);

// Building the table (257 nodes, direct solution by bisection at three points per node).
void BM_HertzEllipseSolverConstruction(benchmark::State& bench) {
  for (auto _ : bench) {
    HertzEllipseSolver solver;
    benchmark::DoNotOptimize(solver);
  }
}
BENCHMARK(BM_HertzEllipseSolverConstruction)->Unit(benchmark::kMicrosecond);

}  // namespace

// Google Benchmark cases for FASTSIM: one contact evaluation per iteration, at the default grid
// and at the grids of the convergence study, for three creepage levels of one wheel-rail
// contact (CONTACT's fastsim.inp ellipse: a = 8 mm, b = 4 mm, N = 82 kN, mu = 0.3). The
// creepages are cycled over 16 nearby values so that branch prediction does not learn one call.
#include <benchmark/benchmark.h>

#include <array>

#include "vehicle_track_dynamics/core/contact/fastsim.hpp"

namespace {

using namespace vtd;

constexpr double kNormalForceN = 82e3;
constexpr double kFriction = 0.3;
const ContactEllipse kEllipse{8e-3, 4e-3};

// Level 0: mostly adhesion, tangent-track creepage (u about 0.1); 1: CONTACT's test vector
// (lateral creepage and spin, about half the patch slipping); 2: saturated (xi = 0.01).
Creepages creepagesAtLevel(int level) {
  switch (level) {
    case 0:
      return {2e-4, 1e-4, 0.05};
    case 1:
      return {0.0, -6.25e-4, 0.625};
    default:
      return {1e-2, 2e-3, 0.625};
  }
}

void runFastsim(benchmark::State& bench, const FastsimSettings& settings, int level) {
  const Fastsim fastsim(settings);
  const Flexibilities flexibilities = kalkerFlexibilities(kEllipse, 82e9, 0.28);
  std::array<Creepages, 16> creepages;
  for (size_t k = 0; k < creepages.size(); ++k) {
    const double factor = 0.9 + 0.0125 * k;
    const Creepages base = creepagesAtLevel(level);
    creepages[k] = {factor * base.longitudinal, factor * base.lateral, factor * base.spin_per_m};
  }
  size_t k = 0;
  for (auto _ : bench) {
    const CreepForces forces =
        fastsim.evaluate(kEllipse, kNormalForceN, creepages[k], kFriction, flexibilities);
    benchmark::DoNotOptimize(forces);
    k = (k + 1) % creepages.size();
  }
  bench.SetItemsProcessed(bench.iterations());
}

// One evaluation at the default grid and bound; argument: creepage level.
void BM_FastsimDefault(benchmark::State& bench) {
  runFastsim(bench, FastsimSettings{}, static_cast<int>(bench.range(0)));
}
BENCHMARK(BM_FastsimDefault)->DenseRange(0, 2)->Unit(benchmark::kNanosecond);

// One evaluation per grid of the convergence study (cells along x, strips, slip update:
// 1 Moebius, 0 Kalker's projection), parabolic bound, test-vector creepage.
void BM_FastsimGrid(benchmark::State& bench) {
  FastsimSettings settings;
  settings.longitudinal_cells = static_cast<int>(bench.range(0));
  settings.lateral_strips = static_cast<int>(bench.range(1));
  settings.bound = TractionBound::kParabolic;
  settings.slip_update = bench.range(2) != 0 ? SlipUpdate::kMoebius : SlipUpdate::kProjection;
  runFastsim(bench, settings, 1);
}
BENCHMARK(BM_FastsimGrid)
    ->Args({8, 8, 1})
    ->Args({10, 6, 1})
    ->Args({10, 8, 1})
    ->Args({10, 8, 0})
    ->Args({12, 8, 1})
    ->Args({14, 8, 1})
    ->Args({16, 12, 1})
    ->Args({20, 20, 1})
    ->Args({40, 40, 1})
    ->Args({200, 200, 1})
    ->Unit(benchmark::kNanosecond);

// Kalker's flexibilities from G and nu on every call (table interpolation) at the default grid.
void BM_FastsimWithKalkerFlexibilities(benchmark::State& bench) {
  const Fastsim fastsim;
  const Creepages creepages = creepagesAtLevel(1);
  for (auto _ : bench) {
    benchmark::DoNotOptimize(
        fastsim.evaluate(kEllipse, kNormalForceN, creepages, kFriction, 82e9, 0.28));
  }
}
BENCHMARK(BM_FastsimWithKalkerFlexibilities)->Unit(benchmark::kNanosecond);

}  // namespace

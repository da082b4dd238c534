// Google Benchmark cases for the track irregularity; linked into the core benchmark binary
// (no BENCHMARK_MAIN here).
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <string>

#include "vehicle_track_dynamics/core/track/track_irregularity.hpp"

namespace {

using namespace vtd;

// at() along the hot-loop pattern: four wheelsets 2.5 m apart advancing by V dt = 0.56 mm
// (200 km/h, dt = 1e-5 s) per step. Arg 0: periodic form, 1: German low interference 1..80 m
// sample of 20 km (524 291 nodes, 16.8 MB).
void BM_TrackIrregularityAt(benchmark::State& bench) {
  const TrackIrregularity irregularity =
      bench.range(0) == 0 ? TrackIrregularity::periodic(0.01, -0.01, 50.0, 0.0)
                          : TrackIrregularity::fromSpectrum(Spectrum::kGermanLowInterference, 1.0,
                                                            80.0, 20000.0, 1);
  long n = 0;
  for (auto _ : bench) {
    const double x = 20.0 + (n >> 2) * 5.56e-4 + 2.5 * (n & 3);
    IrregularitySample s = irregularity.at(x);
    benchmark::DoNotOptimize(s);
    ++n;
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_TrackIrregularityAt)->Arg(0)->Arg(1);

// at() at positions scattered over the 20 km sample: the cost with a cache miss per call.
void BM_TrackIrregularityAtScattered(benchmark::State& bench) {
  const TrackIrregularity irregularity =
      TrackIrregularity::fromSpectrum(Spectrum::kGermanLowInterference, 1.0, 80.0, 20000.0, 1);
  std::uint64_t state = 12345;
  for (auto _ : bench) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const double x = 20000.0 * static_cast<double>(state >> 11) * 0x1.0p-53;
    IrregularitySample s = irregularity.at(x);
    benchmark::DoNotOptimize(s);
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_TrackIrregularityAtScattered);

// One time step's atWheels() (4 wheelsets, 8 wheels) on the 20 km sample.
void BM_TrackIrregularityAtWheels(benchmark::State& bench) {
  const TrackIrregularity irregularity =
      TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, 20000.0, 1);
  std::array<RailIrregularity, 8> wheels;
  double x0 = 20.0;
  for (auto _ : bench) {
    const std::array<double, 4> x{x0 + 17.5, x0 + 15.0, x0 + 2.5, x0};
    irregularity.atWheels(x.data(), 4, 55.6, wheels.data());
    benchmark::DoNotOptimize(wheels);
    x0 += 5.56e-4;
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_TrackIrregularityAtWheels);

// Synthesis of a 20 km sample, 1..80 m (2^19 intervals, four inverse FFTs).
void BM_TrackIrregularityFromSpectrum(benchmark::State& bench) {
  for (auto _ : bench) {
    TrackIrregularity irregularity =
        TrackIrregularity::fromSpectrum(Spectrum::kGermanLowInterference, 1.0, 80.0, 20000.0, 1);
    benchmark::DoNotOptimize(irregularity);
  }
}
BENCHMARK(BM_TrackIrregularityFromSpectrum)->Unit(benchmark::kMillisecond);

}  // namespace

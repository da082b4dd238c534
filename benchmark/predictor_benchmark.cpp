// Google Benchmark cases for the WLSE force predictor and the coupling-iteration driver; linked
// into the core benchmark binary (no BENCHMARK_MAIN here).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>

#include "vehicle_track_dynamics/core/coupling/coupling_iteration.hpp"
#include "vehicle_track_dynamics/core/coupling/force_predictor.hpp"

namespace {

using namespace vtd;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSamples = 4096;

// A wheel load with two harmonics at dt = 1e-5 s, so that the fit stays in its normal regime.
std::array<double, kSamples> wheelLoad() {
  std::array<double, kSamples> signal{};
  for (int n = 0; n < kSamples; ++n) {
    const double t = n * 1e-5;
    signal[n] = 5e4 + 2e3 * std::sin(2 * kPi * 5.6 * t) + 4e3 * std::sin(2 * kPi * 68 * t + 1.0);
  }
  return signal;
}

// One channel, one time step: predict() and update() (rank-one update, LDL^T, leverage).
void BM_ForcePredictorStep(benchmark::State& bench) {
  PredictorSettings settings;
  settings.order = static_cast<int>(bench.range(0));
  ForcePredictor predictor(settings);
  const std::array<double, kSamples> signal = wheelLoad();
  for (int n = 0; n < kSamples; ++n) predictor.update(signal[n]);  // warm-up: fitted
  int n = 0;
  for (auto _ : bench) {
    benchmark::DoNotOptimize(predictor.predict());
    predictor.update(signal[n]);
    n = (n + 1) % kSamples;
  }
  bench.SetItemsProcessed(bench.iterations());
}
BENCHMARK(BM_ForcePredictorStep)->DenseRange(1, 6)->Arg(8);

// The solver's use: Q and P of eight wheels, predictAll and updateAll once per time step.
// Items are channel updates, so the items/s rate gives the time per channel.
void BM_ForcePredictorBank16(benchmark::State& bench) {
  constexpr std::size_t kChannels = 16;
  ForcePredictorBank<kChannels> bank;
  const std::array<double, kSamples> signal = wheelLoad();
  std::array<double, kChannels> converged{}, predicted{};
  auto fill = [&](int n) {
    for (std::size_t i = 0; i < kChannels; ++i) {
      converged[i] = (i % 2 == 0 ? 0.1 : 1.0) * signal[(n + 97 * i) % kSamples];
    }
  };
  for (int n = 0; n < kSamples; ++n) {
    fill(n);
    bank.updateAll(converged);
  }
  int n = 0;
  for (auto _ : bench) {
    bank.predictAll(predicted);
    benchmark::DoNotOptimize(predicted.data());
    fill(n);
    bank.updateAll(converged);
    n = (n + 1) % kSamples;
  }
  bench.SetItemsProcessed(bench.iterations() * kChannels);
}
BENCHMARK(BM_ForcePredictorBank16);

// The driver on 16 channels with a cheap linear contraction (slope 0.5, eta = 0.3): the cost of
// relaxation and residual per force evaluation, without a contact model. Items are evaluations.
void BM_CouplingIterate16(benchmark::State& bench) {
  constexpr std::size_t kChannels = 16;
  const CouplingIteration iteration{CouplingSettings{}};
  std::array<double, kChannels> start{};
  for (std::size_t i = 0; i < kChannels; ++i) start[i] = 5e4 + 10.0 * i;
  long evaluations = 0;
  for (auto _ : bench) {
    const CouplingResult<kChannels> result = iteration.iterate(
        start,
        [](const std::array<double, kChannels>& forces) {
          std::array<double, kChannels> corrected;
          for (std::size_t i = 0; i < kChannels; ++i) corrected[i] = 0.5 * forces[i] + 2.5e4;
          return corrected;
        },
        0.0, 0);
    benchmark::DoNotOptimize(result.forces.data());
    evaluations += result.evaluations;
  }
  bench.SetItemsProcessed(evaluations);
}
BENCHMARK(BM_CouplingIterate16);

}  // namespace

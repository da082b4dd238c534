// WLSE force predictor (paper Sec. 4). Covered: the start at the last value; exact prediction of
// a ramp and, after a few steps, of a sinusoid on a static load; agreement with the paper's
// covariance recursion (35)-(36) and with a batch solution of (33); the order study behind the
// default M = 3; no wind-up over 3 million steps of a nearly constant load; scale invariance;
// robustness to force jumps; rejection of bad settings and forces; the 16-channel bank without
// heap allocation. Tolerances are stated at each check.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/coupling/force_predictor.hpp"
#ifdef VTD_SOURCE_DIR
#include "vehicle_track_dynamics/core/coupling/simulation.hpp"
#include "vehicle_track_dynamics/validation/default_models.hpp"
#endif

// Heap allocations are counted by the interposed malloc of allocation_counter.hpp.
#include "allocation_counter.hpp"

namespace vtd {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTimeStep = 1e-5;  // the paper's 0.01 ms
// The coupling tolerance in force: eps = 1e-5 of a 50 kN wheel load. A prediction within it
// lets Step 6 accept the start without iterating.
constexpr double kForceTolerance = 0.5;

std::string significant(double value) {
  std::ostringstream text;
  text << std::setprecision(3) << value;
  return text.str();
}

PredictorSettings withOrder(int order) {
  PredictorSettings settings;
  settings.order = order;
  return settings;
}

struct ErrorStatistics {
  double rms = 0.0;
  double max = 0.0;
  double within_tolerance = 0.0;  ///< share of steps with |error| <= kForceTolerance
};

// Runs a predictor over the signal; statistics of predict() - signal from step `from` on.
ErrorStatistics predictionErrors(ForcePredictor predictor, const std::vector<double>& signal,
                                 std::size_t from) {
  double sum_squares = 0.0;
  ErrorStatistics statistics;
  long count = 0, within = 0;
  for (std::size_t n = 0; n < signal.size(); ++n) {
    const double error = predictor.predict() - signal[n];
    if (n >= from) {
      sum_squares += error * error;
      statistics.max = std::max(statistics.max, std::abs(error));
      ++count;
      if (std::abs(error) <= kForceTolerance) ++within;
    }
    predictor.update(signal[n]);
  }
  statistics.rms = std::sqrt(sum_squares / count);
  statistics.within_tolerance = double(within) / count;
  return statistics;
}

// 50 kN + 5 kN sin(2 pi 5 Hz t), sampled at the paper's time step.
std::vector<double> sinusoidOnStaticLoad(std::size_t steps) {
  std::vector<double> signal(steps);
  for (std::size_t n = 0; n < steps; ++n) {
    signal[n] = 5e4 + 5e3 * std::sin(2 * kPi * 5.0 * n * kTimeStep);
  }
  return signal;
}

// Static wheel load with the responses an irregular track excites: car body bounce (1.1 Hz),
// a 10 m irregularity at 200 km/h (5.6 Hz), the P2 resonance (68 Hz), sleeper passing (102 Hz)
// and 1e-6 N of contact-model round-off. With jumps, a 150 N step every 10 ms models contact
// events (flange contact, a jump of the contact point).
std::vector<double> wheelLoadLikeSignal(std::size_t steps, bool with_jumps) {
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> signal(steps);
  for (std::size_t n = 0; n < steps; ++n) {
    const double t = n * kTimeStep;
    signal[n] = 5e4 + 3e3 * std::sin(2 * kPi * 1.1 * t) + 2e3 * std::sin(2 * kPi * 5.6 * t + 0.3) +
                4e3 * std::sin(2 * kPi * 68 * t + 1.0) + 3e2 * std::sin(2 * kPi * 102 * t + 2.0) +
                1e-6 * noise(random);
    if (with_jumps) signal[n] += 150.0 * std::floor(t / 0.01);
  }
  return signal;
}

TEST(ForcePredictor, StartsWithTheLastValue) {
  for (int order = 1; order <= kMaxPredictorOrder; ++order) {
    ForcePredictor predictor(withOrder(order));
    EXPECT_EQ(predictor.predict(), 0.0) << "no history yet";
    const std::array<double, kMaxPredictorOrder> start = predictor.coefficients();
    EXPECT_EQ(start[0], 1.0);  // a_2 = {1, 0, ..., 0}
    for (int j = 1; j < kMaxPredictorOrder; ++j) EXPECT_EQ(start[j], 0.0);
    // Until M + 1 forces are known (M past ones and a target) nothing is fitted: exactly the
    // last value.
    const double forces[] = {48e3, 51e3, 47.5e3, 52e3, 49e3, 50.5e3, 46e3, 53e3, 50e3};
    for (int n = 0; n <= order; ++n) {
      predictor.update(forces[n]);
      if (n < order) {
        EXPECT_EQ(predictor.predict(), forces[n]) << "order " << order << ", after " << n + 1;
      }
      EXPECT_EQ(predictor.samples(), n + 1);
    }
    EXPECT_FALSE(predictor.fitted()) << "one fitted equation cannot support M coefficients";
  }
}

TEST(ForcePredictor, PredictsARampExactly) {
  // Q_n = 2 Q_{n-1} - Q_{n-2} holds for any ramp, so M >= 2 predicts it to round-off: 1e-12 of
  // the force (7.5e-8 N at 75 kN; the ridge and the conditioning leave 1e-8 N). M = 1 (a single
  // gain on Q_{n-1}) cannot.
  for (int order = 1; order <= 6; ++order) {
    ForcePredictor predictor(withOrder(order));
    double worst = 0.0;
    for (int n = 0; n < 2000; ++n) {
      const double force = 5e4 + 12.5 * n;
      if (n >= 50) worst = std::max(worst, std::abs(predictor.predict() - force));
      predictor.update(force);
    }
    if (order >= 2) {
      EXPECT_LT(worst, 1e-12 * 7.5e4) << "order " << order;
      EXPECT_TRUE(predictor.fitted());
    } else {
      EXPECT_GT(worst, 1e-3);
    }
    RecordProperty("ramp_error_order_" + std::to_string(order), significant(worst));
  }
}

TEST(ForcePredictor, PredictsASinusoidOnTheStaticLoad) {
  // A sinusoid about a static load satisfies an exact order-3 recurrence (roots 1, e^{+-iw});
  // M = 2 fits it locally (error ~ the third difference). Required from step 100 on: below
  // 1e-6 of the 5 kN amplitude for every M >= 2, and from step 1000 on below 1e-10 of it for
  // M >= 3. The last value misses by up to 1.6 N per step.
  const std::vector<double> signal = sinusoidOnStaticLoad(40000);
  const double amplitude = 5e3;
  for (int order = 1; order <= 6; ++order) {
    const ForcePredictor predictor(withOrder(order));
    const ErrorStatistics early = predictionErrors(predictor, signal, 100);
    const ErrorStatistics late = predictionErrors(predictor, signal, 1000);
    if (order >= 2) {
      EXPECT_LT(early.max, 1e-6 * amplitude) << "order " << order;
    }
    if (order >= 3) {
      EXPECT_LT(late.max, 1e-10 * amplitude) << "order " << order;
    }
    const std::string suffix = "_order_" + std::to_string(order);
    RecordProperty("sinusoid_max_error_from_100" + suffix, significant(early.max));
    RecordProperty("sinusoid_max_error_from_1000" + suffix, significant(late.max));
  }
  // "After a few steps": the step from which M = 3 stays below 1e-6 of the amplitude.
  ForcePredictor predictor(withOrder(3));
  int settled = 0;
  for (int n = 0; n < 1000; ++n) {
    if (std::abs(predictor.predict() - signal[n]) > 1e-6 * amplitude) settled = n + 1;
    predictor.update(signal[n]);
  }
  EXPECT_LE(settled, 50);
  RecordProperty("sinusoid_settled_after_steps", settled);
}

// The paper's Eq. (32)-(36) as printed, in raw coordinates, for M = 3, with Eq. (35) read with
// B_n Qbar_n in the numerator. It updates only once M real past forces exist, like
// ForcePredictor.
class PaperRecursion {
 public:
  explicit PaperRecursion(double xi) : xi_(xi) {}
  double predict() const { return a_.dot(history_); }
  void update(double force) {
    if (samples_ >= 3) {
      const Eigen::Vector3d gain = b_ * history_ / (xi_ + history_.dot(b_ * history_));
      a_ += gain * (force - predict());                      // Eq. (35)
      b_ = (b_ - gain * (history_.transpose() * b_)) / xi_;  // Eq. (36), zeta read as xi
    }
    history_ = Eigen::Vector3d(force, history_[0], history_[1]);
    ++samples_;
  }
  const Eigen::Vector3d& coefficients() const { return a_; }

 private:
  double xi_;
  Eigen::Vector3d a_ = Eigen::Vector3d::UnitX();     // a_2 = {1, 0, 0}
  Eigen::Matrix3d b_ = Eigen::Matrix3d::Identity();  // B_2 = I
  Eigen::Vector3d history_ = Eigen::Vector3d::Zero();
  int samples_ = 0;
};

TEST(ForcePredictor, MatchesThePaperRecursionAndBatchLeastSquares) {
  // A persistently exciting, well-scaled signal (AR(2) with unit innovations), where Eq. (35)-
  // (36) are numerically sound. Without robust weights both must reach the minimiser of Eq.
  // (33); they differ only by their priors (B_2 = I, forgotten as xi^n: 2e-9 after 2000 steps,
  // 1e-13 after 3000; here a 1e-12 ridge). Tolerance 1e-8 on the coefficients and, from step
  // 2000, on the predictions (signal RMS about 3).
  constexpr int kOrder = 3;
  constexpr double kXi = 0.99;
  constexpr int kSteps = 3000;
  std::mt19937_64 random(3);
  std::normal_distribution<double> innovation(0.0, 1.0);
  std::vector<double> signal(kSteps);
  for (int n = 0; n < kSteps; ++n) {
    signal[n] = innovation(random) + (n >= 1 ? 1.6 * signal[n - 1] : 0.0) -
                (n >= 2 ? 0.8 * signal[n - 2] : 0.0);
  }
  PredictorSettings settings = withOrder(kOrder);
  settings.robust_weights = false;
  ForcePredictor predictor(settings);
  PaperRecursion paper(kXi);
  double worst_prediction = 0.0;
  for (int n = 0; n < kSteps; ++n) {
    if (n >= 2000)
      worst_prediction =
          std::max(worst_prediction, std::abs(predictor.predict() - paper.predict()));
    predictor.update(signal[n]);
    paper.update(signal[n]);
  }
  const std::array<double, kMaxPredictorOrder> coefficients = predictor.coefficients();
  // Batch weighted least squares of Eq. (33) over the fitted equations n = M .. end, by the
  // normal equations (condition number about 100 for this signal).
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  for (int n = kOrder; n < kSteps; ++n) {
    const double weight = std::pow(kXi, kSteps - 1 - n);
    const Eigen::Vector3d past(signal[n - 1], signal[n - 2], signal[n - 3]);
    normal += weight * past * past.transpose();
    right += weight * signal[n] * past;
  }
  const Eigen::Vector3d batch = normal.fullPivLu().solve(right);
  for (int k = 0; k < kOrder; ++k) {
    EXPECT_NEAR(coefficients[k], paper.coefficients()[k], 1e-8) << "a_" << k;
    EXPECT_NEAR(coefficients[k], batch[k], 1e-8) << "a_" << k;
  }
  EXPECT_NEAR(coefficients[0], 1.6, 0.15);  // near the generating AR(2) coefficients
  EXPECT_NEAR(coefficients[1], -0.8, 0.15);
  EXPECT_LT(worst_prediction, 1e-8);
  RecordProperty("max_prediction_difference_to_paper", significant(worst_prediction));
}

TEST(ForcePredictor, OrderStudy) {
  // Why M = 3. On the smooth wheel load (static load plus harmonics) M = 3 gains a factor of
  // 3000 over M = 2 (measured rms 1.7e-2 N and 5.2e-6 N), and M = 4-6 stay within 30 % of
  // M = 3. With contact jumps every 10 ms all M >= 2 keep 99 % of the steps within the 0.5 N
  // coupling tolerance (the last value: 5 %), and higher M only amplify the jumps' after-effects.
  const std::vector<double> smooth = wheelLoadLikeSignal(200000, false);
  const std::vector<double> jumpy = wheelLoadLikeSignal(200000, true);
  std::array<ErrorStatistics, 7> on_smooth{}, on_jumpy{};
  for (int order = 1; order <= 6; ++order) {
    on_smooth[order] = predictionErrors(ForcePredictor(withOrder(order)), smooth, 1000);
    on_jumpy[order] = predictionErrors(ForcePredictor(withOrder(order)), jumpy, 1000);
    const std::string suffix = "_order_" + std::to_string(order);
    RecordProperty("smooth_rms_n" + suffix, significant(on_smooth[order].rms));
    RecordProperty("jumps_rms_n" + suffix, significant(on_jumpy[order].rms));
    RecordProperty("jumps_within_tolerance" + suffix,
                   significant(on_jumpy[order].within_tolerance));
  }
  EXPECT_GT(on_smooth[1].rms, 1.0);                        // one gain on Q_{n-1}: several N
  EXPECT_LT(on_smooth[3].rms, on_smooth[2].rms / 1000.0);  // the order-3 recurrence
  EXPECT_LT(on_smooth[3].rms, 1e-5);                       // 10x the round-off put in
  for (int order = 4; order <= 6; ++order) {
    EXPECT_GT(on_smooth[order].rms, 0.5 * on_smooth[3].rms) << "order " << order;
  }
  EXPECT_LT(on_jumpy[1].within_tolerance, 0.1);
  for (int order = 2; order <= 6; ++order) {
    EXPECT_GT(on_jumpy[order].within_tolerance, 0.99) << "order " << order;
    // A jump is never predicted; the error stays at the jump itself (150 N), not beyond.
    EXPECT_LT(on_jumpy[order].max, 155.0) << "order " << order;
  }
}

TEST(ForcePredictor, NoWindUpOnANearlyConstantLoad) {
  // 3 million steps (30 s) of 50 kN + 1 mN white noise: covariance RLS with xi = 0.99 would
  // grow B like xi^-n in the unexcited directions (overflow after 70 000 steps). Required:
  // every prediction finite; the rms error over the last 1e5 steps below the last value's
  // sqrt(2) sigma (an optimal fit averages the noise); the constant is kept to 1e-9 (sum of
  // a). Then a 5 kN, 5 Hz oscillation starts: no burst (error at most the last value's worst,
  // 1.6 N, plus 5 sigma), and it is learnt within 1000 steps (error below 1e-6 of the amplitude
  // plus 10 sigma of unpredictable noise).
  constexpr long kQuietSteps = 3000000;
  constexpr double kNoise = 1e-3;
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, kNoise);
  ForcePredictor predictor;
  double sum_squares = 0.0;
  bool all_finite = true;
  for (long n = 0; n < kQuietSteps; ++n) {
    const double force = 5e4 + noise(random);
    const double predicted = predictor.predict();
    all_finite = all_finite && std::isfinite(predicted);
    if (n >= kQuietSteps - 100000) sum_squares += (predicted - force) * (predicted - force);
    predictor.update(force);
  }
  EXPECT_TRUE(all_finite);
  const double rms = std::sqrt(sum_squares / 100000);
  EXPECT_LT(rms, std::sqrt(2.0) * kNoise);
  const std::array<double, kMaxPredictorOrder> a = predictor.coefficients();
  double sum = 0.0;
  for (const double coefficient : a) sum += coefficient;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  RecordProperty("quiet_rms_error_over_noise", significant(rms / kNoise));

  double burst = 0.0, late = 0.0, last_value_worst = 0.0, previous = 5e4;
  for (long n = 0; n < 20000; ++n) {
    const double force = 5e4 + 5e3 * std::sin(2 * kPi * 5.0 * n * kTimeStep) + noise(random);
    const double error = std::abs(predictor.predict() - force);
    burst = std::max(burst, error);
    if (n >= 1000) late = std::max(late, error);
    last_value_worst = std::max(last_value_worst, std::abs(force - previous));
    previous = force;
    predictor.update(force);
  }
  EXPECT_LE(burst, last_value_worst + 5 * kNoise);
  EXPECT_LT(late, 1e-6 * 5e3 + 10 * kNoise);  // the noise itself is not predictable
  RecordProperty("onset_max_error_n", significant(burst));
  RecordProperty("onset_late_max_error_n", significant(late));
}

TEST(ForcePredictor, ExactlyConstantAndZeroForces) {
  // A transient followed by a bit-exact constant for 2e5 steps: the unexcited information
  // decays by xi per step through the subnormal range and is flushed. The transient still
  // weighs xi^1000 = 4e-5 after 1000 steps (error below 1e-7 N required); from 3000 steps on
  // the constant must be predicted to an ulp (7e-12 N). An all-zero channel (a wheel in the
  // air) predicts 0.
  ForcePredictor predictor;
  for (int n = 0; n < 1000; ++n) predictor.update(5e4 + 5e3 * std::sin(2 * kPi * 50.0 * n * 1e-5));
  double after_1000 = 0.0, after_3000 = 0.0;
  for (int n = 0; n < 200000; ++n) {
    const double error = std::abs(predictor.predict() - 5e4);
    if (n >= 1000) after_1000 = std::max(after_1000, error);
    if (n >= 3000) after_3000 = std::max(after_3000, error);
    predictor.update(5e4);
  }
  EXPECT_LT(after_1000, 1e-7);
  EXPECT_LE(after_3000, 7.3e-12);
  RecordProperty("constant_error_after_1000_n", significant(after_1000));
  ForcePredictor airborne;
  for (int n = 0; n < 1000; ++n) airborne.update(0.0);
  EXPECT_EQ(airborne.predict(), 0.0);
  for (const double coefficient : airborne.coefficients()) EXPECT_TRUE(std::isfinite(coefficient));
}

TEST(ForcePredictor, ScaleInvariant) {
  // A 5e4 N signal and the same signal scaled by 2^-9 (98 N) give the same predictions,
  // bit for bit up to 4 ulps: ridge, floors and robust weights are relative.
  const std::vector<double> large = wheelLoadLikeSignal(20000, true);
  ForcePredictor on_large, on_small;
  for (const double force : large) {
    ASSERT_DOUBLE_EQ(on_large.predict() / 512.0, on_small.predict());
    on_large.update(force);
    on_small.update(force / 512.0);
  }
}

TEST(ForcePredictor, BoundedAfterAForceJump) {
  // The case found on the simulated lateral force: a slow drift at -222 N, then a jump of
  // +566 N. The newest history is then outside the span of the fitted data (leverage > 1), so
  // the prediction is the last value; the unguarded, unweighted fit predicted 1e5 N here.
  // Required: fitted() off at the jump, no error above 10 N after it, and the fit back to
  // 1e-3 N within 50 steps (the jump enters with a small robust weight).
  ForcePredictor predictor;
  std::vector<double> signal;
  for (int n = 0; n < 3000; ++n) signal.push_back(-330.0 + 0.036 * n + 2e-6 * n * n);
  for (int n = 0; n < 3000; ++n) signal.push_back(signal[2999] + 566.0 + 0.5 * n);
  double after = 0.0, late = 0.0;
  bool guarded = false;
  for (std::size_t n = 0; n < signal.size(); ++n) {
    const double error = std::abs(predictor.predict() - signal[n]);
    if (n > 3000) after = std::max(after, error);
    if (n > 3050) late = std::max(late, error);
    predictor.update(signal[n]);
    if (n == 3000) guarded = !predictor.fitted();
  }
  EXPECT_TRUE(guarded);
  EXPECT_LT(after, 10.0);
  EXPECT_LT(late, 1e-3);
  EXPECT_TRUE(predictor.fitted());
  RecordProperty("max_error_after_jump_n", significant(after));
}

TEST(ForcePredictor, RejectsBadSettingsAndForces) {
  auto message = [](const PredictorSettings& settings) {
    try {
      ForcePredictor predictor(settings);
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string("no exception");
  };
  PredictorSettings settings;
  settings.order = 0;
  EXPECT_EQ(message(settings),
            "1 configuration error\n  - force predictor: order = 0 is outside [1, 8]");
  settings.order = 9;
  settings.forgetting_factor = 1.5;
  EXPECT_EQ(message(settings),
            "2 configuration errors\n  - force predictor: order = 9 is outside [1, 8]\n"
            "  - force predictor: forgetting_factor = 1.5 is outside (0, 1]");
  settings = PredictorSettings{};
  settings.forgetting_factor = 0.0;
  EXPECT_EQ(message(settings),
            "1 configuration error\n  - force predictor: forgetting_factor = 0 is outside (0, 1]");
  settings.forgetting_factor = std::nan("");
  EXPECT_EQ(
      message(settings),
      "1 configuration error\n  - force predictor: forgetting_factor = nan is outside (0, 1]");
  settings = PredictorSettings{};
  settings.forgetting_factor = 1.0;  // no forgetting is valid
  EXPECT_EQ(message(settings), "no exception");

  ForcePredictor predictor;
  predictor.update(5e4);
  try {
    predictor.update(std::numeric_limits<double>::infinity());
    ADD_FAILURE() << "no exception";
  } catch (const ModelError& error) {
    EXPECT_EQ(std::string(error.what()),
              "force predictor: converged force inf N at sample 1 is not finite");
  }
}

TEST(ForcePredictor, ResetRestoresTheStart) {
  ForcePredictor predictor;
  const std::vector<double> signal = sinusoidOnStaticLoad(500);
  for (const double force : signal) predictor.update(force);
  ASSERT_TRUE(predictor.fitted());
  predictor.reset();
  EXPECT_EQ(predictor.samples(), 0);
  EXPECT_FALSE(predictor.fitted());
  EXPECT_EQ(predictor.predict(), 0.0);
  EXPECT_EQ(predictor.coefficients()[0], 1.0);
  // Same results as a fresh predictor.
  ForcePredictor fresh;
  for (const double force : signal) {
    ASSERT_EQ(predictor.predict(), fresh.predict());
    predictor.update(force);
    fresh.update(force);
  }
}

TEST(ForcePredictorBank, SixteenChannelsWithoutHeapAllocation) {
  // Q and P of eight wheels: the bank equals 16 independent predictors, and a step (predict,
  // update) allocates nothing.
  constexpr std::size_t kChannels = 16;
  ForcePredictorBank<kChannels> bank;
  std::array<ForcePredictor, kChannels> single;
  std::array<double, kChannels> converged{}, predicted{};
  auto force = [](std::size_t channel, int n) {
    const double load = channel % 2 == 0 ? 5e3 : 5e4;  // Q small, P near the static load
    return load * (1.0 + 0.1 * std::sin(2 * kPi * (3.0 + channel) * n * kTimeStep));
  };
  allocations = 0;
  counting = true;
  for (int n = 0; n < 2000; ++n) {
    bank.predictAll(predicted);
    for (std::size_t i = 0; i < kChannels; ++i) {
      if (predicted[i] != single[i].predict()) ADD_FAILURE() << "channel " << i << " step " << n;
      converged[i] = force(i, n);
      single[i].update(converged[i]);
    }
    bank.updateAll(converged);
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(bank.size(), kChannels);
  EXPECT_EQ(bank.channel(3).samples(), 2000);
}

#ifdef VTD_SOURCE_DIR
TEST(ForcePredictor, OnSimulatedWheelRailForces) {
  // Q and P of wheelset 1 from the smooth-track run at 200 km/h after a vertical and lateral
  // kick, 0.3 s. The forces change by up to a few newtons per step where the contact passes
  // between the tread and the flange-side patch (docs/MODEL.md 5.9). Required for each channel:
  // at least as many steps within the 0.5 N tolerance as the last value, and a worst error
  // within 10 % plus the tolerance of the last value's (no blow-up after fast changes).
  const std::string path = std::string(VTD_SOURCE_DIR) + "/config/scenarios/smooth_track.yaml";
  const LoadedScenario loaded = loadScenarioAndModels(path, {"speed_kmh=200"});
  const Scenario& scenario = loaded.scenario;
  const ScenarioModels& models = *loaded.models;
  const Simulation simulation(models, scenario);
  SimulationState state = simulation.initialState();
  state.vehicle.v(vehicle_dof::index(vehicle_dof::kCarBody, vehicle_dof::kVertical)) = 0.05;
  state.vehicle.v(vehicle_dof::index(vehicle_dof::kWheelset1, vehicle_dof::kLateral)) = 0.05;
  state.vehicle.v(vehicle_dof::index(vehicle_dof::kCarBody, vehicle_dof::kLateral)) = 0.05;
  std::array<std::vector<double>, 4> channels;  // Q left, P left, Q right, P right
  for (int n = 0; n < 30000; ++n) {
    simulation.step(state);
    channels[0].push_back(state.contacts[0].lateral_force_n());
    channels[1].push_back(state.contacts[0].vertical_force_n());
    channels[2].push_back(state.contacts[1].lateral_force_n());
    channels[3].push_back(state.contacts[1].vertical_force_n());
  }
  const char* const names[] = {"q_left", "p_left", "q_right", "p_right"};
  for (int c = 0; c < 4; ++c) {
    // The last value as a predictor: error = the step change.
    double last_max = 0.0;
    long last_within = 0;
    for (std::size_t n = 1001; n < channels[c].size(); ++n) {
      const double change = std::abs(channels[c][n] - channels[c][n - 1]);
      last_max = std::max(last_max, change);
      if (change <= kForceTolerance) ++last_within;
    }
    const double last_share = double(last_within) / (channels[c].size() - 1001);
    const ErrorStatistics wlse = predictionErrors(ForcePredictor(), channels[c], 1001);
    EXPECT_GE(wlse.within_tolerance, last_share) << names[c];
    EXPECT_LT(wlse.max, 1.1 * last_max + kForceTolerance) << names[c];
    RecordProperty(std::string(names[c]) + "_within_tolerance_wlse",
                   significant(wlse.within_tolerance));
    RecordProperty(std::string(names[c]) + "_within_tolerance_last", significant(last_share));
    RecordProperty(std::string(names[c]) + "_max_error_wlse_n", significant(wlse.max));
    RecordProperty(std::string(names[c]) + "_max_error_last_n", significant(last_max));
  }
}
#endif

}  // namespace
}  // namespace vtd

// Coupling iteration of paper Sec. 3: the relaxation arithmetic of Eq. (30)-(31) (read as
// under-relaxation), the residual of both criteria including the paper criterion's failure at a
// zero crossing, the driver's iteration count on linear maps against the contraction rate
// |1 - eta (1 - s)|, divergence with a complete message, max_iterations respected exactly,
// settings validation, and the Aitken and IQN-ILS updates against their closed forms on linear
// maps (exact after one secant, or after as many independent secants as channels).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <string>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/coupling/coupling_iteration.hpp"

namespace vtd {
namespace {

CouplingSettings settingsWith(double relaxation, ConvergenceCriterion criterion) {
  CouplingSettings settings;
  settings.relaxation = relaxation;
  settings.criterion = criterion;
  return settings;
}

// Force evaluations needed by the relaxed iteration on F -> s F + b when the residual is
// |Ftilde - F| / F_ref (kMixed with |F| < F_ref throughout). Evaluation k compares
// Ftilde = s F^{k-1} + b with F^{k-1}, so its residual is |1 - s| rho^(k-1) |e_0| / F_ref with
// rho = |1 - eta (1 - s)| and e_0 = F^0 - F*.
int expectedEvaluations(double slope, double relaxation, double initial_error, double tolerance,
                        double reference) {
  const double rate = std::abs(1.0 - relaxation * (1.0 - slope));
  const double first = std::abs(1.0 - slope) * std::abs(initial_error) / reference;
  if (first <= tolerance) return 1;
  if (rate == 0.0) return 2;  // eta = 1 / (1 - s): the first relaxed step lands on F*
  return 1 + static_cast<int>(std::ceil(std::log(tolerance / first) / std::log(rate)));
}

TEST(CouplingIteration, RelaxIsUnderRelaxationTowardsTheCorrectedForce) {
  // F += eta (Ftilde - F); every number is exact in binary.
  std::array<double, 3> current{2.0, 4.0, 8.0};
  relax<3>({10.0, -4.0, 0.0}, 0.25, current);
  EXPECT_EQ(current, (std::array<double, 3>{4.0, 2.0, 6.0}));
  relax<3>({10.0, -4.0, 0.0}, 1.0, current);  // eta = 1: plain fixed-point iteration
  EXPECT_EQ(current, (std::array<double, 3>{10.0, -4.0, 0.0}));
  relax<3>({10.0, -4.0, 0.0}, 0.5, current);  // at the fixed point nothing moves
  EXPECT_EQ(current, (std::array<double, 3>{10.0, -4.0, 0.0}));
}

TEST(CouplingIteration, PrintedEquation30ConvergesToTheStartNotToTheContact) {
  // As printed, Q^{k+1} = Q^k + eta (Q^0 - Q^k) ignores the corrected force: starting from the
  // prediction Q^0 = 40 kN it stays there although the contact model answers 50 kN. The
  // reading converges to the contact's force.
  const double start = 40e3, contact = 50e3, eta = 0.3;
  double printed = start, read = start;
  for (int k = 0; k < 200; ++k) {
    printed += eta * (start - printed);
    read += eta * (contact - read);
  }
  EXPECT_EQ(printed, start);
  EXPECT_NEAR(read, contact, 1e-9);
}

TEST(CouplingIteration, ResidualOfBothCriteria) {
  const std::array<double, 4> previous{5e4, -2e3, 10.0, 0.0};
  const std::array<double, 4> next{5e4 + 1.0, -2e3 + 0.1, 10.0 + 1e-3, 0.0};
  // Paper: |dF / F|: 2e-5, 5e-5, 1e-4 (the 10 N channel), 0 (both exactly zero).
  const Residual paper = residual(next, previous, ConvergenceCriterion::kPaperRelative, 5e4);
  EXPECT_EQ(paper.channel, 2);
  EXPECT_NEAR(paper.value, 1e-3 / (10.0 + 1e-3), 1e-15);
  // Mixed: |dF| / max(|F|, 5e4): 2e-5 (channel 0) is now the largest, 2e-6, 2e-8, 0.
  const Residual mixed = residual(next, previous, ConvergenceCriterion::kMixed, 5e4);
  EXPECT_EQ(mixed.channel, 0);
  EXPECT_NEAR(mixed.value, 1.0 / (5e4 + 1.0), 1e-18);
  // A corrected force of exactly zero after a non-zero one: infinite under the paper's
  // criterion, finite under the mixed one.
  EXPECT_EQ(channelResidual(0.0, 1e-3, ConvergenceCriterion::kPaperRelative, 5e4),
            std::numeric_limits<double>::infinity());
  EXPECT_EQ(channelResidual(0.0, 1e-3, ConvergenceCriterion::kMixed, 5e4), 1e-3 / 5e4);
  // NaN is never converged and is reported with its channel, even after an infinite one.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Residual with_nan =
      residual<3>({0.0, nan, 1.0}, {1.0, 1.0, 1.0}, ConvergenceCriterion::kPaperRelative, 5e4);
  EXPECT_EQ(with_nan.channel, 1);
  EXPECT_TRUE(std::isnan(with_nan.value));
  EXPECT_FALSE(with_nan.value <= 1e-5);
  // All equal: zero residual at channel 0.
  const Residual equal = residual<2>({3.0, 4.0}, {3.0, 4.0}, ConvergenceCriterion::kMixed, 5e4);
  EXPECT_EQ(equal.value, 0.0);
  EXPECT_EQ(equal.channel, 0);
}

TEST(CouplingIteration, LinearContractionConvergesAtTheTheoreticalRate) {
  // F -> s F + b has the fixed point F* = b / (1 - s); relaxed, the error contracts by
  // rho = |1 - eta (1 - s)| per evaluation. The count must equal expectedEvaluations exactly
  // (kMixed with |F| < F_ref, so the residual is |dF| / F_ref), and the result must lie within
  // |s| / |1 - s| eps F_ref of F*.
  struct Case {
    double slope, relaxation;
  };
  const Case cases[] = {{0.5, 0.3},  {0.5, 1.0},  {-0.8, 0.3}, {-0.8, 0.55}, {0.9, 0.3},
                        {-3.0, 0.3}, {-1.0, 0.5}, {0.0, 1.0},  {0.2, 0.7}};
  const double b = 4e3, start = 1e4;  // every iterate stays below F_ref = 5e4
  for (std::size_t i = 0; i < std::size(cases); ++i) {
    const Case& c = cases[i];
    CouplingSettings settings = settingsWith(c.relaxation, ConvergenceCriterion::kMixed);
    settings.max_iterations = 1000;
    const CouplingIteration iteration(settings);
    const double fixed_point = b / (1.0 - c.slope);
    const CouplingResult<1> result = iteration.iterate<1>(
        {start},
        [&](const std::array<double, 1>& f) { return std::array<double, 1>{c.slope * f[0] + b}; },
        0.0, 0);
    const int expected = expectedEvaluations(c.slope, c.relaxation, start - fixed_point,
                                             settings.tolerance, settings.reference_force_n);
    EXPECT_EQ(result.evaluations, expected) << "s = " << c.slope << ", eta = " << c.relaxation;
    RecordProperty("evaluations_case_" + std::to_string(i), result.evaluations);
    EXPECT_LE(result.residual.value, settings.tolerance);
    EXPECT_LE(std::abs(result.forces[0] - fixed_point),
              std::abs(c.slope) / std::abs(1.0 - c.slope) * settings.tolerance *
                      settings.reference_force_n +
                  1e-9);
  }
  // The optimal relaxation 1 / (1 - s) converges in two evaluations even for s = -3, where
  // eta = 1 diverges (rho = 3); F* = b / 4.
  const CouplingIteration optimal(settingsWith(0.25, ConvergenceCriterion::kMixed));
  const CouplingResult<1> two = optimal.iterate<1>(
      {start},
      [&](const std::array<double, 1>& f) { return std::array<double, 1>{-3.0 * f[0] + b}; }, 0.0,
      0);
  EXPECT_EQ(two.evaluations, 2);
}

TEST(CouplingIteration, CoupledMapConvergesAtTheSlowestModesRate) {
  // Two channels coupled by a symmetric A with eigenvalues 0.6 and -0.9 (vertical and lateral
  // forces through the wheelset): with eta = 0.3 the modes contract by 0.88 and 0.43, so the
  // count follows the slow mode, within one evaluation.
  const double c = std::cos(0.4), s = std::sin(0.4);
  const double l1 = 0.6, l2 = -0.9;
  const double a11 = l1 * c * c + l2 * s * s, a22 = l1 * s * s + l2 * c * c;
  const double a12 = (l1 - l2) * c * s;
  const std::array<double, 2> b{2e4, 1e3};
  const CouplingIteration iteration(settingsWith(0.3, ConvergenceCriterion::kMixed));
  const CouplingResult<2> result = iteration.iterate<2>(
      {4e4, 0.0},
      [&](const std::array<double, 2>& f) {
        return std::array<double, 2>{a11 * f[0] + a12 * f[1] + b[0],
                                     a12 * f[0] + a22 * f[1] + b[1]};
      },
      0.0, 0);
  // Fixed point of (I - A) F = b.
  const double det = (1 - a11) * (1 - a22) - a12 * a12;
  const std::array<double, 2> fixed{((1 - a22) * b[0] + a12 * b[1]) / det,
                                    ((1 - a11) * b[1] + a12 * b[0]) / det};
  // Error of the start along the slow eigenvector (c, s).
  const double slow_error = c * (4e4 - fixed[0]) + s * (0.0 - fixed[1]);
  const int expected = expectedEvaluations(l1, 0.3, slow_error, 1e-5, 5e4);
  EXPECT_NEAR(result.evaluations, expected, 1);
  EXPECT_NEAR(result.forces[0], fixed[0], 1.0);
  EXPECT_NEAR(result.forces[1], fixed[1], 1.0);
}

TEST(CouplingIteration, PaperCriterionNeverConvergesAtAZeroCrossing) {
  // Channel 0 is a wheel load near 50 kN, channel 1 a lateral force crossing zero
  // (fixed point 1e-9 N). The contact model's answer carries round-off of 50 kN-scale
  // quantities (2e-11 N, alternating): then |dF / F| stays near 0.02 at the lateral force for
  // ever, far above eps = 1e-5. The mixed criterion converges on both channels in the count
  // the wheel load's contraction predicts.
  int calls = 0;
  auto contact = [&calls](const std::array<double, 2>& f) {
    const double round_off = (++calls % 2 == 0 ? 1.0 : -1.0) * 2e-11;
    return std::array<double, 2>{0.5 * f[0] + 2.5e4, 0.5 * f[1] + 5e-10 + round_off};
  };
  const std::array<double, 2> start{5e4 + 40.0, 3.0};
  CouplingSettings paper = settingsWith(0.3, ConvergenceCriterion::kPaperRelative);
  paper.max_iterations = 500;
  try {
    CouplingIteration(paper).iterate(start, contact, 1.25, 125000);
    ADD_FAILURE() << "the paper criterion converged";
  } catch (const ConvergenceError& error) {
    EXPECT_EQ(error.channel(), 1);
    EXPECT_EQ(error.evaluations(), 500);
    EXPECT_GT(error.residual(), 1e-3);
  }
  calls = 0;
  const CouplingResult<2> mixed = CouplingIteration(settingsWith(0.3, ConvergenceCriterion::kMixed))
                                      .iterate(start, contact, 1.25, 125000);
  EXPECT_EQ(mixed.evaluations, expectedEvaluations(0.5, 0.3, 40.0, 1e-5, 5e4));
  EXPECT_NEAR(mixed.forces[0], 5e4, 1e-5 * 5e4);
  EXPECT_NEAR(mixed.forces[1], 1e-9, 1e-5 * 5e4);
  RecordProperty("mixed_evaluations", mixed.evaluations);
}

TEST(CouplingIteration, DivergentMapThrowsWithTimeStepResidualAndTolerance) {
  // s = -3 with eta = 1: rho = 3, the force oscillates with growing amplitude.
  const CouplingIteration iteration(settingsWith(1.0, ConvergenceCriterion::kMixed));
  auto divergent = [](const std::array<double, 2>& f) {
    return std::array<double, 2>{f[0], -3.0 * f[1] + 4e3};
  };
  try {
    iteration.iterate<2>({5e4, 900.0}, divergent, 0.25, 25000);
    ADD_FAILURE() << "no exception";
  } catch (const ConvergenceError& error) {
    EXPECT_EQ(error.time_s(), 0.25);
    EXPECT_EQ(error.step(), 25000);
    EXPECT_EQ(error.evaluations(), 100);
    EXPECT_EQ(error.channel(), 1);
    EXPECT_EQ(error.tolerance(), 1e-5);
    // Relative to the growing |Ftilde| = 3 |F| the change tends to 4 |F|: residual 4/3.
    EXPECT_NEAR(error.residual(), 4.0 / 3.0, 1e-9);
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("coupling iteration did not converge at t = 0.25 s (step 25000): "
                            "after 100 force evaluations the residual is ",
                            0),
              0u)
        << message;
    EXPECT_NE(message.find(" at channel 1, above the tolerance 1e-05 (mixed criterion)"),
              std::string::npos)
        << message;
  }
  // The exception is a vtd::Error, so front ends report it with the others.
  EXPECT_THROW(iteration.iterate<2>({5e4, 900.0}, divergent, 0.25, 25000), Error);
}

TEST(CouplingIteration, MaxIterationsIsRespectedExactly) {
  // s = 0.5, eta = 0.3 needs `needed` evaluations; max_iterations = needed passes, needed - 1
  // throws after exactly needed - 1 calls. A start at the fixed point needs one evaluation
  // (the paper's Step 6 accepting the prediction).
  const auto halfway = [](int& calls) {
    return [&calls](const std::array<double, 1>& f) {
      ++calls;
      return std::array<double, 1>{0.5 * f[0] + 1e4};
    };
  };
  int calls = 0;
  CouplingSettings settings = settingsWith(0.3, ConvergenceCriterion::kMixed);
  settings.max_iterations = 1000;
  const int needed =
      CouplingIteration(settings).iterate<1>({0.0}, halfway(calls), 0.0, 0).evaluations;
  EXPECT_EQ(calls, needed);
  EXPECT_EQ(needed, expectedEvaluations(0.5, 0.3, -2e4, 1e-5, 5e4));
  settings.max_iterations = needed;
  calls = 0;
  EXPECT_EQ(CouplingIteration(settings).iterate<1>({0.0}, halfway(calls), 0.0, 0).evaluations,
            needed);
  settings.max_iterations = needed - 1;
  calls = 0;
  EXPECT_THROW(CouplingIteration(settings).iterate<1>({0.0}, halfway(calls), 0.0, 0),
               ConvergenceError);
  EXPECT_EQ(calls, needed - 1);
  settings.max_iterations = 1;
  calls = 0;
  const CouplingResult<1> at_once =
      CouplingIteration(settings).iterate<1>({2e4}, halfway(calls), 0.0, 0);
  EXPECT_EQ(at_once.evaluations, 1);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(at_once.forces[0], 2e4);
}

TEST(CouplingIteration, SettingsAreValidated) {
  EXPECT_NO_THROW(CouplingSettings{}.validate());
  CouplingSettings settings;
  settings.relaxation = 0.0;
  settings.tolerance = -1e-5;
  settings.max_iterations = 0;
  settings.reference_force_n = 0.0;
  try {
    settings.validate();
    ADD_FAILURE() << "no exception";
  } catch (const ConfigError& error) {
    ASSERT_EQ(error.problems().size(), 4u);
    EXPECT_EQ(error.problems()[0], "coupling: relaxation = 0 is outside (0, 1]");
    EXPECT_EQ(error.problems()[1], "coupling: tolerance = -1e-05 is outside (0, inf)");
    EXPECT_EQ(error.problems()[2], "coupling: max_iterations = 0 is outside [1, inf)");
    EXPECT_EQ(error.problems()[3], "coupling: reference_force = 0 is outside (0, inf) N");
  }
  settings = CouplingSettings{};
  settings.relaxation = 1.5;
  EXPECT_THROW(CouplingIteration{settings}, ConfigError);
  settings.relaxation = std::nan("");
  EXPECT_THROW(settings.validate(), ConfigError);
  settings.relaxation = 1.0;  // plain fixed-point iteration is valid
  EXPECT_NO_THROW(settings.validate());
  EXPECT_STREQ(criterionName(ConvergenceCriterion::kPaperRelative), "paper relative");
  EXPECT_STREQ(criterionName(ConvergenceCriterion::kMixed), "mixed");
}

// A linear map F -> A F + b on two channels, A symmetric with eigenvalues 0.6 and -0.9, and its
// fixed point.
struct CoupledLinearMap {
  double a11, a12, a22;
  std::array<double, 2> b;
  std::array<double, 2> operator()(const std::array<double, 2>& f) const {
    return {a11 * f[0] + a12 * f[1] + b[0], a12 * f[0] + a22 * f[1] + b[1]};
  }
  std::array<double, 2> fixedPoint() const {
    const double det = (1 - a11) * (1 - a22) - a12 * a12;
    return {((1 - a22) * b[0] + a12 * b[1]) / det, ((1 - a11) * b[1] + a12 * b[0]) / det};
  }
};

CoupledLinearMap coupledMap(std::array<double, 2> b) {
  const double c = std::cos(0.4), s = std::sin(0.4), l1 = 0.6, l2 = -0.9;
  return {l1 * c * c + l2 * s * s, (l1 - l2) * c * s, l1 * s * s + l2 * c * c, b};
}

CouplingSettings updateSettings(CouplingUpdate update) {
  CouplingSettings settings = settingsWith(0.3, ConvergenceCriterion::kMixed);
  settings.update = update;
  return settings;
}

TEST(CouplingIteration, AitkenIsExactAfterOneSecantOnAScalarLinearMap) {
  // On F -> s F + b the factor of the second update is -eta r0 (r1 - r0) / (r1 - r0)^2 =
  // 1 / (1 - s), which lands on F* = b / (1 - s): the third evaluation converges, where fixed
  // relaxation at eta = 0.3 takes its theoretical count. Two uncoupled channels with the same
  // map and start are the scalar map.
  const double slope = -0.9, b = 4e4, start = 1e4;
  const auto map = [&](const std::array<double, 2>& f) {
    return std::array<double, 2>{slope * f[0] + b, slope * f[1] + b};
  };
  const CouplingResult<2> aitken = CouplingIteration(updateSettings(CouplingUpdate::kAitken))
                                       .iterate<2>({start, start}, map, 0.0, 0);
  const CouplingResult<2> relaxed = CouplingIteration(updateSettings(CouplingUpdate::kRelaxation))
                                        .iterate<2>({start, start}, map, 0.0, 0);
  EXPECT_EQ(aitken.evaluations, 3);
  EXPECT_NEAR(aitken.forces[0], b / (1 - slope), 1e-6);
  EXPECT_EQ(relaxed.evaluations,
            expectedEvaluations(slope, 0.3, start - b / (1 - slope), 1e-5, 5e4));
}

TEST(CouplingIteration, QuasiNewtonSolvesALinearMapWithOneSecantPerChannel) {
  // IQN-ILS on a linear map: after N independent secant pairs the least-squares Jacobian is
  // exact and the next update lands on F*, so N + 2 evaluations at most (one to start, one
  // relaxed, N secant updates).
  const CoupledLinearMap map = coupledMap({2e4, 1e3});
  const CouplingResult<2> result = CouplingIteration(updateSettings(CouplingUpdate::kQuasiNewton))
                                       .iterate<2>({4e4, 0.0}, map, 0.0, 0);
  EXPECT_LE(result.evaluations, 4);
  const std::array<double, 2> fixed = map.fixedPoint();
  EXPECT_NEAR(result.forces[0], fixed[0], 0.5);
  EXPECT_NEAR(result.forces[1], fixed[1], 0.5);
  const CouplingResult<2> relaxed = CouplingIteration(updateSettings(CouplingUpdate::kRelaxation))
                                        .iterate<2>({4e4, 0.0}, map, 0.0, 0);
  EXPECT_GT(relaxed.evaluations, 2 * result.evaluations);
}

TEST(CouplingIteration, QuasiNewtonReusesTheSecantsOfEarlierStepsWithinReuseSteps) {
  // Steps of one linear map whose load b changes: with the pairs of the first step kept, the
  // second step's first update is already exact (2 evaluations); without the history, or with
  // the history older than reuse_steps, it starts from relaxation again.
  CouplingSettings settings = updateSettings(CouplingUpdate::kQuasiNewton);
  settings.reuse_steps = 3;
  const CouplingIteration iteration(settings);
  SecantHistory<2> history;
  const CouplingResult<2> first =
      iteration.iterate<2>({4e4, 0.0}, coupledMap({2e4, 1e3}), 0.0, 10, nullptr, &history);
  EXPECT_GE(first.evaluations, 3);
  EXPECT_EQ(history.pairs, std::min(first.evaluations - 1, 2));  // at most one per channel
  SecantHistory<2> kept = history;
  const CoupledLinearMap next = coupledMap({2.1e4, 1.3e3});
  const CouplingResult<2> reused = iteration.iterate<2>({4e4, 0.0}, next, 0.0, 11, nullptr, &kept);
  EXPECT_EQ(reused.evaluations, 2);
  EXPECT_NEAR(reused.forces[0], next.fixedPoint()[0], 0.5);
  EXPECT_NEAR(reused.forces[1], next.fixedPoint()[1], 0.5);
  const CouplingResult<2> fresh = iteration.iterate<2>({4e4, 0.0}, next, 0.0, 11);
  EXPECT_EQ(fresh.evaluations, first.evaluations);
  SecantHistory<2> stale = history;  // from step 10, older than 14 - 3
  const CouplingResult<2> expired =
      iteration.iterate<2>({4e4, 0.0}, next, 0.0, 14, nullptr, &stale);
  EXPECT_EQ(expired.evaluations, first.evaluations);
  for (int j = 0; j < stale.pairs; ++j) EXPECT_EQ(stale.step_of[j], 14);
}

TEST(CouplingIteration, SecantHistoryKeepsTheNewestPairs) {
  SecantHistory<2> history;
  for (long step = 0; step < 5; ++step) {
    history.push(Eigen::Vector2d(step, 0.0), Eigen::Vector2d(0.0, step), step);
  }
  ASSERT_EQ(history.pairs, 2);  // at most as many as channels
  EXPECT_EQ(history.step_of[0], 4);
  EXPECT_EQ(history.step_of[1], 3);
  EXPECT_EQ(history.residual_changes(0, 0), 4.0);
  EXPECT_EQ(history.corrected_changes(1, 1), 3.0);
  history.forgetBefore(4);
  EXPECT_EQ(history.pairs, 1);
  history.forgetBefore(5);
  EXPECT_EQ(history.pairs, 0);
}

TEST(CouplingIteration, UpdateSettingsAreValidatedAndNamed) {
  CouplingSettings settings;
  settings.reuse_steps = -1;
  settings.update = static_cast<CouplingUpdate>(7);
  try {
    settings.validate();
    ADD_FAILURE() << "no exception";
  } catch (const ConfigError& error) {
    ASSERT_EQ(error.problems().size(), 2u);
    EXPECT_EQ(error.problems()[0], "coupling: reuse_steps = -1 is outside [0, inf)");
    EXPECT_EQ(error.problems()[1],
              "coupling: update 7 is not kRelaxation, kAitken or kQuasiNewton");
  }
  EXPECT_STREQ(updateName(CouplingUpdate::kRelaxation), "relaxation");
  EXPECT_STREQ(updateName(CouplingUpdate::kAitken), "aitken");
  EXPECT_STREQ(updateName(CouplingUpdate::kQuasiNewton), "quasi_newton");
}

}  // namespace
}  // namespace vtd

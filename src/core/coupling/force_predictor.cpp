#include "vehicle_track_dynamics/core/coupling/force_predictor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

// Ridge relative to each diagonal entry. It bounds the condition number of the equilibrated
// system near 1e12, so the LDL^T pivots stay positive. With it the sinusoid test reaches 5e-11
// of the amplitude; a ridge of 1e-9 raises that error 20-fold.
constexpr double kRelativeRidge = 1e-12;
// Floor relative to R_00, the power of the force itself. A difference whose power is below this
// (amplitude 1e-13, a few ulps of the force) is round-off and carries no information.
constexpr double kRelativeFloor = 1e-26;
// Absolute floors (N^2 and N), so that an all-zero channel still gives a regular system.
constexpr double kAbsoluteFloor = 1e-200;
constexpr double kAbsoluteErrorFloor = 1e-100;
// Huber threshold in running RMS errors of the fit: 3 keeps Gaussian errors at full weight
// 99.7 % of the time.
constexpr double kOutlierThreshold = 3.0;
// Round-off level of the fit's error relative to the force; the error scale never drops below
// it, otherwise an exactly predictable signal would make every later change an outlier.
constexpr double kRelativeErrorFloor = 1e-13;
// Information below this (N^2) is flushed to zero. After a transient, a bit-exact constant force
// lets unexcited entries decay by xi per step into the slow subnormal range.
constexpr double kFlushBelow = 1e-200;
// The fit is used only where the newest history carries less information than the data it was
// fitted on (leverage z^T R^-1 z <= 1); beyond that the prediction is an extrapolation.
constexpr double kMaxLeverage = 1.0;

constexpr int packedIndex(int row, int column) { return row * (row + 1) / 2 + column; }

[[noreturn]] void throwNonFinite(double converged, long samples) {
  std::ostringstream message;
  message << "force predictor: converged force " << converged << " N at sample " << samples
          << " is not finite";
  throw ModelError(message.str());
}

}  // namespace

void validate(const PredictorSettings& settings) {
  ErrorCollector errors;
  if (settings.order < 1 || settings.order > kMaxPredictorOrder) {
    std::ostringstream problem;
    problem << "force predictor: order = " << settings.order << " is outside [1, "
            << kMaxPredictorOrder << "]";
    errors.add(problem.str());
  }
  if (!(settings.forgetting_factor > 0.0 && settings.forgetting_factor <= 1.0)) {
    std::ostringstream problem;
    problem << "force predictor: forgetting_factor = " << settings.forgetting_factor
            << " is outside (0, 1]";
    errors.add(problem.str());
  }
  errors.throwIfAny();
}

ForcePredictor::ForcePredictor(const PredictorSettings& settings)
    : settings_(settings), order_(settings.order) {
  validate(settings);
  reset();
}

void ForcePredictor::reset() {
  samples_ = 0;
  fitted_ = false;
  leverage_ = 0.0;
  differences_.fill(0.0);
  coefficients_.fill(0.0);
  coefficients_[0] = 1.0;  // a_2 = {1, 0, ..., 0}: the last value
  information_.fill(0.0);
  weighted_targets_.fill(0.0);
  error_scale_squared_ = 0.0;
}

void ForcePredictor::update(double converged) {
  if (!std::isfinite(converged)) throwNonFinite(converged, samples_);
  // One kernel per order, so that the small loops unroll: 1.6x to 3x faster than run-time
  // bounds for M <= 3 (benchmark/predictor_benchmark.cpp).
  static_assert(kMaxPredictorOrder == 8, "extend the dispatch below");
  switch (order_) {
    case 1:
      return updateWithOrder<1>(converged);
    case 2:
      return updateWithOrder<2>(converged);
    case 3:
      return updateWithOrder<3>(converged);
    case 4:
      return updateWithOrder<4>(converged);
    case 5:
      return updateWithOrder<5>(converged);
    case 6:
      return updateWithOrder<6>(converged);
    case 7:
      return updateWithOrder<7>(converged);
    default:
      return updateWithOrder<8>(converged);
  }
}

template <int M>
void ForcePredictor::updateWithOrder(double converged) {
  Factors<M> factors;
  bool factored = false;
  if (samples_ >= M) {  // differences_ holds M real past forces
    const double xi = settings_.forgetting_factor;
    const double weight = settings_.robust_weights ? sampleWeight<M>(converged) : 1.0;
    for (int i = 0; i < M; ++i) {
      const double weighted = weight * differences_[i];
      for (int j = 0; j <= i; ++j) {
        double& entry = information_[packedIndex(i, j)];
        entry = xi * entry + weighted * differences_[j];
        if (std::abs(entry) < kFlushBelow) entry = 0.0;
      }
      double& target = weighted_targets_[i];
      target = xi * target + weighted * converged;
      if (std::abs(target) < kFlushBelow) target = 0.0;
    }
    factored = solveCoefficients<M>(factors);
  }
  // New differences: d'_0 = Q_n, d'_k = d'_{k-1} - d_{k-1}.
  double carry = converged;
  for (int k = 0; k < M; ++k) {
    const double previous = differences_[k];
    differences_[k] = carry;
    carry -= previous;
  }
  ++samples_;
  leverage_ = factored ? leverage<M>(factors) : 0.0;
  fitted_ = factored && leverage_ <= kMaxLeverage;
}

template <int M>
double ForcePredictor::sampleWeight(double converged) {
  double fit = 0.0;
  for (int k = 0; k < M; ++k) fit += coefficients_[k] * differences_[k];
  const double error = converged - fit;
  const double squared = error * error;
  // The first error sets the scale; later ones move it by at most a factor
  // sqrt(1 + (1 - xi) (threshold^2 - 1)) per step (4 % at the defaults).
  if (samples_ == M) error_scale_squared_ = squared;
  const double floor = kRelativeErrorFloor * std::abs(differences_[0]) + kAbsoluteErrorFloor;
  const double bound_squared =
      kOutlierThreshold * kOutlierThreshold * std::max(error_scale_squared_, floor * floor);
  const double xi = settings_.forgetting_factor;
  error_scale_squared_ = xi * error_scale_squared_ + (1.0 - xi) * std::min(squared, bound_squared);
  if (squared <= bound_squared && leverage_ <= 1.0) return 1.0;  // the common case
  // A regressor of leverage h > 1 enters with weight at most 1/h: it moves the fit at most half
  // way towards itself, and each further row of a new regime halves the leverage again.
  return std::min(1.0 / std::max(1.0, leverage_), std::sqrt(bound_squared / squared));
}

template <int M>
bool ForcePredictor::solveCoefficients(Factors<M>& factors) {
  const double floor = kRelativeFloor * information_[0] + kAbsoluteFloor;
  // A = R + ridge and the right-hand side r + ridge e_0 (the prior a_2 = e_0).
  double solution[M];
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < i; ++j) factors.lower[i][j] = information_[packedIndex(i, j)];
    const double diagonal = information_[packedIndex(i, i)];
    const double ridge = kRelativeRidge * diagonal + floor;
    factors.lower[i][i] = diagonal + ridge;
    solution[i] = weighted_targets_[i] + (i == 0 ? ridge : 0.0);
  }
  // LDL^T in place: unit L below the diagonal of lower, 1 / D in inverse_pivots.
  double pivots[M];
  for (int j = 0; j < M; ++j) {
    double pivot = factors.lower[j][j];
    for (int k = 0; k < j; ++k) pivot -= factors.lower[j][k] * factors.lower[j][k] * pivots[k];
    if (!(pivot > 0.0)) return false;
    pivots[j] = pivot;
    factors.inverse_pivots[j] = 1.0 / pivot;
    for (int i = j + 1; i < M; ++i) {
      double entry = factors.lower[i][j];
      for (int k = 0; k < j; ++k) entry -= factors.lower[i][k] * factors.lower[j][k] * pivots[k];
      factors.lower[i][j] = entry * factors.inverse_pivots[j];
    }
  }
  for (int i = 0; i < M; ++i) {
    for (int k = 0; k < i; ++k) solution[i] -= factors.lower[i][k] * solution[k];
  }
  for (int i = 0; i < M; ++i) solution[i] *= factors.inverse_pivots[i];
  for (int i = M - 1; i >= 0; --i) {
    for (int k = i + 1; k < M; ++k) solution[i] -= factors.lower[k][i] * solution[k];
  }
  for (int i = 0; i < M; ++i) coefficients_[i] = solution[i];
  return true;
}

template <int M>
double ForcePredictor::leverage(const Factors<M>& factors) const {
  // z^T (L D L^T)^-1 z = sum y_i^2 / D_i with L y = z.
  double y[M];
  double sum = 0.0;
  for (int i = 0; i < M; ++i) {
    y[i] = differences_[i];
    for (int k = 0; k < i; ++k) y[i] -= factors.lower[i][k] * y[k];
    sum += y[i] * y[i] * factors.inverse_pivots[i];
  }
  return sum;
}

std::array<double, kMaxPredictorOrder> ForcePredictor::coefficients() const {
  // d_k = sum_j (-1)^j binom(k, j) Q_{n-1-j}, so a_j = (-1)^j sum_{k>=j} binom(k, j) c_k.
  std::array<double, kMaxPredictorOrder> paper{};
  for (int k = 0; k < order_; ++k) {
    double binomial = 1.0;  // binom(k, j)
    for (int j = 0; j <= k; ++j) {
      paper[j] += (j % 2 == 0 ? 1.0 : -1.0) * binomial * coefficients_[k];
      binomial = binomial * (k - j) / (j + 1);
    }
  }
  return paper;
}

}  // namespace vtd

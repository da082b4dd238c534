// WLSE predictor of one wheel-rail force channel (paper Sec. 4, Eq. 32-36). It predicts the force
// at t_n as a linear combination of the M previous converged forces. The coefficients minimise the
// exponentially weighted squared prediction error of Eq. (33).
//
// How it is implemented (docs/MODEL.md, "Force prediction"):
//  - The predictor family and the cost are the paper's; the coordinates differ. The regressor is
//    the newest force and its backward differences, z = (Q_{n-1}, dQ_{n-1}, ..., d^{M-1}Q_{n-1}),
//    an invertible triangular map of (Q_{n-1}, ..., Q_{n-M}). coefficients() returns the paper's
//    a_n. Differences keep the small changes of a 50 kN load exact; in raw values the
//    information matrix of such a load has a condition number beyond 1e16.
//  - Information form. The weighted normal equations of Eq. (33), R c = r with
//    R <- xi R + w z z^T, are accumulated and solved by LDL^T after each update. Eq. (35)-(36)
//    propagate B = R^-1 instead (Sherman-Morrison) and give the same estimate. R is symmetric
//    positive semi-definite by construction and nothing is divided by xi. A direction the data
//    do not excite (the nearly constant static load) therefore decays to the prior instead of
//    winding up like xi^-n.
//  - Prior. A ridge on the diagonal (1e-12 of each diagonal entry, plus a floor of 1e-26 of
//    R_00) pulls the coefficients towards a_2 = {1, 0, ..., 0}, the last value. Directions that
//    the data determine to less than round-off fall back to the last value. Ridge, floor and
//    robust weights are all relative, so 5e4 N and 1e2 N signals give the same relative
//    predictions.
//  - Robust weights. A force more than 3 running-RMS errors away from the fit (a jump of the
//    contact force) enters with the Huber weight w = 3 RMS / |error| < 1, and a history of
//    leverage h > 1 with weight at most 1/h. One jump then cannot corrupt the fit for the
//    following hundreds of steps, while a lasting change is learnt within about log2(h) steps.
//  - Leverage guard. The fit is used only where data support it: when z^T R^-1 z > 1 (the
//    newest history lies outside the span of the fitted data, as right after a jump), predict()
//    returns the last value. On the simulated wheel-rail forces an unguarded, unweighted fit
//    predicted 1e5 N one step after a 566 N jump of the lateral force.
//  - The coefficients are fitted only once M real past forces exist; until then the
//    prediction is the last value. The paper pads the history with zeros, so its first fitted
//    equations describe a jump from 0 to the static load that is not in the data.
#pragma once

#include <array>
#include <cstddef>

namespace vtd {

/// Largest prediction order accepted by ForcePredictor; sizes its fixed arrays.
constexpr int kMaxPredictorOrder = 8;

/// Settings of one predictor.
struct PredictorSettings {
  /// Prediction order M, 1 to kMaxPredictorOrder. With 3, static load plus one harmonic is an
  /// exact recurrence; on the test signal 2 leaves 3000x the error of 3, and 4-6 gain less than
  /// 30 % over 3 (test ForcePredictor.OrderStudy).
  int order = 3;
  /// Forgetting factor xi in (0, 1]; the paper uses 0.99. The memory is about 1 / (1 - xi)
  /// steps.
  double forgetting_factor = 0.99;
  /// Huber and leverage weights of the fitted equations (see above); false gives the paper's
  /// unweighted fit of Eq. (33).
  bool robust_weights = true;
};

/// Throws ConfigError naming each bad value and its valid range.
void validate(const PredictorSettings& settings);

/// Predictor of one scalar force channel. All state is plain data in fixed arrays, with no heap
/// allocation and no virtual calls, so it is cheap to copy.
class ForcePredictor {
 public:
  /// Validates the settings; throws ConfigError if they are bad.
  explicit ForcePredictor(const PredictorSettings& settings = {});

  /// Predicted force at the next time step, Eq. (32)/(34): a_n^T Qbar_n when fitted(), the
  /// last value otherwise (0 before the first update).
  double predict() const {
    if (!fitted_) return differences_[0];
    return fit();
  }

  /// Eq. (35)-(36). Fits the coefficients with the converged force at t_n (the target of the
  /// last predict()), then shifts that force into the history. Throws ModelError for a
  /// non-finite force.
  void update(double converged);

  /// Returns to the state after construction.
  void reset();

  /// True when predict() uses the fitted coefficients. False until M + 1 forces have been seen,
  /// and while the history lies outside the span of the fitted data (leverage > 1).
  bool fitted() const { return fitted_; }

  /// Coefficients a_n of Eq. (32) on (Q_{n-1}, ..., Q_{n-M}); entries beyond M are zero.
  std::array<double, kMaxPredictorOrder> coefficients() const;

  /// Number of updates since construction or reset().
  long samples() const { return samples_; }

  const PredictorSettings& settings() const { return settings_; }

 private:
  static constexpr int kPacked = kMaxPredictorOrder * (kMaxPredictorOrder + 1) / 2;

  /// c^T z: the fit's prediction, whether or not it is trusted.
  double fit() const {
    double sum = 0.0;
    for (int k = 0; k < order_; ++k) sum += coefficients_[k] * differences_[k];
    return sum;
  }
  /// LDL^T factors of R + ridge: unit L below the diagonal, and 1 / D.
  template <int M>
  struct Factors {
    double lower[M][M];
    double inverse_pivots[M];
  };
  /// update() for a compile-time order M == order_.
  template <int M>
  void updateWithOrder(double converged);
  /// Weight of the new equation: the smaller of the Huber weight of its error against the fit
  /// and 1 / max(1, leverage). Updates the running error scale.
  template <int M>
  double sampleWeight(double converged);
  /// Factors R + ridge, solves for the coefficients, and returns false if R is not positive
  /// definite (the coefficients are then kept).
  template <int M>
  bool solveCoefficients(Factors<M>& factors);
  /// z^T (R + ridge)^-1 z for the current differences.
  template <int M>
  double leverage(const Factors<M>& factors) const;

  PredictorSettings settings_;
  int order_;
  long samples_ = 0;
  bool fitted_ = false;
  /// z^T R^-1 z of the current differences against the fit that predicts from them.
  double leverage_ = 0.0;
  /// z = (Q_{n-1}, dQ_{n-1}, ..., d^{M-1}Q_{n-1}): the backward differences of the history,
  /// newest value first. Entries that would need forces before the first one are not used.
  std::array<double, kMaxPredictorOrder> differences_{};
  /// Coefficients c on differences_. The paper's a_n is T^T c.
  std::array<double, kMaxPredictorOrder> coefficients_{};
  /// Lower triangle of R = sum xi^(n-k) w_k z_k z_k^T, packed row by row.
  std::array<double, kPacked> information_{};
  /// r = sum xi^(n-k) w_k z_k Q_k.
  std::array<double, kMaxPredictorOrder> weighted_targets_{};
  /// Running mean square of the (clipped) errors of the fit, N^2.
  double error_scale_squared_ = 0.0;
};

/// N channels with the same settings in contiguous storage, for example Q and P of the eight
/// wheels (N = 16).
template <std::size_t N>
class ForcePredictorBank {
 public:
  explicit ForcePredictorBank(const PredictorSettings& settings = {}) {
    channels_.fill(ForcePredictor(settings));
  }

  void predictAll(std::array<double, N>& predicted) const {
    for (std::size_t i = 0; i < N; ++i) predicted[i] = channels_[i].predict();
  }
  std::array<double, N> predictAll() const {
    std::array<double, N> predicted;
    predictAll(predicted);
    return predicted;
  }

  /// Updates every channel with its converged force at t_n.
  void updateAll(const std::array<double, N>& converged) {
    for (std::size_t i = 0; i < N; ++i) channels_[i].update(converged[i]);
  }

  void reset() {
    for (ForcePredictor& channel : channels_) channel.reset();
  }

  const ForcePredictor& channel(std::size_t i) const { return channels_[i]; }
  static constexpr std::size_t size() { return N; }

 private:
  std::array<ForcePredictor, N> channels_;
};

}  // namespace vtd

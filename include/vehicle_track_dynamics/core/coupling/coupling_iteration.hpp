// Per-step fixed-point iteration on the wheel-rail forces of paper Sec. 3, Steps 4-9, split into
// small pure pieces: the relaxation of Eq. (30)-(31), the convergence residual and a driver.
//
// Relaxation. Eq. (30)-(31) are printed as Q^{k+1} = Q^k + eta (Q^0 - Q^k). Read that way they
// relax towards the starting value Q^0 and never use the force that the contact model has just
// computed: the iteration would converge to the prediction whatever the contact says. Step 7
// computes Q^{k+1} with the wheel-rail model and then "improves" it by Eq. (30)-(31). We
// therefore read them as standard under-relaxation, F^{k+1} = F^k + eta (Ftilde^{k+1} - F^k),
// with Ftilde^{k+1} the corrected (unrelaxed) force.
//
// Convergence. Steps 6 and 9 test max |(Q^{k+2} - Q^{k+1}) / Q^{k+2}| <= eps: the corrected
// force against the force it answers. That is the fixed-point residual, not the relaxed step,
// which would be eta times smaller and stop early for small eta. The relative form fails at a
// zero crossing of the lateral force: at |F| ~ 1e-9 N the contact model's round-off alone
// exceeds eps |F|. kMixed divides by max(|F|, F_ref) instead, which makes it an absolute
// tolerance eps F_ref (0.5 N by default) for small forces.
//
// Update. Besides the fixed relaxation, two accelerations of partitioned coupling (as in
// preCICE): Aitken's dynamic relaxation, whose factor is the secant of the residual along the
// last step (Irons-Tuck form), and IQN-ILS (Degroote et al. 2009), an interface quasi-Newton
// update on the force channels whose least-squares Jacobian comes from the secant pairs of this
// step and of the last few steps. Every update is a force applied; every corrected force is a
// real evaluation of the contact model.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

#include <Eigen/Core>
#include <Eigen/QR>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {

enum class ConvergenceCriterion {
  kPaperRelative,  ///< paper Steps 6 and 9: max_i |Ftilde_i - F_i| / |Ftilde_i| <= eps
  kMixed,          ///< max_i |Ftilde_i - F_i| / max(|Ftilde_i|, F_ref) <= eps
};

/// "paper relative" or "mixed", for messages.
const char* criterionName(ConvergenceCriterion criterion);

/// How the next applied force follows from the last corrected one.
enum class CouplingUpdate {
  kRelaxation,   ///< F += eta (Ftilde - F), the paper's Eq. (30)-(31) as read above
  kAitken,       ///< the same with a factor from the last two residuals, eta at each step's start
  kQuasiNewton,  ///< IQN-ILS on the force channels, reusing the secants of earlier steps
};

/// "relaxation", "aitken" or "quasi_newton" (the scenario file's words).
const char* updateName(CouplingUpdate update);

/// Settings of the coupling iteration.
struct CouplingSettings {
  /// eta in (0, 1]; 1 is plain fixed-point iteration. The paper finds 0.2-0.4 efficient.
  double relaxation = 0.3;
  /// eps > 0; the paper uses 1e-5.
  double tolerance = 1e-5;
  /// kMixed by default, because kPaperRelative never converges at a lateral force near zero.
  ConvergenceCriterion criterion = ConvergenceCriterion::kMixed;
  /// Largest number of force evaluations (calls of the contact model) per time step, >= 1.
  int max_iterations = 100;
  /// F_ref of kMixed (N), > 0: about the static wheel load.
  double reference_force_n = 5e4;
  CouplingUpdate update = CouplingUpdate::kRelaxation;
  /// kQuasiNewton: secant pairs of up to this many earlier steps join those of the step, >= 0.
  int reuse_steps = 8;

  /// Throws ConfigError listing every value outside its range.
  void validate() const;
};

/// Under-relaxation, the reading of Eq. (30)-(31): current += eta (corrected - current).
template <std::size_t N>
void relax(const std::array<double, N>& corrected, double relaxation,
           std::array<double, N>& current) {
  for (std::size_t i = 0; i < N; ++i) current[i] += relaxation * (corrected[i] - current[i]);
}

/// Largest normalised change over the channels and the channel where it occurs (the first one
/// on ties, 0 when every change is zero). NaN ranks above everything, so it is never
/// "converged".
struct Residual {
  double value = 0.0;
  int channel = 0;
};

/// Normalised change of one channel. For kPaperRelative a zero corrected force gives 0 if the
/// previous one is also zero, infinity otherwise.
inline double channelResidual(double next, double previous, ConvergenceCriterion criterion,
                              double reference_force_n) {
  const double change = std::abs(next - previous);
  if (criterion == ConvergenceCriterion::kMixed) {
    return change / std::max(std::abs(next), reference_force_n);
  }
  if (change == 0.0) return 0.0;
  return change / std::abs(next);  // infinity for next == 0
}

/// Residual of a candidate `next` against the previous iterate for the chosen criterion.
template <std::size_t N>
Residual residual(const std::array<double, N>& next, const std::array<double, N>& previous,
                  ConvergenceCriterion criterion, double reference_force_n) {
  Residual worst;
  double worst_rank = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const double value = channelResidual(next[i], previous[i], criterion, reference_force_n);
    const double rank = std::isnan(value) ? std::numeric_limits<double>::infinity() : value;
    if (rank > worst_rank || (std::isnan(value) && !std::isnan(worst.value))) {
      worst_rank = rank;
      worst.value = value;
      worst.channel = static_cast<int>(i);
    }
  }
  return worst;
}

/// Thrown when max_iterations force evaluations leave the residual above the tolerance. The
/// message names the time, the step, the number of evaluations, the residual, the channel,
/// the tolerance and the criterion.
class ConvergenceError : public RunFailure {
 public:
  /// `channel_name`, when given, names the worst channel in the message (e.g. "Q_1R_N").
  ConvergenceError(double time_s, long step, int evaluations, const Residual& residual,
                   double tolerance, ConvergenceCriterion criterion,
                   const char* channel_name = nullptr);
  double time_s() const { return time_s_; }
  long step() const { return step_; }
  int evaluations() const { return evaluations_; }
  double residual() const { return residual_; }
  int channel() const { return channel_; }
  double tolerance() const { return tolerance_; }

 private:
  double time_s_;
  long step_;
  int evaluations_;
  double residual_;
  int channel_;
  double tolerance_;
};

/// The secant pairs of IQN-ILS, newest first: column j holds the change of the residual
/// (Ftilde - F) and of the corrected force Ftilde between two successive evaluations. Plain data,
/// kept in the simulation state between steps; fixed size, so the update allocates nothing.
template <std::size_t N>
struct SecantHistory {
  /// More than N pairs cannot be independent.
  static constexpr int kMaxPairs = static_cast<int>(N);
  using Matrix = Eigen::Matrix<double, static_cast<int>(N), kMaxPairs>;
  Matrix residual_changes = Matrix::Zero();
  Matrix corrected_changes = Matrix::Zero();
  std::array<long, kMaxPairs> step_of{};  ///< the time step each pair comes from
  int pairs = 0;

  /// Adds a pair in front, dropping the oldest beyond kMaxPairs.
  void push(const Eigen::Matrix<double, static_cast<int>(N), 1>& residual_change,
            const Eigen::Matrix<double, static_cast<int>(N), 1>& corrected_change, long step) {
    const int kept = std::min(pairs, kMaxPairs - 1);
    for (int j = kept; j > 0; --j) {
      residual_changes.col(j) = residual_changes.col(j - 1);
      corrected_changes.col(j) = corrected_changes.col(j - 1);
      step_of[j] = step_of[j - 1];
    }
    residual_changes.col(0) = residual_change;
    corrected_changes.col(0) = corrected_change;
    step_of[0] = step;
    pairs = kept + 1;
  }
  /// Drops the pairs older than `oldest_step`.
  void forgetBefore(long oldest_step) {
    while (pairs > 0 && step_of[pairs - 1] < oldest_step) --pairs;
  }
};

/// Outcome of one converged step.
template <std::size_t N>
struct CouplingResult {
  /// The last corrected forces Ftilde. They are within the tolerance of the forces they answer.
  std::array<double, N> forces{};
  /// Calls of the contact model; 1 when the start (prediction) is accepted at once (Step 6).
  int evaluations = 0;
  Residual residual;
};

/// The per-step driver of Steps 6-9.
class CouplingIteration {
 public:
  /// Validates the settings (ConfigError).
  explicit CouplingIteration(const CouplingSettings& settings);

  /// F^0 = start; loop { Ftilde = correct(F^k); done if residual(Ftilde, F^k) <= eps;
  /// F^{k+1} = update(...) }. `correct` maps forces to std::array<double, N>: the subsystem
  /// responses plus the wheel-rail model for those forces. It is a template parameter, so the
  /// call is inlined, with no std::function and no allocation. Throws ConvergenceError (naming
  /// time_s and step) after max_iterations evaluations.
  /// `channel_names`, if not null, holds N names for the error message. `history` carries the
  /// secant pairs of kQuasiNewton from step to step (it may be null for the other updates; a
  /// null one with kQuasiNewton uses this step's pairs only).
  template <std::size_t N, typename Correct>
  CouplingResult<N> iterate(const std::array<double, N>& start, Correct&& correct, double time_s,
                            long step, const char* const* channel_names = nullptr,
                            SecantHistory<N>* history = nullptr) const {
    using Vector = Eigen::Matrix<double, static_cast<int>(N), 1>;
    const auto vector = [](const std::array<double, N>& a) { return Vector(a.data()); };
    std::optional<SecantHistory<N>> local;  // only without a history: it is 4 KB to clear
    if (history == nullptr) local.emplace();
    SecantHistory<N>& secants = history != nullptr ? *history : *local;
    if (settings_.update == CouplingUpdate::kQuasiNewton) {
      secants.forgetBefore(step - settings_.reuse_steps);
    }
    std::array<double, N> current = start;
    Vector last_residual = Vector::Zero(), last_corrected = Vector::Zero();
    double aitken_factor = settings_.relaxation;
    CouplingResult<N> result;
    for (int evaluation = 1;; ++evaluation) {
      const std::array<double, N>& applied = current;
      result.forces = correct(applied);
      result.evaluations = evaluation;
      result.residual =
          residual(result.forces, current, settings_.criterion, settings_.reference_force_n);
      const Vector corrected = vector(result.forces);
      const Vector change = corrected - vector(current);  // the fixed-point residual
      if (evaluation > 1 && settings_.update == CouplingUpdate::kQuasiNewton) {
        // A residual that grew under an update from earlier steps' secants says the Jacobian
        // has changed since (a contact moved to another branch): those pairs are dropped.
        if (change.squaredNorm() > last_residual.squaredNorm()) secants.forgetBefore(step);
        secants.push(change - last_residual, corrected - last_corrected, step);
      }
      if (result.residual.value <= settings_.tolerance) return result;
      if (evaluation >= settings_.max_iterations) {
        throw ConvergenceError(
            time_s, step, evaluation, result.residual, settings_.tolerance, settings_.criterion,
            channel_names == nullptr ? nullptr : channel_names[result.residual.channel]);
      }
      switch (settings_.update) {
        case CouplingUpdate::kRelaxation:
          relax(result.forces, settings_.relaxation, current);
          break;
        case CouplingUpdate::kAitken: {
          if (evaluation > 1) {
            const Vector residual_change = change - last_residual;
            const double squared = residual_change.squaredNorm();
            // A zero or non-finite secant keeps the last factor.
            if (squared > 0.0 && std::isfinite(squared)) {
              aitken_factor *= -last_residual.dot(residual_change) / squared;
            }
          }
          relax(result.forces, aitken_factor, current);
          break;
        }
        case CouplingUpdate::kQuasiNewton:
          // Without secant pairs there is no Jacobian yet: the step is relaxed.
          if (secants.pairs == 0) {
            relax(result.forces, settings_.relaxation, current);
          } else {
            quasiNewtonUpdate(secants, corrected, change, current);
          }
          break;
      }
      last_residual = change;
      last_corrected = corrected;
    }
  }

  const CouplingSettings& settings() const { return settings_; }

 private:
  /// IQN-ILS: alpha minimises |V alpha + r| over the secant pairs (V the residual changes, at
  /// least one pair), and F = Ftilde + W alpha (W the corrected-force changes). Pairs that are
  /// nearly dependent on the others are left out (column-pivoting QR, relative threshold
  /// kQuasiNewtonRankThreshold).
  template <std::size_t N>
  void quasiNewtonUpdate(const SecantHistory<N>& secants,
                         const Eigen::Matrix<double, static_cast<int>(N), 1>& corrected,
                         const Eigen::Matrix<double, static_cast<int>(N), 1>& change,
                         std::array<double, N>& current) const {
    using Vector = Eigen::Matrix<double, static_cast<int>(N), 1>;
    Eigen::Map<Vector> applied(current.data());
    if constexpr (N == 1) {
      // One channel, one pair: the least squares is the secant step.
      const double slope = secants.residual_changes(0, 0);
      const double alpha = slope != 0.0 ? -change(0) / slope : 0.0;
      applied(0) = corrected(0) + secants.corrected_changes(0, 0) * alpha;
    } else {
      // The pairs in use only, in storage of fixed maximum size: nothing to allocate, and the
      // factorisation costs what the pairs need.
      constexpr int rows = static_cast<int>(N), most = SecantHistory<N>::kMaxPairs;
      using Pairs = Eigen::Matrix<double, rows, Eigen::Dynamic, Eigen::ColMajor, rows, most>;
      const Pairs residual_changes = secants.residual_changes.leftCols(secants.pairs);
      Eigen::ColPivHouseholderQR<Pairs> qr(residual_changes);
      qr.setThreshold(kQuasiNewtonRankThreshold);
      const Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, most, 1> alpha =
          qr.solve(-change);
      applied = corrected;
      applied.noalias() += secants.corrected_changes.leftCols(secants.pairs) * alpha;
    }
  }

  static constexpr double kQuasiNewtonRankThreshold = 1e-10;
  CouplingSettings settings_;
};

}  // namespace vtd

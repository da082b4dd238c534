#include "vehicle_track_dynamics/core/contact/fastsim.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

// Strips marched side by side: their recurrences are independent, so the processor overlaps
// the latency of one strip's slip update (a division) with the work of the others.
constexpr int kLanes = 4;

// Slip steps with |q| above 1/2 take the bounded Moebius parameter.
constexpr double kMoebiusSmallStepSquared = 0.25;

void checkCells(int cells, const char* what) {
  if (cells >= kFastsimMinCells && cells <= kFastsimMaxCells) return;
  std::ostringstream message;
  message << "FASTSIM: " << what << " = " << cells << " is outside [" << kFastsimMinCells << ", "
          << kFastsimMaxCells << "]";
  throw ModelError(message.str());
}

// Out of line so that the checks cost the hot path only a few compares.
[[noreturn]] void throwInvalidContact(const ContactEllipse& ellipse, double normal_force_n,
                                      double friction_coefficient,
                                      const Flexibilities& flexibilities) {
  std::ostringstream message;
  message << "FASTSIM: invalid contact: a = " << ellipse.a_m << " m, b = " << ellipse.b_m
          << " m (> 0), N = " << normal_force_n << " N (>= 0), mu = " << friction_coefficient
          << " (>= 0), L = (" << flexibilities.l1 << ", " << flexibilities.l2 << ", "
          << flexibilities.l3 << ") m/Pa (> 0); all must be finite";
  throw ModelError(message.str());
}

bool positiveFinite(double value) { return value > 0 && value < HUGE_VAL; }
bool nonNegativeFinite(double value) { return value >= 0 && value < HUGE_VAL; }

// Traction on one strip divided by the strip's bound factor, so that its bound is the column
// bound. The adhesion increments are per cell length; the lateral one varies along the strip
// with the spin: increment_y = increment_y0 + increment_y1 X.
struct StripState {
  double increment_x;
  double increment_y0;
  double increment_y1;
  double px = 0;
  double py = 0;
  bool slipping = false;
  double sum_px = 0;
  double sum_py = 0;
  double sum_x_py = 0;  // with X = x / a(y)
};

}  // namespace

Fastsim::Fastsim(const FastsimSettings& settings) : settings_(settings) {
  checkCells(settings.longitudinal_cells, "longitudinal_cells");
  checkCells(settings.lateral_strips, "lateral_strips");
  const int cells = settings.longitudinal_cells;
  const int strips = settings.lateral_strips;
  const bool parabolic = settings.bound == TractionBound::kParabolic;
  // 1 - x^2/a^2 - y^2/b^2 = (1 - Y^2)(1 - X^2) with Y = y/b, X = x/a(y).
  columns_.resize(cells);
  double column_sum = 0;
  for (int i = 0; i < cells; ++i) {
    Column& column = columns_[i];
    column.x = 1 - (2 * i + 1.0) / cells;
    column.x_mid = i == 0 ? 1 - 0.5 / cells : column.x + 1.0 / cells;
    const double depth = 1 - column.x * column.x;
    column.bound = parabolic ? depth : std::sqrt(depth);
    column.inverse_bound = 1 / column.bound;
    column_sum += column.bound;
  }
  columns_[0].inverse_previous = columns_[0].inverse_mean_quarter = 0;
  for (int i = 1; i < cells; ++i) {
    columns_[i].inverse_previous = columns_[i - 1].inverse_bound;
    columns_[i].inverse_mean_quarter =
        0.25 * (columns_[i].inverse_previous + columns_[i].inverse_bound);
  }
  strips_.resize(strips);
  const double strip_width = 2.0 / strips;
  double carried = 0;  // sum of bound times cell area, all normalised by a and b
  for (int j = 0; j < strips; ++j) {
    Strip& strip = strips_[j];
    strip.y = -1 + (j + 0.5) * strip_width;
    // Half-length: the root mean square of a(y) / a over the strip, so that the adhesion
    // forces, proportional to the integral of a(y)^2, are exact on any number of strips.
    strip.half_length = std::sqrt(1 - strip.y * strip.y - strip_width * strip_width / 12);
    strip.bound = parabolic ? strip.half_length * strip.half_length : strip.half_length;
    carried += strip.bound * column_sum * (2 * strip.half_length / cells) * strip_width;
  }
  for (Strip& strip : strips_) strip.bound /= carried;
}

template <int kLanesInGroup, bool kMoebius>
void Fastsim::marchStrips(const Strip* strips, double a, double b, double rate_x_base,
                          double rate_y_base, double spin_rate, double traction_unit,
                          CreepForces& sum) const {
  const int cells = settings_.longitudinal_cells;
  StripState lane[kLanesInGroup];
  double cell_length[kLanesInGroup];
  for (int l = 0; l < kLanesInGroup; ++l) {
    const Strip& strip = strips[l];
    cell_length[l] = 2 * a * strip.half_length / cells;
    const double per_bound = cell_length[l] / strip.bound;
    lane[l].increment_x = per_bound * (rate_x_base - spin_rate * b * strip.y);
    lane[l].increment_y0 = per_bound * rate_y_base;
    lane[l].increment_y1 = per_bound * spin_rate * a * strip.half_length;
  }
  // March from the leading edge: half a cell to the first centre, then whole cells. The
  // lateral increment is taken in the middle of each step, exact for its linear variation.
  for (int i = 0; i < cells; ++i) {
    const Column& column = columns_[i];
    const double step = i == 0 ? 0.5 : 1.0;
    const double bound = column.bound;
    for (int l = 0; l < kLanesInGroup; ++l) {
      StripState& s = lane[l];
      const double increment_y = s.increment_y0 + s.increment_y1 * column.x_mid;
      const double trial_x = s.px - step * s.increment_x;
      const double trial_y = s.py - step * increment_y;
      const double trial_squared = trial_x * trial_x + trial_y * trial_y;
      if (trial_squared <= bound * bound) {
        s.px = trial_x;
        s.py = trial_y;
        s.slipping = false;
      } else if (!kMoebius || i == 0) {
        // Kalker's projection; also the first cell, which starts from p = 0 (no direction).
        const double scale = bound / std::sqrt(trial_squared);
        s.px = trial_x * scale;
        s.py = trial_y * scale;
        s.slipping = true;
      } else {
        // The step adheres up to where the adhesion path p + tau d (d = -step v) leaves the
        // bound g(tau) = g0 + tau (g1 - g0), then slides for the rest of it. While sliding,
        // on |p| = g the direction e turns towards -v as de/ds = -(v . e_perp) e_perp / g;
        // with v and 1/g frozen it is solved exactly by the Moebius map of the unit circle
        // e' = ((1 - rho^2) e + 2 rho (1 + rho e.w) w) / (1 + 2 rho e.w + rho^2), w = -v/|v|,
        // rho = tanh|q|, q = -v (sliding length) / (2 g). rho = |q| (no square root) keeps it
        // second order in the cell length, where Kalker's projection is first order; above
        // |q| = 1/2, rho = 1 - 1/(4|q|) stays below 1 like tanh. The split makes the traction
        // continuous in the creepages: sliding vanishes as the trial reaches the bound, and a
        // step that slides from its start is the previous slip continued.
        const double dx = -step * s.increment_x, dy = -step * increment_y;
        const double g0 = columns_[i - 1].bound, dg = bound - g0;
        // f(tau) = |p + tau d|^2 - g(tau)^2 = a tau^2 + 2 b tau + c, f(0) <= 0 < f(1).
        const double a_quad = dx * dx + dy * dy - dg * dg;
        const double b_half = s.px * dx + s.py * dy - g0 * dg;
        // Its root in [0, 1), in the form without cancellation. From a sliding start (c = 0)
        // the path leaves at once (b >= 0) or after its chord inside the bound, at -2b/a.
        double tau = 0.0;
        if (s.slipping) {
          if (b_half < 0.0) tau = -2 * b_half / a_quad;
        } else {
          const double c_quad = s.px * s.px + s.py * s.py - g0 * g0;
          const double root = std::sqrt(std::max(0.0, b_half * b_half - a_quad * c_quad));
          tau = b_half < 0.0 ? (root - b_half) / a_quad : -c_quad / (b_half + root);
        }
        tau = std::clamp(tau, 0.0, 1.0);
        double inverse_exit = column.inverse_previous, q_scale = column.inverse_mean_quarter;
        if (tau > 0.0) {
          inverse_exit = 1 / (g0 + tau * dg);
          q_scale = 0.25 * (inverse_exit + column.inverse_bound) * (1 - tau);
        }
        const double ex = (s.px + tau * dx) * inverse_exit;
        const double ey = (s.py + tau * dy) * inverse_exit;
        double qx = q_scale * dx, qy = q_scale * dy;
        double q_squared = qx * qx + qy * qy;
        if (q_squared > kMoebiusSmallStepSquared) {
          const double q = std::sqrt(q_squared);
          const double shrink = (q - 0.25) / q_squared;  // rho / |q|
          qx *= shrink;
          qy *= shrink;
          q_squared *= shrink * shrink;
        }
        const double e_dot_q = ex * qx + ey * qy;
        const double factor = bound / (1 + 2 * e_dot_q + q_squared);
        const double q_weight = 2 * (1 + e_dot_q);
        s.px = factor * ((1 - q_squared) * ex + q_weight * qx);
        s.py = factor * ((1 - q_squared) * ey + q_weight * qy);
        s.slipping = true;
      }
      s.sum_px += s.px;
      s.sum_py += s.py;
      s.sum_x_py += column.x * s.py;
    }
  }
  const double strip_width = 2 * b / settings_.lateral_strips;
  for (int l = 0; l < kLanesInGroup; ++l) {
    const Strip& strip = strips[l];
    const StripState& s = lane[l];
    const double weight = traction_unit * strip.bound * cell_length[l] * strip_width;
    sum.longitudinal_n += weight * s.sum_px;
    sum.lateral_n += weight * s.sum_py;
    sum.spin_moment_nm += weight * (a * strip.half_length * s.sum_x_py - b * strip.y * s.sum_px);
  }
}

CreepForces Fastsim::evaluate(const ContactEllipse& ellipse, double normal_force_n,
                              const Creepages& creepages, double friction_coefficient,
                              const Flexibilities& flexibilities) const {
  if (!positiveFinite(ellipse.a_m) || !positiveFinite(ellipse.b_m) ||
      !nonNegativeFinite(normal_force_n) || !nonNegativeFinite(friction_coefficient) ||
      !positiveFinite(flexibilities.l1) || !positiveFinite(flexibilities.l2) ||
      !positiveFinite(flexibilities.l3)) {
    throwInvalidContact(ellipse, normal_force_n, friction_coefficient, flexibilities);
  }
  if (normal_force_n == 0 || friction_coefficient == 0) return {};
  const double a = ellipse.a_m;
  const double b = ellipse.b_m;
  // Traction in units of mu N / (a b); adhesion gradients dp/dx (rigid slip over flexibility)
  // in these units per m.
  const double traction_unit = friction_coefficient * normal_force_n / (a * b);
  const double rate_x_base = creepages.longitudinal / (flexibilities.l1 * traction_unit);
  const double rate_y_base = creepages.lateral / (flexibilities.l2 * traction_unit);
  const double spin_rate = creepages.spin_per_m / (flexibilities.l3 * traction_unit);
  CreepForces sum;
  const bool moebius = settings_.slip_update == SlipUpdate::kMoebius;
  const Strip* strip = strips_.data();
  const Strip* const end = strip + strips_.size();
  for (; end - strip >= kLanes; strip += kLanes) {
    if (moebius) {
      marchStrips<kLanes, true>(strip, a, b, rate_x_base, rate_y_base, spin_rate, traction_unit,
                                sum);
    } else {
      marchStrips<kLanes, false>(strip, a, b, rate_x_base, rate_y_base, spin_rate, traction_unit,
                                 sum);
    }
  }
  for (; strip < end; ++strip) {
    if (moebius) {
      marchStrips<1, true>(strip, a, b, rate_x_base, rate_y_base, spin_rate, traction_unit, sum);
    } else {
      marchStrips<1, false>(strip, a, b, rate_x_base, rate_y_base, spin_rate, traction_unit, sum);
    }
  }
  return sum;
}

CreepForces Fastsim::evaluate(const ContactEllipse& ellipse, double normal_force_n,
                              const Creepages& creepages, double friction_coefficient,
                              double shear_modulus_pa, double poisson_ratio) const {
  return evaluate(ellipse, normal_force_n, creepages, friction_coefficient,
                  kalkerFlexibilities(ellipse, shear_modulus_pa, poisson_ratio));
}

}  // namespace vtd

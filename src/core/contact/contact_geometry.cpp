#include "vehicle_track_dynamics/core/contact/contact_geometry.hpp"

#include <unistd.h>

#include <sys/stat.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double kCoarseStep = 0.5e-3;  // wheel profile sampling of the locus, m
// Table cells whose corner contact points spread by more than kSteepSpread (the contact point
// sweeps fast, e.g. across the flange root) are refined by a local search; corner points more
// than kJumpThreshold apart belong to separate branches (a contact jump inside the cell).
constexpr double kSteepSpread = 0.3e-3;  // m
constexpr double kJumpThreshold = 3e-3;  // m
constexpr double kBranchMargin = 1e-3;   // search margin around a branch, m
constexpr double kBranchStep = 0.1e-3;   // scan step of the local search, m
constexpr double kJumpMargin = 0.3e-3;   // search margin around a branch of a jump cell, m
constexpr double kWidening = 1.5e-3;     // widening of a jump branch's bracket, m
constexpr int kMaxWidenings = 2;
constexpr double kBranchTolerance = 1e-7;  // refinement tolerance, m
constexpr double kFlangeSlope = 0.5;       // wheel slope beyond which yaw is corrected
constexpr double kParabolaStep = 20e-6;    // m
// Bound of the coarse locus sampling (a wheel profile is well under 0.5 m wide): a stack buffer
// keeps the online search free of allocation, since the table falls back to it during steps.
constexpr int kMaxCoarseSamples = 1024;
// How far below the parabola through three coarse samples a refined minimum may lie (m).
constexpr double kParabolaMargin = 5e-6;
// Newton's search for a branch's minimum: its step limit, and the step below which it has
// converged (a tenth of the Brent tolerance, with quadratic convergence far below it).
constexpr int kMaxNewtonSteps = 6;
constexpr double kNewtonConverged = 1e-8;  // m
constexpr double kNoStep = std::numeric_limits<double>::quiet_NaN();

WheelsetPose mirrored(WheelsetPose pose) {
  pose.lateral_m = -pose.lateral_m;
  pose.roll_rad = -pose.roll_rad;
  pose.yaw_rad = -pose.yaw_rad;
  return pose;
}

RailPose mirrored(RailPose pose) {
  pose.lateral_m = -pose.lateral_m;
  pose.roll_rad = -pose.roll_rad;
  return pose;
}

bool finite(const WheelsetPose& w, const RailPose& r) {
  return std::isfinite(w.lateral_m + w.vertical_m + w.roll_rad + w.yaw_rad + r.lateral_m +
                       r.vertical_m + r.roll_rad);
}

// No rail under the wheel: a derailed wheel, or the inputs of a diverging run.
ContactGeometry noContact() {
  ContactGeometry none;
  none.vertical_gap_m = std::numeric_limits<double>::infinity();
  return none;
}

ContactBranches noContactBranches() {
  ContactBranches none;
  none.branch[0] = noContact();
  none.branch[1] = noContact();
  return none;
}

void mirror(ContactGeometry& g) {
  for (Eigen::Vector3d* v : {&g.wheel_point_m, &g.rail_point_m, &g.from_wheelset_centre_m,
                             &g.from_rail_twist_centre_m, &g.normal}) {
    v->y() = -v->y();
  }
}

void mirror(ContactBranches& b) {
  for (int k = 0; k < b.count; ++k) mirror(b.branch[k]);
}

}  // namespace

WheelRailGeometry::PoseTrig WheelRailGeometry::PoseTrig::of(const WheelsetPose& pose) {
  return {std::cos(pose.roll_rad), std::sin(pose.roll_rad), std::cos(pose.yaw_rad),
          std::sin(pose.yaw_rad)};
}

// Axle direction and the two unit vectors normal to it (paper Eq. 20), for yaw then roll, and
// the wheelset centre; with the cosine and sine of the rail's roll, which every rail height of
// the search needs (computed once per wheel rather than per sample).
struct WheelRailGeometry::Axle {
  Eigen::Vector3d axle, down, forward, centre;
  double rail_cos, rail_sin;
  double locus_n2;  // down_x^2 + forward_x^2, the same for every point of the locus
  Axle(const WheelsetPose& pose, double nominal_radius, const RailPose& rail)
      : Axle(pose, nominal_radius, rail, PoseTrig::of(pose)) {}
  Axle(const WheelsetPose& pose, double nominal_radius, const RailPose& rail, const PoseTrig& t)
      : rail_cos(std::cos(rail.roll_rad)), rail_sin(std::sin(rail.roll_rad)) {
    const double cr = t.cos_roll, sr = t.sin_roll, cy = t.cos_yaw, sy = t.sin_yaw;
    axle = {-sy * cr, cy * cr, sr};
    down = {-sy * sr, cy * sr, -cr};
    forward = {cy, sy, 0.0};
    centre = {0.0, pose.lateral_m, nominal_radius + pose.vertical_m};
    locus_n2 = down.x() * down.x() + forward.x() * forward.x();
  }
};

struct WheelRailGeometry::Table {
  double lateral_min, lateral_step, roll_min, roll_step;
  int lateral_count, roll_count;
  std::vector<double> contact_u;  // wheel profile coordinate of the contact, row-major in roll
  std::vector<double> second_u;   // of the second branch, NaN where there is none

  size_t node(int i, int j) const { return static_cast<size_t>(j) * lateral_count + i; }
  double at(int i, int j) const { return contact_u[node(i, j)]; }
  double secondAt(int i, int j) const { return second_u[node(i, j)]; }
};

WheelRailGeometry::WheelRailGeometry(Profile wheel, Profile rail,
                                     const WheelRailPairSettings& settings)
    : settings_(settings), wheel_(std::move(wheel)), rail_(std::move(rail)) {
  const double cant = std::atan(settings_.rail_inclination);
  const double c = std::cos(cant), s = std::sin(cant);
  cant_cos_ = c;
  cant_sin_ = s;
  const double depth = settings_.rail_twist_centre_depth_m;
  // Cant tilts the head toward the gauge side (+s) about the twist centre.
  auto cantPoint = [&](double s0, double h0, double& s1, double& h1) {
    const double h_rel = h0 + depth;
    s1 = s0 * c + h_rel * s;
    h1 = -s0 * s + h_rel * c;
  };
  std::vector<double> s_canted, h_canted;
  for (size_t i = 0; i < rail_.pointsY().size(); ++i) {
    const double y = rail_.pointsY()[i];
    if (y < rail_.minY() || y > rail_.maxY()) continue;  // steep side faces stay out
    double s1, h1;
    cantPoint(y, rail_.pointsZ()[i], s1, h1);
    s_canted.push_back(s1);
    h_canted.push_back(h1);
  }
  canted_rail_ = std::make_unique<Profile>(s_canted, h_canted, ProfileKind::kRail,
                                           rail_.source() + " (canted)");
  // Gauge point: on the canted polyline (side faces included), gauge_depth below the top.
  double top = -kInfinity;
  std::vector<double> s_all, h_all;
  for (size_t i = 0; i < rail_.pointsY().size(); ++i) {
    double s1, h1;
    cantPoint(rail_.pointsY()[i], rail_.pointsZ()[i], s1, h1);
    s_all.push_back(s1);
    h_all.push_back(h1);
    top = std::max(top, h1);
  }
  const double level = top - settings_.gauge_depth_m;
  double gauge_s = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = s_all.size() - 1; i > 0; --i) {
    if ((h_all[i] - level) * (h_all[i - 1] - level) <= 0.0 && h_all[i] != h_all[i - 1]) {
      gauge_s = s_all[i - 1] +
                (level - h_all[i - 1]) * (s_all[i] - s_all[i - 1]) / (h_all[i] - h_all[i - 1]);
      break;
    }
  }
  if (!std::isfinite(gauge_s)) {
    throw ConfigError({rail_.source() + ": the rail profile does not reach " +
                       std::to_string(settings_.gauge_depth_m * 1e3) +
                       " mm below its top on the gauge side, where the gauge is measured"});
  }
  // Left rail: its local s axis points to -y, so the gauge point sits at Y_c - s_g.
  twist_centre_y_m_ = 0.5 * settings_.gauge_m + gauge_s;
  twist_centre_z_m_ = -top;
  taping_line_offset_m_ = 0.5 * settings_.back_to_back_m + settings_.flange_back_from_taping_line_m;
  // The wheel is searched from its field-side end to the flange tip (the highest point of the
  // profile beyond 20 mm toward the flange, if it is an interior maximum); the flange back
  // faces away from the rail. A profile without a flange is searched whole.
  wheel_search_from_m_ = wheel_.minY();
  wheel_search_to_m_ = wheel_.maxY();
  double best = -kInfinity;
  size_t best_index = 0;
  const auto& wheel_y = wheel_.pointsY();
  for (size_t i = 0; i < wheel_y.size(); ++i) {
    if (wheel_y[i] < 0.020 || wheel_y[i] < wheel_.minY() || wheel_y[i] > wheel_.maxY()) continue;
    if (wheel_.pointsZ()[i] > best) {
      best = wheel_.pointsZ()[i];
      best_index = i;
    }
  }
  if (best_index > 0 && wheel_y[best_index] > 0.020 && wheel_y[best_index] < wheel_.maxY() &&
      wheel_y[best_index - 1] >= 0.020) {
    wheel_search_to_m_ = wheel_y[best_index];
  }
}

bool WheelRailGeometry::railCoordinateAt(double y_abs, const Axle& axle, const RailPose& rail,
                                         double& s) const {
  const double cy = twist_centre_y_m_ + rail.lateral_m;
  const double cr = axle.rail_cos, sr = axle.rail_sin;
  // Absolute Y = cy - s cos(phi) - h(s) sin(phi); solve for s by fixed-point iteration. The
  // contraction factor is slope * sin(phi), below 1e-3, so one step from h at the crown leaves
  // an error below 1e-9 m.
  s = (cy - y_abs - canted_rail_->height(cy - y_abs) * sr) / cr;
  return !(s < canted_rail_->minY() || s > canted_rail_->maxY());  // else no rail: no contact
}

double WheelRailGeometry::railHeightAt(double y_abs, const Axle& axle, const RailPose& rail) const {
  double s;
  if (!railCoordinateAt(y_abs, axle, rail, s)) return -kInfinity;
  return twist_centre_z_m_ + rail.vertical_m - s * axle.rail_sin +
         canted_rail_->height(s) * axle.rail_cos;
}

double WheelRailGeometry::railHeightAt(double y_abs, const Axle& axle, const RailPose& rail,
                                       double& s_out, ProfileSample& head_out) const {
  double s;
  if (!railCoordinateAt(y_abs, axle, rail, s)) return -kInfinity;
  s_out = s;
  head_out = canted_rail_->sample(s);
  return twist_centre_z_m_ + rail.vertical_m - s * axle.rail_sin +
         head_out.height_m * axle.rail_cos;
}

ContactGeometry WheelRailGeometry::solve(WheelSide side, const WheelsetPose& wheelset,
                                         const RailPose& rail) const {
  // The lowest minimum only: a negative window skips the search for a second one.
  return solveBranches(side, wheelset, rail, -1.0).branch[0];
}

ContactBranches WheelRailGeometry::solveBranches(WheelSide side, const WheelsetPose& wheelset,
                                                 const RailPose& rail) const {
  return solveBranches(side, wheelset, rail, settings_.second_branch_window_m);
}

ContactBranches WheelRailGeometry::solveBranches(WheelSide side, const WheelsetPose& wheelset,
                                                 const RailPose& rail, double window) const {
  if (!finite(wheelset, rail)) return noContactBranches();
  if (side == WheelSide::kLeft) return solveLeftBranches(wheelset, rail, window);
  ContactBranches result = solveLeftBranches(mirrored(wheelset), mirrored(rail), window);
  mirror(result);
  return result;
}

namespace {

// Eq. (19): on the circle at axial position b, the point whose surface normal
// (radial - dr/db axle) has no longitudinal component: radial_x = dr/db axle_x. Root of
// a cos(theta) + f sin(theta) = target near theta = 0 (the lowest point), with a = down_x,
// f = forward_x, n2 = a^2 + f^2 and w = sqrt(n2 - target^2): cos = (a t + f w)/n2,
// sin = (f t - a w)/n2; radial = cos down + sin forward.
struct LocusAngle {
  double cos, sin;
};

LocusAngle locusAngle(double a, double f, double axle_x, double n2, double wheel_slope) {
  const double dr_db = -wheel_slope;
  const double target = dr_db * axle_x;
  const double w = std::sqrt(std::max(0.0, n2 - target * target));
  return {(a * target + f * w) / n2, (f * target - a * w) / n2};
}

}  // namespace

Eigen::Vector3d WheelRailGeometry::locusPoint(double u, const Axle& axle,
                                              const ProfileSample& wheel_sample,
                                              Eigen::Vector3d& radial) const {
  const double b = taping_line_offset_m_ - u;
  const LocusAngle angle =
      locusAngle(axle.down.x(), axle.forward.x(), axle.axle.x(), axle.locus_n2, wheel_sample.slope);
  radial = angle.cos * axle.down + angle.sin * axle.forward;
  return axle.centre + b * axle.axle +
         (settings_.nominal_wheel_radius_m + wheel_sample.height_m) * radial;
}

void WheelRailGeometry::locusPointYZ(double u, const Axle& axle, const ProfileSample& wheel_sample,
                                     double& y, double& z) const {
  // locusPoint() component by component, in its order of operations (the same bits).
  const double b = taping_line_offset_m_ - u;
  const LocusAngle angle =
      locusAngle(axle.down.x(), axle.forward.x(), axle.axle.x(), axle.locus_n2, wheel_sample.slope);
  const double r = settings_.nominal_wheel_radius_m + wheel_sample.height_m;
  y = axle.centre.y() + b * axle.axle.y() +
      r * (angle.cos * axle.down.y() + angle.sin * axle.forward.y());
  z = axle.centre.z() + b * axle.axle.z() +
      r * (angle.cos * axle.down.z() + angle.sin * axle.forward.z());
}

double WheelRailGeometry::gapAt(double u, const Axle& axle, const RailPose& rail,
                                const ProfileSample& wheel_at_u) const {
  double y, z;
  locusPointYZ(u, axle, wheel_at_u, y, z);
  return z - railHeightAt(y, axle, rail);
}

double WheelRailGeometry::gapAt(double u, const Axle& axle, const RailPose& rail) const {
  return gapAt(u, axle, rail, wheel_.sample(u));
}

double WheelRailGeometry::newtonStep(double u, const Axle& axle, const RailPose& rail,
                                     const ProfileSample& wheel) const {
  // Newton on dg/du = 0 with g(u) = P_z(u) - Z_rail(P_y(u)), derivatives from the profile
  // splines: P'(u) = -axle + z_w' down, P'' = z_w'' down (the locus at zero yaw), and the rail's
  // Z'(Y), Z''(Y) from its parametric form Y(s), Z(s).
  const double cr = axle.rail_cos, sr = axle.rail_sin;
  double y, z;
  locusPointYZ(u, axle, wheel, y, z);
  double s = 0.0;
  ProfileSample head;
  if (!std::isfinite(railHeightAt(y, axle, rail, s, head))) return kNoStep;
  const double dy_ds = -cr - head.slope * sr;
  const double rail_slope = (-sr + head.slope * cr) / dy_ds;
  const double rail_curvature = -head.second_derivative / (dy_ds * dy_ds * dy_ds);
  const Eigen::Vector3d dp = -axle.axle + wheel.slope * axle.down;
  const Eigen::Vector3d ddp = wheel.second_derivative * axle.down;
  const double first = dp.z() - rail_slope * dp.y();
  const double second = ddp.z() - rail_curvature * dp.y() * dp.y() - rail_slope * ddp.y();
  if (!(second > 0.0)) return kNoStep;
  return -first / second;
}

double WheelRailGeometry::newtonRefine(double u, const Axle& axle, const RailPose& rail,
                                       const ProfileSample* wheel_at_u) const {
  // Two steps from the interpolated point.
  for (int iteration = 0; iteration < 2; ++iteration) {
    const ProfileSample wheel =
        iteration == 0 && wheel_at_u != nullptr ? *wheel_at_u : wheel_.sample(u);
    const double step = newtonStep(u, axle, rail, wheel);
    if (std::isnan(step)) return u;
    u = std::clamp(u + step, wheel_search_from_m_, wheel_search_to_m_);
  }
  return u;
}

bool WheelRailGeometry::newtonMinimum(double start, double lo, double hi, const Axle& axle,
                                      const RailPose& rail, double& u) const {
  // Converged means a last step below kNewtonConverged, inside the bracket by more than the
  // margin at which refine() would report a minimum at the bracket's end. Every step is taken
  // where the gap is convex, so the point is a local minimum, as Brent's search would find.
  u = start;
  for (int iteration = 0; iteration < kMaxNewtonSteps; ++iteration) {
    const double step = newtonStep(u, axle, rail, wheel_.sample(u));
    if (std::isnan(step)) return false;
    u += step;
    if (!(u - lo > 2 * kBranchTolerance && hi - u > 2 * kBranchTolerance)) return false;
    if (std::abs(step) <= kNewtonConverged) return true;
  }
  return false;
}

double WheelRailGeometry::refine(double lo, double hi, double tolerance, const Axle& axle,
                                 const RailPose& rail) const {
  // Brent's minimisation: parabolic steps through the three best points where they are
  // trustworthy, golden-section steps otherwise. The gap is a smooth spline function along the
  // wheel, so on the random run it takes 13 evaluations per call where golden section took 22
  // (12 against 31 at the table's 1 nm). It stops when the bracket around the best point is at most
  // `tolerance` wide, as golden section did, so a minimum at the bracket's end is still seen within
  // 2 tolerance of it.
  constexpr double kGoldenFraction = 0.3819660112501051;  // (3 - sqrt(5)) / 2
  const double step_floor = 0.25 * tolerance;
  double x = lo + kGoldenFraction * (hi - lo);
  double w = x, v = x;
  double gx = gapAt(x, axle, rail);
  double gw = gx, gv = gx;
  double step = 0.0, previous_step = 0.0;
  for (;;) {
    const double middle = 0.5 * (lo + hi);
    if (std::abs(x - middle) <= 2.0 * step_floor - 0.5 * (hi - lo)) break;
    bool parabolic = false;
    if (std::abs(previous_step) > step_floor) {
      const double r = (x - w) * (gx - gv);
      double q = (x - v) * (gx - gw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double older_step = previous_step;
      previous_step = step;
      // Accept the parabola's vertex only inside the bracket and if the step shrinks fast
      // enough; a NaN or infinite gap fails these comparisons and falls back to golden section.
      if (std::abs(p) < std::abs(0.5 * q * older_step) && p > q * (lo - x) && p < q * (hi - x)) {
        step = p / q;
        const double at = x + step;
        if (at - lo < 2.0 * step_floor || hi - at < 2.0 * step_floor)
          step = x < middle ? step_floor : -step_floor;
        parabolic = true;
      }
    }
    if (!parabolic) {
      previous_step = x < middle ? hi - x : lo - x;
      step = kGoldenFraction * previous_step;
    }
    const double at =
        std::abs(step) >= step_floor ? x + step : x + (step > 0.0 ? step_floor : -step_floor);
    const double g = gapAt(at, axle, rail);
    if (g <= gx) {
      (at < x ? hi : lo) = x;
      v = w;
      gv = gw;
      w = x;
      gw = gx;
      x = at;
      gx = g;
    } else {
      (at < x ? lo : hi) = at;
      if (g <= gw || w == x) {
        v = w;
        gv = gw;
        w = at;
        gw = g;
      } else if (g <= gv || v == x || v == w) {
        v = at;
        gv = g;
      }
    }
  }
  return x;
}

double WheelRailGeometry::scanRefine(double from, double to, double step, const Axle& axle,
                                     const RailPose& rail) const {
  const int steps = std::max(2, static_cast<int>(std::ceil((to - from) / step)));
  double scan_best = from, scan_gap = kInfinity;
  for (int k = 0; k <= steps; ++k) {
    const double at = from + (to - from) * k / steps;
    const double g = gapAt(at, axle, rail);
    if (g < scan_gap) {
      scan_gap = g;
      scan_best = at;
    }
  }
  const double h = (to - from) / steps;
  return refine(std::max(from, scan_best - h), std::min(to, scan_best + h), kBranchTolerance, axle,
                rail);
}

void WheelRailGeometry::evaluateLeft(double u, const Axle& axle, const RailPose& rail,
                                     const ProfileSample* wheel_at_u,
                                     ContactGeometry& result) const {
  const ProfileSample wheel_sample = wheel_at_u != nullptr ? *wheel_at_u : wheel_.sample(u);
  Eigen::Vector3d radial;
  const Eigen::Vector3d p = locusPoint(u, axle, wheel_sample, radial);
  double s = 0.0;
  ProfileSample head;
  const double rail_z = railHeightAt(p.y(), axle, rail, s, head);
  if (!std::isfinite(rail_z)) head = canted_rail_->sample(s);  // off the rail: s = 0, as before
  result.vertical_gap_m = p.z() - rail_z;
  result.wheel_point_m = p;
  result.rail_point_m = Eigen::Vector3d(p.x(), p.y(), rail_z);
  result.from_wheelset_centre_m = p - axle.centre;
  result.from_rail_twist_centre_m =
      Eigen::Vector3d(p.x(), p.y() - (twist_centre_y_m_ + rail.lateral_m),
                      rail_z - (twist_centre_z_m_ + rail.vertical_m));
  result.wheel_profile_y_m = u;
  // Rail profile coordinate in the un-canted frame of the file.
  result.rail_profile_y_m = s * cant_cos_ - head.height_m * cant_sin_;
  result.rolling_radius_m = settings_.nominal_wheel_radius_m + wheel_sample.height_m;
  // Normal from the rail into the wheel: minus the wheel's outward normal.
  result.normal = -(radial + wheel_sample.slope * axle.axle).normalized();
  result.contact_angle_rad = std::atan2(-result.normal.y(), result.normal.z());
  result.wheel_profile_slope = wheel_sample.slope;
  result.wheel_lateral_curvature_per_m = wheel_sample.crownCurvature();
  result.rail_lateral_curvature_per_m = head.crownCurvature();
  result.from_table = false;
}

ContactBranches WheelRailGeometry::solveLeftBranches(const WheelsetPose& wheelset,
                                                     const RailPose& rail, double window) const {
  const Axle axle(wheelset, settings_.nominal_wheel_radius_m, rail);
  // Coarse sampling of the locus (Eq. 21), then Brent's refinement around the best
  // sample: the interpolation between profile points of step 4.
  const double span = wheel_search_to_m_ - wheel_search_from_m_;
  const int samples =
      std::min(kMaxCoarseSamples - 1, std::max(2, static_cast<int>(std::ceil(span / kCoarseStep))));
  const double step = span / samples;
  std::array<double, kMaxCoarseSamples> gaps;
  int best = -1;
  double best_gap = kInfinity;
  for (int i = 0; i <= samples; ++i) {
    const double g = gapAt(wheel_search_from_m_ + i * step, axle, rail);
    gaps[i] = g;
    if (g < best_gap) {
      best_gap = g;
      best = i;
    }
  }
  if (best < 0) return noContactBranches();  // no rail under any part of the wheel
  const auto refineAround = [&](int i) {
    const double lo = wheel_search_from_m_ + std::max(0, i - 1) * step;
    const double hi = wheel_search_from_m_ + std::min(samples, i + 1) * step;
    return refine(lo, hi, 1e-9, axle, rail);
  };
  ContactBranches result;
  const double first_u = refineAround(best);
  evaluateLeft(first_u, axle, rail, nullptr, result.branch[0]);
  result.count = 1;
  if (window < 0.0) return result;
  // The second branch: the lowest other interior local minimum of the samples, refined, at
  // least kJumpThreshold along the wheel from the first and within the window above it. The
  // measured profiles ripple, so the samples have many shallow minima: only those whose
  // parabola through three samples comes within the window (plus a margin for the parabola's
  // error) are refined.
  const double first_gap = result.branch[0].vertical_gap_m;
  double second_u = 0.0, second_gap = first_gap + window;
  bool second = false;
  for (int i = 1; i < samples; ++i) {
    if (i == best || !(gaps[i] <= gaps[i - 1] && gaps[i] <= gaps[i + 1])) continue;
    if (std::abs(wheel_search_from_m_ + i * step - first_u) < kJumpThreshold - step) continue;
    const double curvature = gaps[i + 1] - 2.0 * gaps[i] + gaps[i - 1];
    const double slope = gaps[i + 1] - gaps[i - 1];
    const double estimate = curvature > 0.0 ? gaps[i] - slope * slope / (8.0 * curvature) : gaps[i];
    if (estimate > second_gap + kParabolaMargin) continue;
    const double u = refineAround(i);
    if (std::abs(u - first_u) < kJumpThreshold) continue;
    const double g = gapAt(u, axle, rail);
    if (g <= second_gap) {
      second_gap = g;
      second_u = u;
      second = true;
    }
  }
  if (second) {
    evaluateLeft(second_u, axle, rail, nullptr, result.branch[1]);
    result.count = 2;
  }
  return result;
}

void WheelRailGeometry::tabulate(double lateral_range_m, double lateral_step_m,
                                 double roll_range_rad, double roll_step_rad) {
  auto table = std::make_shared<Table>();
  table->lateral_count = 2 * static_cast<int>(std::lround(lateral_range_m / lateral_step_m)) + 1;
  table->roll_count = 2 * static_cast<int>(std::lround(roll_range_rad / roll_step_rad)) + 1;
  table->lateral_step = lateral_step_m;
  table->roll_step = roll_step_rad;
  table->lateral_min = -0.5 * (table->lateral_count - 1) * lateral_step_m;
  table->roll_min = -0.5 * (table->roll_count - 1) * roll_step_rad;
  const size_t nodes = static_cast<size_t>(table->lateral_count) * table->roll_count;
  table->contact_u.resize(nodes);
  table->second_u.assign(nodes, std::numeric_limits<double>::quiet_NaN());
  for (int j = 0; j < table->roll_count; ++j) {
    for (int i = 0; i < table->lateral_count; ++i) {
      WheelsetPose pose;
      pose.lateral_m = table->lateral_min + i * lateral_step_m;
      pose.roll_rad = table->roll_min + j * roll_step_rad;
      const ContactBranches branches =
          solveLeftBranches(pose, RailPose{}, settings_.second_branch_table_window_m);
      table->contact_u[table->node(i, j)] = branches.branch[0].wheel_profile_y_m;
      if (branches.count == 2)
        table->second_u[table->node(i, j)] = branches.branch[1].wheel_profile_y_m;
    }
  }
  table_ = table;
}

namespace {

// FNV-1a over bytes: the cache key of a table's inputs and the checksum of its contents.
struct Fnv1a {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  void add(const void* data, size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 0x100000001b3ull;
  }
  void add(double value) { add(&value, sizeof value); }
  void add(const std::vector<double>& values) {
    add(values.data(), values.size() * sizeof(double));
  }
  void add(const char* text) { add(text, std::strlen(text)); }
};

constexpr char kTableMagic[8] = {'V', 'T', 'D', 'C', 'T', 'A', 'B', '1'};
// A table is valid for the search code that built it: any rebuild of this file is a new key.
constexpr const char* kSearchBuild = __DATE__ " " __TIME__ " " __FILE__;

struct TableFileHeader {
  char magic[8];
  std::uint64_t key;
  std::int32_t lateral_count, roll_count;
  double lateral_min, lateral_step, roll_min, roll_step;
  std::uint64_t checksum;  // of contact_u then second_u
};

std::uint64_t checksumOf(const std::vector<double>& first, const std::vector<double>& second) {
  Fnv1a sum;
  sum.add(first);
  sum.add(second);
  return sum.hash;
}

// Every rebuild of the search makes a new key, so old tables pile up: keep the newest few.
void pruneTableCache(const std::string& directory) {
  constexpr size_t kKeptTables = 16;
  std::error_code error;
  std::vector<std::pair<std::filesystem::file_time_type, std::filesystem::path>> tables;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("contact_table_", 0) != 0 || entry.path().extension() != ".bin") continue;
    tables.emplace_back(entry.last_write_time(error), entry.path());
  }
  if (tables.size() <= kKeptTables) return;
  std::sort(tables.begin(), tables.end());
  for (size_t i = 0; i + kKeptTables < tables.size(); ++i)
    std::filesystem::remove(tables[i].second, error);
}

}  // namespace

std::string defaultTableCacheDirectory() {
  if (const char* own = std::getenv("VTD_CACHE_DIR")) return own;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return std::string(xdg) + "/vehicle_track_dynamics";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::string(home) + "/.cache/vehicle_track_dynamics";
  return "";
}

WheelRailGeometry::TableSource WheelRailGeometry::tabulateCached(const std::string& directory) {
  Fnv1a key;
  key.add(kSearchBuild);
  for (const double v :
       {kTableLateralRangeM, kTableLateralStepM, kTableRollRangeRad, kTableRollStepRad})
    key.add(v);
  const WheelRailPairSettings& p = settings_;
  for (const double v :
       {p.nominal_wheel_radius_m, p.back_to_back_m, p.gauge_m, p.gauge_depth_m, p.rail_inclination,
        p.rail_twist_centre_depth_m, p.flange_back_from_taping_line_m, p.second_branch_window_m,
        p.second_branch_table_window_m})
    key.add(v);
  for (const Profile* profile : {&wheel_, &rail_}) {
    key.add(profile->pointsY());
    key.add(profile->pointsZ());
    key.add(profile->minY());
    key.add(profile->maxY());
  }
  char name[64];
  std::snprintf(name, sizeof name, "/contact_table_%016llx.bin",
                static_cast<unsigned long long>(key.hash));
  const std::string path = directory.empty() ? "" : directory + name;

  if (!path.empty()) {
    std::ifstream in(path, std::ios::binary);
    TableFileHeader header{};
    if (in.read(reinterpret_cast<char*>(&header), sizeof header) &&
        std::memcmp(header.magic, kTableMagic, sizeof kTableMagic) == 0 && header.key == key.hash &&
        header.lateral_count > 1 && header.roll_count > 1 && header.lateral_count < 100000 &&
        header.roll_count < 100000) {
      auto table = std::make_shared<Table>();
      table->lateral_count = header.lateral_count;
      table->roll_count = header.roll_count;
      table->lateral_min = header.lateral_min;
      table->lateral_step = header.lateral_step;
      table->roll_min = header.roll_min;
      table->roll_step = header.roll_step;
      const size_t nodes = static_cast<size_t>(header.lateral_count) * header.roll_count;
      table->contact_u.resize(nodes);
      table->second_u.resize(nodes);
      const auto bytes = static_cast<std::streamsize>(nodes * sizeof(double));
      if (in.read(reinterpret_cast<char*>(table->contact_u.data()), bytes) &&
          in.read(reinterpret_cast<char*>(table->second_u.data()), bytes) &&
          in.peek() == std::char_traits<char>::eof() &&
          checksumOf(table->contact_u, table->second_u) == header.checksum) {
        table_ = table;
        return TableSource::kCache;
      }
    }
  }

  tabulate();
  if (path.empty()) return TableSource::kBuilt;
  // Written to a private name and renamed, so that a reader never sees half a file.
  const std::string parent = directory.substr(0, directory.find_last_of('/'));
  if (!parent.empty()) ::mkdir(parent.c_str(), 0755);
  ::mkdir(directory.c_str(), 0755);
  const std::string temporary = path + "." + std::to_string(::getpid()) + ".tmp";
  TableFileHeader header{};
  std::memcpy(header.magic, kTableMagic, sizeof kTableMagic);
  header.key = key.hash;
  header.lateral_count = table_->lateral_count;
  header.roll_count = table_->roll_count;
  header.lateral_min = table_->lateral_min;
  header.lateral_step = table_->lateral_step;
  header.roll_min = table_->roll_min;
  header.roll_step = table_->roll_step;
  header.checksum = checksumOf(table_->contact_u, table_->second_u);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    const auto bytes = static_cast<std::streamsize>(table_->contact_u.size() * sizeof(double));
    out.write(reinterpret_cast<const char*>(&header), sizeof header);
    out.write(reinterpret_cast<const char*>(table_->contact_u.data()), bytes);
    out.write(reinterpret_cast<const char*>(table_->second_u.data()), bytes);
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      return TableSource::kBuilt;
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) std::remove(temporary.c_str());
  pruneTableCache(directory);
  return TableSource::kBuilt;
}

ContactGeometry WheelRailGeometry::lookup(WheelSide side, const WheelsetPose& wheelset_in,
                                          const RailPose& rail_in) const {
  return lookupBranches(side, wheelset_in, rail_in, PoseTrig::of(wheelset_in)).branch[0];
}

ContactBranches WheelRailGeometry::lookupBranches(WheelSide side, const WheelsetPose& wheelset_in,
                                                  const RailPose& rail_in) const {
  return lookupBranches(side, wheelset_in, rail_in, PoseTrig::of(wheelset_in));
}

ContactBranches WheelRailGeometry::lookupBranches(WheelSide side, const WheelsetPose& wheelset_in,
                                                  const RailPose& rail_in,
                                                  const PoseTrig& trig_in) const {
  if (!table_ || !finite(wheelset_in, rail_in)) return solveBranches(side, wheelset_in, rail_in);
  const bool right = side == WheelSide::kRight;
  const WheelsetPose wheelset = right ? mirrored(wheelset_in) : wheelset_in;
  const RailPose rail = right ? mirrored(rail_in) : rail_in;
  // The mirror negates roll and yaw: cos is even and sin odd, exactly so in floating point.
  const PoseTrig trig =
      right ? PoseTrig{trig_in.cos_roll, -trig_in.sin_roll, trig_in.cos_yaw, -trig_in.sin_yaw}
            : trig_in;
  // The wheel's pose relative to the rail, expressed as a pose over an undisplaced rail.
  const double r0 = settings_.nominal_wheel_radius_m;
  const double vy = wheelset.lateral_m - (twist_centre_y_m_ + rail.lateral_m);
  const double vz = r0 + wheelset.vertical_m - (twist_centre_z_m_ + rail.vertical_m);
  const Axle axle(wheelset, r0, rail, trig);
  const double cr = axle.rail_cos, sr = axle.rail_sin;
  const double lateral = cr * vy + sr * vz + twist_centre_y_m_;
  const double roll = wheelset.roll_rad - rail.roll_rad;
  const Table& t = *table_;
  const double fi = (lateral - t.lateral_min) / t.lateral_step;
  const double fj = (roll - t.roll_min) / t.roll_step;
  const int i = static_cast<int>(std::floor(fi)), j = static_cast<int>(std::floor(fj));
  if (i < 0 || j < 0 || i + 1 >= t.lateral_count || j + 1 >= t.roll_count) {
    return solveBranches(side, wheelset_in, rail_in);
  }
  const std::array<double, 4> firsts = {t.at(i, j), t.at(i + 1, j), t.at(i, j + 1),
                                        t.at(i + 1, j + 1)};
  // The corners' contact coordinates of both branches, for the brackets below.
  std::array<double, 8> corners;
  int count = 0;
  for (double u : firsts) corners[count++] = u;
  for (double u :
       {t.secondAt(i, j), t.secondAt(i + 1, j), t.secondAt(i, j + 1), t.secondAt(i + 1, j + 1)}) {
    if (!std::isnan(u)) corners[count++] = u;
  }
  const double wi = fi - i, wj = fj - j;
  const auto bilinear = [&](const std::array<double, 4>& v) {
    return (1 - wi) * (1 - wj) * v[0] + wi * (1 - wj) * v[1] + (1 - wi) * wj * v[2] +
           wi * wj * v[3];
  };
  const double interpolated = bilinear(firsts);
  const double fallback_u = *std::min_element(firsts.begin(), firsts.end());
  const auto [low, high] = std::minmax_element(firsts.begin(), firsts.end());
  ContactBranches result;
  std::array<double, 2> chosen_u = {interpolated, 0.0};
  bool unchecked = false;  // u is a sole branch's candidate whose gap was not compared
  // The wheel's sample at chosen_u[k] where the choice took one, for evaluateLeft to reuse.
  std::array<ProfileSample, 2> chosen_sample;
  std::array<bool, 2> sampled = {false, false};
  // The table is built without yaw. On the flange, where a micrometre along the profile is
  // several micrometres of height, yaw's shift of the contact is corrected by one parabolic
  // step of the gap around the interpolated point.
  const auto correctForYaw = [&](double& u, int k) {
    if (wheelset.yaw_rad == 0.0) return;
    const ProfileSample at_u = wheel_.sample(u);
    if (std::abs(at_u.slope) > kFlangeSlope) {
      const double h = kParabolaStep;
      const double gm = gapAt(u - h, axle, rail), g0 = gapAt(u, axle, rail, at_u),
                   gp = gapAt(u + h, axle, rail);
      const double curvature = gm - 2 * g0 + gp;
      if (curvature > 0.0) {
        u += std::clamp(0.5 * h * (gm - gp) / curvature, -h, h);
        return;
      }
    }
    chosen_sample[k] = at_u;
    sampled[k] = true;
  };
  // Two branches at every corner, each moving slowly: each is interpolated like a single one,
  // the side nearer the field (lower u) with its kind and the other with its own.
  std::array<double, 4> field_side, flange_side;
  bool two_smooth = count == 8;
  for (int c = 0; c < 4 && two_smooth; ++c) {
    field_side[c] = std::min(corners[c], corners[c + 4]);
    flange_side[c] = std::max(corners[c], corners[c + 4]);
  }
  // A branch whose corners spread is refined like a steep single branch on the tread (Newton
  // from the interpolated point); a steep branch on the flange root needs the scan below.
  const auto branchAt = [&](const std::array<double, 4>& v, int k) {
    double& u = chosen_u[k];
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    u = bilinear(v);
    if (*hi - *lo < kSteepSpread) {
      correctForYaw(u, k);
      return true;
    }
    const ProfileSample at_u = wheel_.sample(u);
    if (std::abs(at_u.slope) >= kFlangeSlope) return false;
    u = newtonRefine(u, axle, rail, &at_u);
    return true;
  };
  if (two_smooth) {
    two_smooth = *std::min_element(flange_side.begin(), flange_side.end()) -
                         *std::max_element(field_side.begin(), field_side.end()) >=
                     kJumpThreshold &&
                 branchAt(field_side, 0) && branchAt(flange_side, 1);
  }
  // A failed pair falls through to the branch search below, which chooses u afresh.
  if (!two_smooth) sampled = {false, false};
  if (count == 4 && *high - *low < kSteepSpread) {
    result.count = 1;
    correctForYaw(chosen_u[0], 0);
  } else if (two_smooth) {
    result.count = 2;
  } else {
    // The contact point sweeps fast, jumps inside this cell, or has a second branch: each
    // branch of corner solutions is refined locally, and the two lowest are kept.
    // Insertion sort of at most eight values (std::sort on a partial range of a std::array trips
    // GCC 12's -Warray-bounds).
    for (int a = 1; a < count; ++a) {
      for (int b = a; b > 0 && corners[b] < corners[b - 1]; --b)
        std::swap(corners[b], corners[b - 1]);
    }
    const bool jump = corners[count - 1] - corners[0] >= kJumpThreshold;
    std::array<double, 2> best_gap = {kInfinity, kInfinity};
    chosen_u = {corners[0], corners[0]};
    int found = 0;
    for (int first = 0; first < count;) {
      int last = first;
      while (last + 1 < count && corners[last + 1] - corners[last] < kJumpThreshold) ++last;
      double candidate;
      if (jump) {
        // A branch of a jump cell (usually the tread): a local minimum near its corners. On a
        // near-conformal tread the branch moves by millimetres per milliradian, faster than the
        // margin, so a minimum at the bracket's end lies outside it: the bracket is widened
        // toward it (short of the neighbouring branch), then only the search finds it.
        double from = corners[first] - kJumpMargin, to = corners[last] + kJumpMargin;
        const double lowest = first > 0 ? corners[first - 1] + kJumpMargin : wheel_search_from_m_;
        const double highest =
            last + 1 < count ? corners[last + 1] - kJumpMargin : wheel_search_to_m_;
        bool drained = false;
        // Newton from the branch's corners finds its minimum, inside the bracket or where the
        // widening below would reach, in about four steps where Brent's search takes a dozen
        // gaps or more; where Newton does not converge there, Brent and the widening search.
        const bool interior = newtonMinimum(0.5 * (corners[first] + corners[last]), lowest, highest,
                                            axle, rail, candidate);
        for (int widening = 0; !interior; ++widening) {
          candidate = refine(from, to, kBranchTolerance, axle, rail);
          const bool at_low = candidate - from < 2 * kBranchTolerance;
          const bool at_high = to - candidate < 2 * kBranchTolerance;
          if (!at_low && !at_high) break;
          if (widening == kMaxWidenings || (at_low && from <= lowest) ||
              (at_high && to >= highest)) {
            // The branch sweeps beyond the widened bracket: the stretch beyond the bracket's end,
            // where the gap still falls, up to the neighbouring branch (or the wheel's end) is
            // searched as the online search searches the wheel, by samples and a refinement at
            // the lowest. A minimum that is still at a neighbour's limit lies in that
            // neighbour's basin: this branch has drained into it and has no minimum of its own.
            candidate = scanRefine(at_low ? lowest : candidate, at_high ? highest : candidate,
                                   kCoarseStep, axle, rail);
            drained = (first > 0 && candidate - lowest < 2 * kBranchTolerance) ||
                      (last + 1 < count && highest - candidate < 2 * kBranchTolerance);
            break;
          }
          if (at_low) from = std::max(lowest, from - kWidening);
          if (at_high) to = std::min(highest, to + kWidening);
        }
        if (drained) {
          first = last + 1;
          continue;
        }
      } else if (std::abs(wheel_.sample(0.5 * (corners[first] + corners[last])).slope) <
                 kFlangeSlope) {
        // A steep cell on the tread: the contact point sweeps fast but the gap has one minimum.
        candidate = newtonRefine(interpolated, axle, rail);
      } else {
        // A steep cell on the flange root: the gap can have several shallow minima, so scan.
        candidate = scanRefine(std::max(wheel_search_from_m_, corners[first] - kBranchMargin),
                               std::min(wheel_search_to_m_, corners[last] + kBranchMargin),
                               kBranchStep, axle, rail);
      }
      const bool only = first == 0 && last + 1 == count;
      first = last + 1;
      if (only) {
        // The only branch: its gap decides nothing unless it is not finite, which the exact
        // evaluation below shows too (it computes the same gap); then u falls back as before.
        chosen_u[0] = candidate;
        found = 1;
        unchecked = true;
        break;
      }
      const double g = gapAt(candidate, axle, rail);
      if (g < best_gap[0]) {
        best_gap[1] = best_gap[0];
        chosen_u[1] = chosen_u[0];
        best_gap[0] = g;
        chosen_u[0] = candidate;
      } else if (g < best_gap[1]) {
        best_gap[1] = g;
        chosen_u[1] = candidate;
      }
      ++found;
    }
    if (found == 0) return solveBranches(side, wheelset_in, rail_in);  // every branch drained
    result.count = 1;
    if (found >= 2 && best_gap[1] - best_gap[0] <= settings_.second_branch_window_m &&
        std::abs(chosen_u[1] - chosen_u[0]) >= 0.5 * kJumpThreshold) {
      result.count = 2;
    }
  }
  // Evaluate the geometry exactly at the interpolated contact coordinate: the gap is stationary
  // there, so its error is second order in the interpolation error of u.
  if (two_smooth) {
    // Order the interpolated pair by gap (the same gap evaluateLeft computes); the upper one is
    // evaluated in full only within the window.
    const double field_gap = gapAt(chosen_u[0], axle, rail);
    const double flange_gap = gapAt(chosen_u[1], axle, rail);
    if (flange_gap < field_gap) {
      std::swap(chosen_u[0], chosen_u[1]);
      std::swap(chosen_sample[0], chosen_sample[1]);
      std::swap(sampled[0], sampled[1]);
    }
    if (!(std::abs(flange_gap - field_gap) <= settings_.second_branch_window_m)) result.count = 1;
  }
  for (int k = 0; k < result.count; ++k) {
    ContactGeometry& g = result.branch[k];
    evaluateLeft(chosen_u[k], axle, rail, sampled[k] ? &chosen_sample[k] : nullptr, g);
    if (k == 0 && unchecked && !(g.vertical_gap_m < kInfinity))
      evaluateLeft(fallback_u, axle, rail, nullptr, g);
    if (!std::isfinite(g.vertical_gap_m)) return solveBranches(side, wheelset_in, rail_in);
    g.from_table = true;
  }
  if (right) mirror(result);
  return result;
}

RigidWheelsetContact WheelRailGeometry::solveRigid(double lateral_m, double yaw_rad) const {
  // Gaps change exactly by the vertical shift, so only the roll needs iterating: secant on
  // gap_left - gap_right = 0, then the vertical position closes both gaps.
  WheelsetPose pose;
  pose.lateral_m = lateral_m;
  pose.yaw_rad = yaw_rad;
  auto imbalance = [&](double roll) {
    pose.roll_rad = roll;
    return solve(WheelSide::kLeft, pose, {}).vertical_gap_m -
           solve(WheelSide::kRight, pose, {}).vertical_gap_m;
  };
  double roll0 = 0.0, roll1 = 1e-4;
  double f0 = imbalance(roll0), f1 = imbalance(roll1);
  for (int iteration = 0; iteration < 60 && std::abs(f1) > 1e-11; ++iteration) {
    if (f1 == f0) break;
    const double roll2 = roll1 - f1 * (roll1 - roll0) / (f1 - f0);
    roll0 = roll1;
    f0 = f1;
    roll1 = std::clamp(roll2, -0.05, 0.05);
    f1 = imbalance(roll1);
  }
  RigidWheelsetContact result;
  result.lateral_m = lateral_m;
  result.roll_rad = roll1;
  pose.roll_rad = roll1;
  const double gap = solve(WheelSide::kLeft, pose, {}).vertical_gap_m;
  pose.vertical_m = -gap;
  result.vertical_m = pose.vertical_m;
  result.left = solve(WheelSide::kLeft, pose, {});
  result.right = solve(WheelSide::kRight, pose, {});
  return result;
}

double WheelRailGeometry::equivalentConicity(double amplitude_m) const {
  // Delta r(y) on a fine grid, then the Klingel motion by a fixed-step integration in distance.
  const double range = amplitude_m * 1.05 + 1e-4;
  const int points = 401;
  std::vector<double> ys(points), dr(points);
  for (int i = 0; i < points; ++i) {
    ys[i] = -range + 2.0 * range * i / (points - 1);
    dr[i] = solveRigid(ys[i]).rollingRadiusDifference();
  }
  auto deltaR = [&](double y) {
    const double f = std::clamp((y + range) / (2.0 * range) * (points - 1), 0.0, points - 1.0001);
    const int i = static_cast<int>(f);
    return dr[i] + (f - i) * (dr[i + 1] - dr[i]);
  };
  const RigidWheelsetContact centred = solveRigid(0.0);
  const double e0 = 0.5 * (centred.left.wheel_point_m.y() - centred.right.wheel_point_m.y());
  const double r0 = settings_.nominal_wheel_radius_m;
  // y'' = -dr / (2 r0 e0) from y = A, y' = 0; the first return to y' = 0 with y < 0 and the next
  // one with y > 0 give the wavelength (velocity Verlet in the distance x).
  double y = amplitude_m, v = 0.0, x = 0.0;
  const double h = 1e-3;  // m of track
  double previous_v = 0.0;
  std::vector<double> turning;
  double accel = -deltaR(y) / (2 * r0 * e0);
  while (x < 2000.0 && turning.size() < 3) {
    const double v_half = v + 0.5 * h * accel;
    y += h * v_half;
    accel = -deltaR(y) / (2 * r0 * e0);
    v = v_half + 0.5 * h * accel;
    x += h;
    if (previous_v != 0.0 && (previous_v < 0.0) != (v < 0.0)) {
      // Linear interpolation of the zero crossing of y'.
      turning.push_back(x - h * v / (v - previous_v));
    }
    previous_v = v;
  }
  if (turning.size() < 2) return 0.0;  // no oscillation: no restoring conicity
  const double wavelength = 2.0 * (turning[1] - turning[0]);
  return r0 * e0 * std::pow(2.0 * M_PI / wavelength, 2);
}

}  // namespace vtd

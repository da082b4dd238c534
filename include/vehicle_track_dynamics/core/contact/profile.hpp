// Wheel and rail cross-section profiles read from CSV files and turned into cubic splines that
// give height, slope and curvature. File conventions are in docs/MODEL.md ("Profiles").
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace vtd {

enum class ProfileKind { kWheel, kRail };

/// Height, slope and second derivative of a profile at one lateral coordinate (SI).
struct ProfileSample {
  double height_m = 0.0;
  double slope = 0.0;              ///< dz/dy
  double second_derivative = 0.0;  ///< d2z/dy2, 1/m
  /// Curvature of the curve z(y), positive where z is concave down (a crown), 1/m.
  double crownCurvature() const;
};

/// A profile z(y) in its own frame: the polyline as read, and an interpolating cubic spline
/// (natural end conditions) over the part of it where the slope stays below kMaxSlope.
class Profile {
 public:
  /// Steepest slope represented by the spline: 10 (84 degrees). Steeper parts (the rail's
  /// side faces, the wheel's flange back) are kept in the polyline only.
  static constexpr double kMaxSlope = 10.0;

  /// Reads a profile file (see docs/MODEL.md) with readCsvTable. Throws one ConfigError listing
  /// every problem of the file with its line, column and value: missing '# units:' or
  /// '# profile:' header, a kind other than `expected`, a value that is not a finite number or
  /// lies outside [-1, 1] m, fewer than 20 points, a lateral coordinate that is not strictly
  /// monotonic; then, for a readable file, a profile that does not cover the tread.
  static Profile load(const std::string& path, ProfileKind expected);

  /// Builds a profile from points in metres (strictly increasing y). `source` names it.
  Profile(std::vector<double> y_m, std::vector<double> z_m, ProfileKind kind, std::string source);

  ProfileKind kind() const { return kind_; }
  const std::string& source() const { return source_; }
  const std::vector<double>& pointsY() const { return y_; }
  const std::vector<double>& pointsZ() const { return z_; }

  /// Spline domain [minY, maxY], m.
  double minY() const { return y_[first_]; }
  double maxY() const { return y_[last_]; }

  /// Spline value, slope and second derivative at y (clamped to the domain).
  ProfileSample sample(double y_m) const;
  /// The height of sample(), alone (the contact search needs only heights for most points).
  double height(double y_m) const;

  /// Linear interpolation along the polyline: the largest y at which the profile crosses the
  /// height `z_m` (used for the gauge point of a rail), or NaN if it never does.
  double lastCrossing(double z_m) const;

 private:
  void buildSpline();
  // One spline interval with the terms of its cubic that do not depend on y, computed as the
  // evaluation did, so that the samples keep their bits while the hot path saves the divisions.
  struct Interval {
    double y0, y1, h, z0, z1, m0, m1;
    double secant;          // (z1 - z0) / h
    double h_over_6;        // h / 6
    double h_squared_by_6;  // h * h / 6
  };
  // The interval holding y (clamped to the domain), and t = (y - y0) / h in it.
  const Interval& locate(double y_m, double& t) const;

  ProfileKind kind_;
  std::string source_;
  std::vector<double> y_, z_;
  std::vector<double> second_;  // spline second derivatives at the nodes first_..last_
  int first_ = 0, last_ = 0;
  // O(1) interval search: the interval (index into intervals_) holding the start of each bin of
  // a uniform grid.
  std::vector<int> bin_interval_;
  double bin_inverse_width_ = 0.0;
  std::vector<Interval> intervals_;       // the spline's intervals first_..last_ - 1
  int last_bin_ = 0, last_interval_ = 0;  // the last indices into bin_interval_ and intervals_
};

inline const Profile::Interval& Profile::locate(double y_m, double& t) const {
  const double y = std::clamp(y_m, intervals_.front().y0, intervals_.back().y1);
  const int bin =
      std::min(static_cast<int>((y - intervals_.front().y0) * bin_inverse_width_), last_bin_);
  int i = bin_interval_[bin];
  while (i < last_interval_ && intervals_[i].y1 <= y) ++i;
  const Interval& v = intervals_[i];
  t = (y - v.y0) / v.h;
  return v;
}

// Inline: the contact search calls these thousands of times per step, and where only the height
// is used the compiler drops the rest.
inline ProfileSample Profile::sample(double y_m) const {
  double t;
  const Interval& v = locate(y_m, t);
  ProfileSample s;
  s.height_m =
      (1 - t) * v.z0 + t * v.z1 +
      v.h_squared_by_6 * (((1 - t) * (1 - t) * (1 - t) - (1 - t)) * v.m0 + (t * t * t - t) * v.m1);
  s.slope = v.secant + v.h_over_6 * ((1 - 3 * (1 - t) * (1 - t)) * v.m0 + (3 * t * t - 1) * v.m1);
  s.second_derivative = (1 - t) * v.m0 + t * v.m1;
  return s;
}

inline double Profile::height(double y_m) const { return sample(y_m).height_m; }

}  // namespace vtd

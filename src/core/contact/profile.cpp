#include "vehicle_track_dynamics/core/contact/profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "vehicle_track_dynamics/core/common/csv_table.hpp"
#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {
namespace {

struct Coverage {
  double from_m, to_m;
};
// The tread region a contact model needs, in the profile's own frame.
Coverage requiredCoverage(ProfileKind kind) {
  return kind == ProfileKind::kWheel ? Coverage{-0.035, 0.045} : Coverage{-0.025, 0.025};
}

// The file format of docs/MODEL.md 5.1: y and z in this order, a names line optional.
const CsvSchema& profileSchema() {
  static const CsvSchema schema = [] {
    CsvSchema s;
    s.kind = "profile";
    s.unit_groups = {{"", Dimension::kLength, {"mm", "m"}}};
    s.header_keys = {"profile"};
    // A metre either way holds any wheel or rail section; the bound keeps the spline's
    // differences and slopes finite.
    const Range section = Range::closed(-1.0, 1.0);
    s.columns = {{"y", "", section, CsvOrder::kStrictlyMonotonic}, {"z", "", section}};
    s.layout = CsvLayout::kPositional;
    s.min_rows = 20;
    return s;
  }();
  return schema;
}

}  // namespace

double ProfileSample::crownCurvature() const {
  // q^1.5 as q sqrt(q): a few instructions instead of a pow call (two per evaluated contact);
  // it can differ from pow in the last bit.
  const double q = 1.0 + slope * slope;
  return -second_derivative / (q * std::sqrt(q));
}

Profile Profile::load(const std::string& path, ProfileKind expected) {
  ErrorCollector errors;
  const CsvTable table = readCsvTable(path, profileSchema(), errors);
  const std::string expected_name = expected == ProfileKind::kWheel ? "wheel" : "rail";
  const auto kind = table.headers.find("profile");
  if (kind == table.headers.end()) {
    errors.add(path + ": no profile header; add a line '# profile: " + expected_name + "'");
  } else if (kind->second.value != expected_name) {
    errors.add(path + ":" + std::to_string(kind->second.line) + ": profile header says '" +
               kind->second.value + "', expected '# profile: " + expected_name + "'");
  }
  errors.throwIfAny();
  std::vector<double> y = table.column("y"), z = table.column("z");
  if (y[1] < y[0]) {  // stored increasing
    std::reverse(y.begin(), y.end());
    std::reverse(z.begin(), z.end());
  }
  Profile profile(std::move(y), std::move(z), expected, path);
  const Coverage needed = requiredCoverage(expected);
  if (profile.minY() > needed.from_m || profile.maxY() < needed.to_m) {
    std::ostringstream out;
    out << path << ": the profile covers y = [" << profile.minY() * 1e3 << ", "
        << profile.maxY() * 1e3 << "] mm (where its slope is below " << kMaxSlope
        << "); the tread needs [" << needed.from_m * 1e3 << ", " << needed.to_m * 1e3 << "] mm";
    throw ConfigError({out.str()});
  }
  return profile;
}

Profile::Profile(std::vector<double> y_m, std::vector<double> z_m, ProfileKind kind,
                 std::string source)
    : kind_(kind), source_(std::move(source)), y_(std::move(y_m)), z_(std::move(z_m)) {
  buildSpline();
}

void Profile::buildSpline() {
  const int n = static_cast<int>(y_.size());
  // The spline covers the longest run of segments whose slope stays below kMaxSlope.
  int best_first = 0, best_last = 0, run_first = 0;
  for (int i = 0; i + 1 < n; ++i) {
    const double slope = (z_[i + 1] - z_[i]) / (y_[i + 1] - y_[i]);
    if (std::abs(slope) > kMaxSlope) {
      run_first = i + 1;
      continue;
    }
    if (i + 1 - run_first > best_last - best_first) {
      best_first = run_first;
      best_last = i + 1;
    }
  }
  first_ = best_first;
  last_ = best_last;
  if (last_ - first_ < 3) {
    throw ConfigError(
        {source_ + ": no part of the profile is flatter than slope " + std::to_string(kMaxSlope)});
  }
  // Natural cubic spline through the nodes first_..last_ (Thomas algorithm).
  const int m = last_ - first_ + 1;
  second_.assign(m, 0.0);
  std::vector<double> diagonal(m, 1.0), upper(m, 0.0), rhs(m, 0.0);
  for (int i = 1; i + 1 < m; ++i) {
    const int k = first_ + i;
    const double h0 = y_[k] - y_[k - 1], h1 = y_[k + 1] - y_[k];
    const double lower = h0 / 6.0;
    diagonal[i] = (h0 + h1) / 3.0;
    upper[i] = h1 / 6.0;
    rhs[i] = (z_[k + 1] - z_[k]) / h1 - (z_[k] - z_[k - 1]) / h0;
    const double factor = lower / diagonal[i - 1];
    diagonal[i] -= factor * upper[i - 1];
    rhs[i] -= factor * rhs[i - 1];
  }
  for (int i = m - 2; i >= 1; --i) second_[i] = (rhs[i] - upper[i] * second_[i + 1]) / diagonal[i];
  intervals_.resize(m - 1);
  for (int i = 0; i + 1 < m; ++i) {
    const int k = first_ + i;
    const double h = y_[k + 1] - y_[k];
    intervals_[i] = {y_[k],
                     y_[k + 1],
                     h,
                     z_[k],
                     z_[k + 1],
                     second_[i],
                     second_[i + 1],
                     (z_[k + 1] - z_[k]) / h,
                     h / 6.0,
                     h * h / 6.0};
  }
  // Bins four times finer than the average node spacing: the search then advances by a step or
  // two from the bin's first interval.
  const int bins = 4 * (last_ - first_);
  bin_inverse_width_ = bins / (y_[last_] - y_[first_]);
  bin_interval_.resize(bins + 1);
  int k = first_;
  for (int b = 0; b <= bins; ++b) {
    const double start = y_[first_] + b / bin_inverse_width_;
    while (k + 1 < last_ && y_[k + 1] <= start) ++k;
    bin_interval_[b] = k - first_;
  }
  last_bin_ = bins;
  last_interval_ = m - 2;
}

double Profile::lastCrossing(double z_m) const {
  for (size_t i = y_.size() - 1; i > 0; --i) {
    if ((z_[i] - z_m) * (z_[i - 1] - z_m) <= 0.0 && z_[i] != z_[i - 1]) {
      return y_[i - 1] + (z_m - z_[i - 1]) * (y_[i] - y_[i - 1]) / (z_[i] - z_[i - 1]);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace vtd

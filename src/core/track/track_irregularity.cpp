#include "vehicle_track_dynamics/core/track/track_irregularity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <random>
#include <unsupported/Eigen/FFT>

#include "vehicle_track_dynamics/core/common/csv_table.hpp"
#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/common/parameter_table.hpp"
#include "vehicle_track_dynamics/core/track/track_model.hpp"

namespace vtd {
namespace {

constexpr double kPi = 3.14159265358979323846;

// TB/T 3352-2014 as in config/irregularities/china_hsr_tbt3352.csv: S(f) = A f^-n,
// mm^2/(1/m), segment i from the previous breakpoint up to f_high.
struct PowerLawSegment {
  double f_high_per_m, coefficient, exponent;
};
constexpr double kChinaLowestFrequency = 0.005;  // 200 m
constexpr double kChinaHighestFrequency = 0.5;   // 2 m
constexpr std::array<PowerLawSegment, 4> kChinaProfile{{{0.0187, 1.0544e-05, 3.3891},
                                                        {0.0474, 0.0035588, 1.9271},
                                                        {0.1533, 0.019784, 1.3643},
                                                        {0.5, 0.00039488, 3.4516}}};
constexpr std::array<PowerLawSegment, 3> kChinaAlignment{
    {{0.045, 0.0039513, 1.867}, {0.1234, 0.011047, 1.5354}, {0.5, 0.00075633, 2.8171}}};
constexpr std::array<PowerLawSegment, 3> kChinaCrossLevel{
    {{0.0258, 0.0036148, 1.7278}, {0.1163, 0.043685, 1.0461}, {0.5, 0.0045867, 2.0939}}};
constexpr std::array<PowerLawSegment, 3> kChinaGauge{
    {{0.109, 0.054978, 0.8282}, {0.2938, 0.0050701, 1.9037}, {0.5, 0.00018778, 4.5948}}};

template <std::size_t N>
double powerLaw(const std::array<PowerLawSegment, N>& segments, double f) {
  if (!(f >= kChinaLowestFrequency && f <= kChinaHighestFrequency)) return 0.0;
  for (const PowerLawSegment& segment : segments) {
    if (f <= segment.f_high_per_m) return segment.coefficient * std::pow(f, -segment.exponent);
  }
  return 0.0;
}

// ORE B176 / DB as in config/irregularities/german_spectra.csv; Omega in rad/m,
// A in m^2 rad/m, S(Omega) in m^2/(rad/m).
struct GermanLevel {
  double vertical_a, alignment_a, gauge_a;
};
constexpr GermanLevel kGermanLow{4.032e-7, 2.119e-7, 5.32e-8};
constexpr GermanLevel kGermanHigh{1.080e-6, 6.125e-7, 1.032e-7};
constexpr double kGermanOmegaC = 0.8246, kGermanOmegaR = 0.0206, kGermanOmegaS = 0.4380;
constexpr double kGermanHalfRailDistance = 0.75;  // b, m

double germanDensityPerRadian(const GermanLevel& level, IrregularityComponent component,
                              double omega) {
  const double o2 = omega * omega, c2 = kGermanOmegaC * kGermanOmegaC;
  const double base = c2 / ((o2 + kGermanOmegaR * kGermanOmegaR) * (o2 + c2));
  const double difference = base * o2 / (o2 + kGermanOmegaS * kGermanOmegaS);
  switch (component) {
    case IrregularityComponent::kVerticalProfile:
      return level.vertical_a * base;
    case IrregularityComponent::kAlignment:
      return level.alignment_a * base;
    case IrregularityComponent::kCrossLevel: {
      // The source gives the PSD of the cross-level angle, (A_v / b^2) (...); the height
      // difference over the rail distance 2 b has (2 b)^2 times that.
      const double angle =
          level.vertical_a / (kGermanHalfRailDistance * kGermanHalfRailDistance) * difference;
      return 4.0 * kGermanHalfRailDistance * kGermanHalfRailDistance * angle;
    }
    case IrregularityComponent::kGauge:
      return level.gauge_a * difference;
  }
  return 0.0;
}

// The measured-irregularity file of docs/MODEL.md 6: named columns in any order.
const CsvSchema& measuredSchema() {
  static const CsvSchema schema = [] {
    CsvSchema s;
    s.kind = "measured irregularity";
    s.unit_groups = {{"distance", Dimension::kLength, {"m", "km"}},
                     {"irregularity", Dimension::kLength, {"mm", "m"}}};
    // Bounds far beyond any track and any irregularity; they keep the resampling's
    // differences finite.
    const Range distance = Range::closed(-1e9, 1e9), value = Range::closed(-1.0, 1.0);
    s.columns = {{"distance", "distance", distance, CsvOrder::kStrictlyIncreasing},
                 {"left_vertical", "irregularity", value},
                 {"left_lateral", "irregularity", value},
                 {"right_vertical", "irregularity", value},
                 {"right_lateral", "irregularity", value}};
    s.layout = CsvLayout::kNamed;
    s.min_rows = 4;
    return s;
  }();
  return schema;
}

// Uniform cubic B-spline coefficients c_-1 .. c_M+1 interpolating values[0..M] with natural
// end conditions (s'' = 0): c_0 = f_0, c_M = f_M, c_k-1 + 4 c_k + c_k+1 = 6 f_k inside.
std::vector<double> naturalBSplineCoefficients(const std::vector<double>& values) {
  const int m = static_cast<int>(values.size()) - 1;
  std::vector<double> c(m + 3, 0.0);  // c[j + 1] = c_j
  c[1] = values[0];
  c[m + 1] = values[m];
  std::vector<double> diagonal(m + 1, 4.0), rhs(m + 1, 0.0);
  for (int k = 1; k < m; ++k) rhs[k] = 6.0 * values[k];
  rhs[1] -= values[0];
  rhs[m - 1] -= values[m];
  for (int k = 2; k < m; ++k) {  // Thomas elimination; diagonally dominant, so stable
    const double factor = 1.0 / diagonal[k - 1];
    diagonal[k] -= factor;
    rhs[k] -= factor * rhs[k - 1];
  }
  for (int k = m - 1; k >= 1; --k) {
    const double next = k + 1 < m ? c[k + 2] : 0.0;
    c[k + 1] = (rhs[k] - next) / diagonal[k];
  }
  c[0] = 2.0 * c[1] - c[2];
  c[m + 2] = 2.0 * c[m + 1] - c[m];
  return c;
}

// Natural cubic spline through (x_i, y_i), x strictly increasing, evaluated at x0 + j h.
std::vector<double> resampleUniform(const std::vector<double>& x, const std::vector<double>& y,
                                    double spacing, int intervals) {
  const int n = static_cast<int>(x.size());
  std::vector<double> second(n, 0.0), diagonal(n, 1.0), upper(n, 0.0), rhs(n, 0.0);
  for (int i = 1; i + 1 < n; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    diagonal[i] = (h0 + h1) / 3.0;
    upper[i] = h1 / 6.0;
    rhs[i] = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
    const double factor = (h0 / 6.0) / diagonal[i - 1];
    diagonal[i] -= factor * upper[i - 1];
    rhs[i] -= factor * rhs[i - 1];
  }
  for (int i = n - 2; i >= 1; --i) second[i] = (rhs[i] - upper[i] * second[i + 1]) / diagonal[i];
  std::vector<double> out(intervals + 1);
  int k = 0;
  for (int j = 0; j <= intervals; ++j) {
    const double at_x = j == intervals ? x[n - 1] : x[0] + j * spacing;
    while (k + 2 < n && x[k + 1] <= at_x) ++k;
    const double h = x[k + 1] - x[k], t = (at_x - x[k]) / h;
    out[j] =
        (1 - t) * y[k] + t * y[k + 1] +
        h * h / 6.0 *
            (((1 - t) * (1 - t) * (1 - t) - (1 - t)) * second[k] + (t * t * t - t) * second[k + 1]);
  }
  return out;
}

void checkOnset(const std::string& what, double start_m, double lead_in_m, ErrorCollector& errors) {
  if (!std::isfinite(start_m)) {
    errors.add(what + ": start " + formatValue(start_m) + " m is not finite");
  }
  if (!(std::isfinite(lead_in_m) && lead_in_m >= 0.0)) {
    errors.add(what + ": lead-in " + formatValue(lead_in_m) + " m must be finite and >= 0");
  }
}

const char* spectrumName(Spectrum spectrum) {
  switch (spectrum) {
    case Spectrum::kChinaHighSpeed:
      return "China TB/T 3352";
    case Spectrum::kGermanLowInterference:
      return "German low interference";
    case Spectrum::kGermanHighInterference:
      return "German high interference";
  }
  return "?";
}

}  // namespace

double spectralDensity(Spectrum spectrum, IrregularityComponent component, double f) {
  if (!(f > 0.0)) return 0.0;
  switch (spectrum) {
    case Spectrum::kChinaHighSpeed: {
      constexpr double kSquareMillimetre = 1e-6;
      switch (component) {
        case IrregularityComponent::kVerticalProfile:
          return kSquareMillimetre * powerLaw(kChinaProfile, f);
        case IrregularityComponent::kAlignment:
          return kSquareMillimetre * powerLaw(kChinaAlignment, f);
        case IrregularityComponent::kCrossLevel:
          return kSquareMillimetre * powerLaw(kChinaCrossLevel, f);
        case IrregularityComponent::kGauge:
          return kSquareMillimetre * powerLaw(kChinaGauge, f);
      }
      return 0.0;
    }
    case Spectrum::kGermanLowInterference:
    case Spectrum::kGermanHighInterference: {
      const GermanLevel& level =
          spectrum == Spectrum::kGermanLowInterference ? kGermanLow : kGermanHigh;
      // S_f df = S_Omega dOmega with Omega = 2 pi f.
      return 2.0 * kPi * germanDensityPerRadian(level, component, 2.0 * kPi * f);
    }
  }
  return 0.0;
}

TrackIrregularity TrackIrregularity::none() { return TrackIrregularity(); }

TrackIrregularity TrackIrregularity::periodic(double lateral_amplitude_m,
                                              double vertical_amplitude_m, double wavelength_m,
                                              double start_m, double lead_in_m) {
  ErrorCollector errors;
  const std::string what = "periodic irregularity";
  if (!std::isfinite(lateral_amplitude_m) || !std::isfinite(vertical_amplitude_m)) {
    errors.add(what + ": amplitudes " + formatValue(lateral_amplitude_m) + " m and " +
               formatValue(vertical_amplitude_m) + " m must be finite");
  }
  if (!(std::isfinite(wavelength_m) && wavelength_m > 0.0)) {
    errors.add(what + ": wavelength " + formatValue(wavelength_m) + " m must be positive");
  }
  checkOnset(what, start_m, lead_in_m, errors);
  errors.throwIfAny();
  TrackIrregularity irregularity;
  irregularity.kind_ = Kind::kPeriodic;
  irregularity.start_m_ = start_m;
  irregularity.lead_in_m_ = lead_in_m;
  irregularity.lateral_amplitude_m_ = lateral_amplitude_m;
  irregularity.vertical_amplitude_m_ = vertical_amplitude_m;
  irregularity.wavenumber_per_m_ = 2.0 * kPi / wavelength_m;
  return irregularity;
}

TrackIrregularity TrackIrregularity::grid(std::vector<Node> nodes, double spacing_m, bool periodic,
                                          double start_m, double lead_in_m) {
  TrackIrregularity irregularity;
  irregularity.kind_ = Kind::kGrid;
  irregularity.start_m_ = start_m;
  irregularity.lead_in_m_ = lead_in_m;
  irregularity.intervals_ = static_cast<int>(nodes.size()) - 3;
  irregularity.nodes_ = std::make_shared<const std::vector<Node>>(std::move(nodes));
  irregularity.spacing_m_ = spacing_m;
  irregularity.inverse_spacing_ = 1.0 / spacing_m;
  irregularity.periodic_grid_ = periodic;
  return irregularity;
}

TrackIrregularity TrackIrregularity::fromSpectrum(Spectrum spectrum, double lambda_min_m,
                                                  double lambda_max_m, double length_m,
                                                  std::uint64_t seed,
                                                  const SpectrumOptions& options) {
  ErrorCollector errors;
  const std::string what = std::string(spectrumName(spectrum)) + " spectrum sample";
  if (!(std::isfinite(lambda_min_m) && std::isfinite(lambda_max_m) && lambda_min_m > 0.0 &&
        lambda_max_m > lambda_min_m)) {
    errors.add(what + ": wavelength band [" + formatValue(lambda_min_m) + ", " +
               formatValue(lambda_max_m) + "] m must satisfy 0 < lambda_min < lambda_max");
  } else {
    if (!(std::isfinite(length_m) && length_m >= lambda_max_m)) {
      errors.add(what + ": run length " + formatValue(length_m) +
                 " m must be at least lambda_max = " + formatValue(lambda_max_m) + " m");
    }
    constexpr double kRelative = 1e-9;  // accept 2 m and 200 m written with rounding
    if (spectrum == Spectrum::kChinaHighSpeed &&
        (lambda_min_m < (1.0 - kRelative) / kChinaHighestFrequency ||
         lambda_max_m > (1.0 + kRelative) / kChinaLowestFrequency)) {
      errors.add(what + ": wavelength band [" + formatValue(lambda_min_m) + ", " +
                 formatValue(lambda_max_m) +
                 "] m lies outside the range of the TB/T 3352 coefficients, [2, 200] m");
    }
    const double spacing_limit = lambda_min_m / 4.0;
    if (!(std::isfinite(options.max_sample_spacing_m) && options.max_sample_spacing_m >= 0.0 &&
          options.max_sample_spacing_m <= spacing_limit)) {
      errors.add(what + ": sample spacing " + formatValue(options.max_sample_spacing_m) +
                 " m must be in [0, lambda_min / 4 = " + formatValue(spacing_limit) +
                 "] m (0 = lambda_min / 16)");
    }
  }
  checkOnset(what, options.start_m, options.lead_in_m, errors);
  errors.throwIfAny();

  // A power of two of intervals exactly spans the run, so the sample is periodic over it and
  // its Fourier lines are the synthesised ones.
  const double spacing_limit =
      options.max_sample_spacing_m > 0.0 ? options.max_sample_spacing_m : lambda_min_m / 16.0;
  constexpr std::size_t kMaxIntervals = std::size_t{1} << 24;  // 512 MB of nodes
  std::size_t intervals = 8;
  while (intervals < kMaxIntervals &&
         static_cast<double>(intervals) * spacing_limit < length_m * (1.0 - 1e-12)) {
    intervals <<= 1;
  }
  if (static_cast<double>(intervals) * spacing_limit < length_m * (1.0 - 1e-12)) {
    throw ConfigError({what + ": " + formatValue(length_m) + " m at a spacing of " +
                       formatValue(spacing_limit) + " m needs more than 2^24 samples; " +
                       "shorten the run or raise lambda_min"});
  }
  const double spacing = length_m / static_cast<double>(intervals);
  const double frequency_step = 1.0 / length_m;
  const auto first_line = static_cast<std::size_t>(std::ceil(length_m / lambda_max_m - 1e-9));
  const auto last_line = static_cast<std::size_t>(std::floor(length_m / lambda_min_m + 1e-9));
  const double band_low = 1.0 / lambda_max_m, band_high = 1.0 / lambda_min_m;
  if (last_line < first_line) {
    throw ConfigError({what + ": no Fourier line k / " + formatValue(length_m) +
                       " m falls in the band; lengthen the run"});
  }

  std::vector<Node> nodes(intervals + 3, Node{0.0, 0.0, 0.0, 0.0});
  // Eigen's FFT from a half spectrum to a real sequence, unscaled: x_n sums the spectrum's
  // conjugate-symmetric extension, so line k stored as L_k / 2 adds Re(L_k e^(+2 pi i k n / N)).
  // The band's lines lie below N / 4 (the spacing is at most lambda_min / 4), short of Nyquist.
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  std::vector<std::complex<double>> lines(intervals / 2 + 1);
  std::vector<double> sample(intervals);
  const std::array<IrregularityComponent, 4> components{
      IrregularityComponent::kVerticalProfile, IrregularityComponent::kAlignment,
      IrregularityComponent::kCrossLevel, IrregularityComponent::kGauge};
  const int used = options.rail_differences ? 4 : 2;
  for (int index = 0; index < used; ++index) {
    const IrregularityComponent component = components[index];
    // One stream per component, keyed by (seed, component); line k always takes the k-th
    // phase, so the band and the spacing do not change the phases of the other lines.
    std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                           static_cast<std::uint32_t>(index)};
    std::mt19937_64 generator(sequence);
    std::fill(lines.begin(), lines.end(), std::complex<double>(0.0, 0.0));
    for (std::size_t k = 1; k <= last_line; ++k) {
      // 53 random bits -> [0, 1): the same on every platform, unlike uniform_real_distribution.
      const double phase = 2.0 * kPi * static_cast<double>(generator() >> 11) * 0x1.0p-53;
      if (k < first_line) continue;
      // Line k carries the band between the midpoints to its neighbours (the end lines reach
      // the band edges): a midpoint rule for the variance, 0.1 % at octave scale.
      const double f = static_cast<double>(k) * frequency_step;
      const double cell_low = k == first_line ? band_low : f - 0.5 * frequency_step;
      const double cell_high = k == last_line ? band_high : f + 0.5 * frequency_step;
      const double amplitude =
          std::sqrt(2.0 * spectralDensity(spectrum, component, f) * (cell_high - cell_low));
      // The node values come out as spline coefficients: divide by the B-spline's transfer
      // function (4 + 2 cos theta) / 6 at this line.
      const double theta = 2.0 * kPi * static_cast<double>(k) / static_cast<double>(intervals);
      const double prefilter = 6.0 / (4.0 + 2.0 * std::cos(theta));
      lines[k] = std::polar(0.5 * amplitude * prefilter, phase);
    }
    fft.inv(sample, lines, static_cast<Eigen::Index>(intervals));
    // Profile and alignment go to both rails, half the cross level and gauge with +- sign.
    const double left = index < 2 ? 1.0 : 0.5, right = index < 2 ? 1.0 : -0.5;
    const bool vertical = component == IrregularityComponent::kVerticalProfile ||
                          component == IrregularityComponent::kCrossLevel;
    for (std::size_t n = 0; n < intervals + 3; ++n) {
      // Storage index n holds c_(n-1); the sample is periodic, so c_-1 = c_(M-1) and so on.
      const double c = sample[(n + intervals - 1) % intervals];
      Node& node = nodes[n];
      if (vertical) {
        node.left_vertical += left * c;
        node.right_vertical += right * c;
      } else {
        node.left_lateral += left * c;
        node.right_lateral += right * c;
      }
    }
  }
  return grid(std::move(nodes), spacing, true, options.start_m, options.lead_in_m);
}

TrackIrregularity TrackIrregularity::fromFile(const std::string& path, double required_length_m,
                                              const MeasuredOptions& options) {
  {
    ErrorCollector errors;
    if (!(std::isfinite(required_length_m) && required_length_m >= 0.0)) {
      errors.add(path + ": required length " + formatValue(required_length_m) +
                 " m must be finite and >= 0");
    }
    checkOnset(path, options.start_m, options.lead_in_m, errors);
    errors.throwIfAny();
  }
  ErrorCollector errors;
  const CsvTable table = readCsvTable(path, measuredSchema(), errors);
  if (errors.empty()) {
    const std::vector<double>& distance = table.column("distance");
    const double covered_m = distance.back() - distance.front();
    if (covered_m < required_length_m) {
      errors.add(path + ": the data cover " + formatValue(covered_m) +
                 " m from the first row; the run needs " + formatValue(required_length_m) + " m");
    }
  }
  errors.throwIfAny();
  std::vector<double> distance = table.column("distance");
  const double first = distance.front();
  for (double& d : distance) d -= first;
  const double covered_m = distance.back();
  const int intervals = static_cast<int>(distance.size()) - 1;
  const double spacing = covered_m / intervals;
  const auto channel = [&](const char* column) {
    return naturalBSplineCoefficients(
        resampleUniform(distance, table.column(column), spacing, intervals));
  };
  const std::vector<double> left_lateral = channel("left_lateral");
  const std::vector<double> left_vertical = channel("left_vertical");
  const std::vector<double> right_lateral = channel("right_lateral");
  const std::vector<double> right_vertical = channel("right_vertical");
  std::vector<Node> nodes(intervals + 3);
  for (int n = 0; n < intervals + 3; ++n) {
    nodes[n] = Node{left_lateral[n], left_vertical[n], right_lateral[n], right_vertical[n]};
  }
  return grid(std::move(nodes), spacing, false, options.start_m, options.lead_in_m);
}

void TrackIrregularity::evaluateGrid(double from_start_m, IrregularitySample& s) const {
  double u = from_start_m * inverse_spacing_;
  bool held = false;
  if (periodic_grid_) {
    if (u >= intervals_) {  // past the first period: wrap (rare on a run of one period)
      u -= intervals_ * std::floor(u / intervals_);
      if (!(u < intervals_)) u = 0.0;  // rounding of the wrap
    }
  } else if (u >= intervals_) {
    u = intervals_;
    held = true;
  }
  const int k = std::min(static_cast<int>(u), intervals_ - 1);
  const double t = u - k, r = 1.0 - t, t2 = t * t;
  // Cubic B-spline weights of c_(k-1) .. c_(k+2) and their d/dt.
  const double w0 = r * r * r / 6.0, w1 = (4.0 - 6.0 * t2 + 3.0 * t2 * t) / 6.0;
  const double w2 = (1.0 + 3.0 * t + 3.0 * t2 - 3.0 * t2 * t) / 6.0, w3 = t2 * t / 6.0;
  const double slope_scale = held ? 0.0 : inverse_spacing_;
  const double d0 = -0.5 * r * r * slope_scale, d1 = (1.5 * t2 - 2.0 * t) * slope_scale;
  const double d2 = (0.5 + t - 1.5 * t2) * slope_scale, d3 = 0.5 * t2 * slope_scale;
  const Node* c = nodes_->data() + k;
  s.left_lateral_m = w0 * c[0].left_lateral + w1 * c[1].left_lateral + w2 * c[2].left_lateral +
                     w3 * c[3].left_lateral;
  s.left_vertical_m = w0 * c[0].left_vertical + w1 * c[1].left_vertical + w2 * c[2].left_vertical +
                      w3 * c[3].left_vertical;
  s.right_lateral_m = w0 * c[0].right_lateral + w1 * c[1].right_lateral + w2 * c[2].right_lateral +
                      w3 * c[3].right_lateral;
  s.right_vertical_m = w0 * c[0].right_vertical + w1 * c[1].right_vertical +
                       w2 * c[2].right_vertical + w3 * c[3].right_vertical;
  s.left_lateral_slope = d0 * c[0].left_lateral + d1 * c[1].left_lateral + d2 * c[2].left_lateral +
                         d3 * c[3].left_lateral;
  s.left_vertical_slope = d0 * c[0].left_vertical + d1 * c[1].left_vertical +
                          d2 * c[2].left_vertical + d3 * c[3].left_vertical;
  s.right_lateral_slope = d0 * c[0].right_lateral + d1 * c[1].right_lateral +
                          d2 * c[2].right_lateral + d3 * c[3].right_lateral;
  s.right_vertical_slope = d0 * c[0].right_vertical + d1 * c[1].right_vertical +
                           d2 * c[2].right_vertical + d3 * c[3].right_vertical;
}

IrregularitySample TrackIrregularity::at(double x_m) const {
  IrregularitySample s;
  const double from_start = x_m - start_m_;
  if (kind_ == Kind::kNone || !(from_start >= 0.0)) return s;  // also NaN
  if (kind_ == Kind::kPeriodic) {
    const double phase = wavenumber_per_m_ * from_start;
    const double shape = 0.5 * (1.0 - std::cos(phase));
    const double shape_slope = 0.5 * wavenumber_per_m_ * std::sin(phase);
    s.left_lateral_m = s.right_lateral_m = lateral_amplitude_m_ * shape;
    s.left_vertical_m = s.right_vertical_m = vertical_amplitude_m_ * shape;
    s.left_lateral_slope = s.right_lateral_slope = lateral_amplitude_m_ * shape_slope;
    s.left_vertical_slope = s.right_vertical_slope = vertical_amplitude_m_ * shape_slope;
  } else {
    evaluateGrid(from_start, s);
  }
  if (from_start < lead_in_m_) {
    // Fade-in g = 0.5 (1 - cos(pi s / L)): zero value and slope at the start.
    const double angle = kPi * from_start / lead_in_m_;
    const double g = 0.5 * (1.0 - std::cos(angle));
    const double g_slope = 0.5 * kPi / lead_in_m_ * std::sin(angle);
    s.left_lateral_slope = s.left_lateral_slope * g + s.left_lateral_m * g_slope;
    s.left_vertical_slope = s.left_vertical_slope * g + s.left_vertical_m * g_slope;
    s.right_lateral_slope = s.right_lateral_slope * g + s.right_lateral_m * g_slope;
    s.right_vertical_slope = s.right_vertical_slope * g + s.right_vertical_m * g_slope;
    s.left_lateral_m *= g;
    s.left_vertical_m *= g;
    s.right_lateral_m *= g;
    s.right_vertical_m *= g;
  }
  return s;
}

void TrackIrregularity::atWheels(const double* wheelset_x_m, int wheelsets, double speed_mps,
                                 RailIrregularity* out) const {
  for (int w = 0; w < wheelsets; ++w) {
    const IrregularitySample s = at(wheelset_x_m[w]);
    RailIrregularity& left = out[2 * w + static_cast<int>(RailSide::kLeft)];
    RailIrregularity& right = out[2 * w + static_cast<int>(RailSide::kRight)];
    left.lateral_m = s.left_lateral_m;
    left.vertical_m = s.left_vertical_m;
    left.lateral_rate_mps = speed_mps * s.left_lateral_slope;
    left.vertical_rate_mps = speed_mps * s.left_vertical_slope;
    right.lateral_m = s.right_lateral_m;
    right.vertical_m = s.right_vertical_m;
    right.lateral_rate_mps = speed_mps * s.right_lateral_slope;
    right.vertical_rate_mps = speed_mps * s.right_vertical_slope;
  }
}

}  // namespace vtd

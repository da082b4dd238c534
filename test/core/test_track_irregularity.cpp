// Track irregularity: the paper's periodic form and its fade-in, the compiled spectra against
// the shipped coefficient files, the PSD of synthesised samples against the target, seeds and
// rail correlation, measured files (good and bad), wheel rates, no heap use in the hot calls
// (malloc is interposed in this binary, as in test_allocation.cpp), and the cost of at().
#include <gtest/gtest.h>
#include <malloc.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/common/errors.hpp"
#include "vehicle_track_dynamics/core/track/track_irregularity.hpp"

#include "allocation_counter.hpp"

namespace vtd {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kIrregularities = std::string(VTD_SOURCE_DIR) + "/config/irregularities";

// ---------------------------------------------------------------------------------------------
// Periodic form (paper Sec. 5.1).

TEST(TrackIrregularity, PeriodicFormIsExactZeroBeforeStartAndItsSlopeIsTheDerivative) {
  // A = 10 mm alignment, A = -10 mm profile (a dip), lambda = 50 m, starting at 20 m.
  const double a_y = 0.010, a_z = -0.010, wavelength = 50.0, start = 20.0;
  const TrackIrregularity irregularity = TrackIrregularity::periodic(a_y, a_z, wavelength, start);
  for (const double x : {-5.0, 0.0, 19.999}) {
    const IrregularitySample s = irregularity.at(x);
    EXPECT_EQ(s.left_lateral_m, 0.0);
    EXPECT_EQ(s.right_vertical_m, 0.0);
    EXPECT_EQ(s.left_vertical_slope, 0.0);
  }
  for (const double x : {20.0, 27.3, 32.5, 45.0, 70.0, 133.7}) {
    const double phase = 2 * kPi * (x - start) / wavelength;
    const IrregularitySample s = irregularity.at(x);
    const double shape = 0.5 * (1 - std::cos(phase));
    const double shape_slope = 0.5 * (2 * kPi / wavelength) * std::sin(phase);
    // 1e-12 m and 1e-12 (slope, m/m): the same closed form, only rounding differs.
    EXPECT_NEAR(s.left_lateral_m, a_y * shape, 1e-12) << x;
    EXPECT_NEAR(s.right_lateral_m, a_y * shape, 1e-12) << x;
    EXPECT_NEAR(s.left_vertical_m, a_z * shape, 1e-12) << x;
    EXPECT_NEAR(s.right_vertical_m, a_z * shape, 1e-12) << x;
    EXPECT_NEAR(s.left_lateral_slope, a_y * shape_slope, 1e-12) << x;
    EXPECT_NEAR(s.right_vertical_slope, a_z * shape_slope, 1e-12) << x;
  }
  // Half a wavelength in: full amplitude, the profile 10 mm down.
  EXPECT_NEAR(irregularity.at(start + 25.0).left_vertical_m, -0.010, 1e-15);
  EXPECT_NEAR(irregularity.at(start + 25.0).left_lateral_m, 0.010, 1e-15);
  // The slope is the derivative of the value: central difference, h = 1e-4 m, truncation error
  // h^2/6 |f'''| = 2e-14 and rounding 2e-16 |f| / h = 2e-14; tolerance 1e-12.
  const double h = 1e-4;
  for (const double x : {23.0, 41.0, 66.6}) {
    const double difference =
        (irregularity.at(x + h).left_vertical_m - irregularity.at(x - h).left_vertical_m) / (2 * h);
    EXPECT_NEAR(irregularity.at(x).left_vertical_slope, difference, 1e-12) << x;
  }
}

TEST(TrackIrregularity, LeadInFadesInSmoothlyAndThenLeavesTheFormUnchanged) {
  // The periodic form already starts with zero value and slope; a spectrum sample does not, so
  // the fade-in is checked on one.
  const double lead_in = 30.0, start = 10.0;
  SpectrumOptions options;
  options.start_m = start;
  options.lead_in_m = lead_in;
  const TrackIrregularity faded =
      TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, 1000.0, 7, options);
  options.lead_in_m = 0.0;
  const TrackIrregularity plain =
      TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, 1000.0, 7, options);
  EXPECT_NE(plain.at(start).left_vertical_m, 0.0);  // the step the ramp removes
  EXPECT_EQ(faded.at(start).left_vertical_m, 0.0);
  EXPECT_EQ(faded.at(start).left_vertical_slope, 0.0);
  for (const double s : {0.0, 3.0, 15.0, 29.0}) {
    const double g = 0.5 * (1 - std::cos(kPi * s / lead_in));
    const double g_slope = 0.5 * kPi / lead_in * std::sin(kPi * s / lead_in);
    const IrregularitySample p = plain.at(start + s), f = faded.at(start + s);
    // 1e-15 m and 1e-15: the product rule on the same numbers.
    EXPECT_NEAR(f.right_lateral_m, g * p.right_lateral_m, 1e-15) << s;
    EXPECT_NEAR(f.right_lateral_slope, g * p.right_lateral_slope + g_slope * p.right_lateral_m,
                1e-15)
        << s;
  }
  for (const double x : {start + lead_in, start + lead_in + 0.1, 500.0}) {
    EXPECT_EQ(faded.at(x).left_vertical_m, plain.at(x).left_vertical_m) << x;
    EXPECT_EQ(faded.at(x).left_vertical_slope, plain.at(x).left_vertical_slope) << x;
  }
  // The periodic form takes the same ramp.
  const TrackIrregularity periodic = TrackIrregularity::periodic(0.01, -0.01, 50.0, 0.0, 50.0);
  EXPECT_NEAR(periodic.at(25.0).left_vertical_m, -0.01 * 0.5, 1e-15);  // g(25) = 1/2
}

TEST(TrackIrregularity, NoneIsZeroAndInvalidPeriodicInputIsRejected) {
  const IrregularitySample s = TrackIrregularity::none().at(123.0);
  EXPECT_EQ(s.left_lateral_m, 0.0);
  EXPECT_EQ(s.right_vertical_slope, 0.0);
  try {
    TrackIrregularity::periodic(0.01, 0.01, 0.0, 0.0, -1.0);
    FAIL() << "no error";
  } catch (const ConfigError& error) {
    ASSERT_EQ(error.problems().size(), 2u);
    EXPECT_EQ(error.problems()[0], "periodic irregularity: wavelength 0 m must be positive");
    EXPECT_EQ(error.problems()[1], "periodic irregularity: lead-in -1 m must be finite and >= 0");
  }
}

// ---------------------------------------------------------------------------------------------
// Spectra: the shipped coefficient files are the reference for the compiled-in numbers.

struct PowerLaw {
  double f_low, f_high, coefficient, exponent;
};
using ChinaTable = std::map<std::string, std::vector<PowerLaw>>;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  return fields;
}

ChinaTable readChinaTable() {
  std::ifstream file(kIrregularities + "/china_hsr_tbt3352.csv");
  EXPECT_TRUE(file.good());
  ChinaTable table;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("component", 0) == 0) continue;
    const auto f = splitCsv(line);
    table[f[0]].push_back({std::stod(f[2]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5])});
  }
  return table;
}

struct GermanRow {
  double av, aa, ag, omega_c, omega_r, omega_s, b;
};
std::map<std::string, GermanRow> readGermanTable() {
  std::ifstream file(kIrregularities + "/german_spectra.csv");
  EXPECT_TRUE(file.good());
  std::map<std::string, GermanRow> table;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("level", 0) == 0) continue;
    const auto f = splitCsv(line);
    table[f[0]] = {std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4]),
                   std::stod(f[5]), std::stod(f[6]), std::stod(f[7])};
  }
  return table;
}

const std::array<IrregularityComponent, 4> kComponents{
    IrregularityComponent::kVerticalProfile, IrregularityComponent::kAlignment,
    IrregularityComponent::kCrossLevel, IrregularityComponent::kGauge};
const std::array<const char*, 4> kChinaNames{"vertical_profile", "alignment", "cross_level",
                                             "gauge"};

// Target one-sided PSD in m^2/(1/m) from the files, written independently of the library.
double referenceDensity(Spectrum spectrum, int component, double f) {
  static const ChinaTable china = readChinaTable();
  static const std::map<std::string, GermanRow> german = readGermanTable();
  if (spectrum == Spectrum::kChinaHighSpeed) {
    for (const PowerLaw& segment : china.at(kChinaNames[component])) {
      if (f >= segment.f_low && f <= segment.f_high) {
        return 1e-6 * segment.coefficient * std::pow(f, -segment.exponent);  // mm^2 -> m^2
      }
    }
    return 0.0;
  }
  const GermanRow& g = german.at(
      spectrum == Spectrum::kGermanLowInterference ? "low_interference" : "high_interference");
  const double omega = 2 * kPi * f, o2 = omega * omega;
  const double base =
      g.omega_c * g.omega_c / ((o2 + g.omega_r * g.omega_r) * (o2 + g.omega_c * g.omega_c));
  const double difference = base * o2 / (o2 + g.omega_s * g.omega_s);
  const double per_radian = component == 0   ? g.av * base
                            : component == 1 ? g.aa * base
                            : component == 2 ? 4 * g.b * g.b * (g.av / (g.b * g.b)) * difference
                                             : g.ag * difference;
  return 2 * kPi * per_radian;  // per (rad/m) -> per (1/m)
}

TEST(TrackIrregularity, CompiledSpectraMatchTheShippedCoefficientFiles) {
  for (const Spectrum spectrum : {Spectrum::kChinaHighSpeed, Spectrum::kGermanLowInterference,
                                  Spectrum::kGermanHighInterference}) {
    for (int c = 0; c < 4; ++c) {
      for (const double f : {0.005, 0.0101, 0.0187, 0.03, 0.0474, 0.1, 0.1533, 0.29, 0.5}) {
        const double expected = referenceDensity(spectrum, c, f);
        // 1e-12 relative: the same formula on the same decimal numbers.
        EXPECT_NEAR(spectralDensity(spectrum, kComponents[c], f), expected, 1e-12 * expected)
            << static_cast<int>(spectrum) << " " << c << " " << f;
      }
    }
  }
  EXPECT_EQ(spectralDensity(Spectrum::kChinaHighSpeed, IrregularityComponent::kAlignment, 0.6),
            0.0);  // outside the tabulated range
}

// Forward FFT, recursive radix 2: an implementation independent of the library's.
void forwardFft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  if (n == 1) return;
  std::vector<std::complex<double>> even(n / 2), odd(n / 2);
  for (std::size_t i = 0; i < n / 2; ++i) {
    even[i] = a[2 * i];
    odd[i] = a[2 * i + 1];
  }
  forwardFft(even);
  forwardFft(odd);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const std::complex<double> t = std::polar(1.0, -2 * kPi * k / n) * odd[k];
    a[k] = even[k] + t;
    a[k + n / 2] = even[k] - t;
  }
}

// The four track processes of a sample, each as its line spectrum over one period.
struct LineSpectra {
  double line_step_per_m;
  std::array<std::vector<std::complex<double>>, 4> lines;  // profile, alignment, cross, gauge
  double power(int component, std::size_t k) const {
    const double n = static_cast<double>(lines[component].size());
    return 2.0 * std::norm(lines[component][k]) / (n * n);  // one-sided: (amplitude^2) / 2
  }
};

LineSpectra lineSpectra(const TrackIrregularity& irregularity, double length_m, int samples) {
  LineSpectra out{1.0 / length_m, {}};
  for (auto& line : out.lines) line.resize(samples);
  for (int n = 0; n < samples; ++n) {
    const IrregularitySample s = irregularity.at(n * length_m / samples);
    out.lines[0][n] = 0.5 * (s.left_vertical_m + s.right_vertical_m);
    out.lines[1][n] = 0.5 * (s.left_lateral_m + s.right_lateral_m);
    out.lines[2][n] = s.left_vertical_m - s.right_vertical_m;
    out.lines[3][n] = s.left_lateral_m - s.right_lateral_m;
  }
  for (auto& line : out.lines) forwardFft(line);
  return out;
}

double integrate(Spectrum spectrum, int component, double f_low, double f_high) {
  const int steps = 20000;  // Simpson on a log scale; error far below 1e-6 relative
  const double a = std::log(f_low), b = std::log(f_high), h = (b - a) / steps;
  double sum = 0.0;
  for (int i = 0; i <= steps; ++i) {
    const double f = std::exp(a + i * h);
    const double weight = i == 0 || i == steps ? 1 : (i % 2 ? 4 : 2);
    sum += weight * referenceDensity(spectrum, component, f) * f;
  }
  return sum * h / 3.0;
}

struct SpectrumCase {
  Spectrum spectrum;
  double lambda_min_m, lambda_max_m;
};

TEST(TrackIrregularity, SampleSpectrumMatchesTheTargetInOctaveBands) {
  // 20 km sampled at 65536 points (0.31 m, Nyquist 1.6 1/m above every band) over exactly one
  // period of the sample, so the periodogram falls on the synthesised lines. Expected error:
  // no statistical scatter (the method draws random phases with deterministic amplitudes, so a
  // full period holds exactly the target power; a Gaussian sample of 20 km would scatter by
  // 1/sqrt(B L), 10 % in the lowest octave); the line quadrature errs by <= 0.1 % and the
  // spline by <= 0.01 % (lambda_min/16 spacing); measured <= 8e-5. Tolerance: 1 % per band.
  const double length = 20000.0;
  const int samples = 1 << 16;
  for (const SpectrumCase& c : {SpectrumCase{Spectrum::kChinaHighSpeed, 2.0, 200.0},
                                SpectrumCase{Spectrum::kGermanLowInterference, 1.0, 80.0},
                                SpectrumCase{Spectrum::kGermanHighInterference, 1.0, 80.0}}) {
    const TrackIrregularity irregularity =
        TrackIrregularity::fromSpectrum(c.spectrum, c.lambda_min_m, c.lambda_max_m, length, 42);
    const LineSpectra spectra = lineSpectra(irregularity, length, samples);
    const double f_min = 1.0 / c.lambda_max_m, f_max = 1.0 / c.lambda_min_m;
    double worst = 0.0;
    for (int component = 0; component < 4; ++component) {
      double total = 0.0, total_target = 0.0;
      for (double f_low = f_min; f_low < f_max * (1 - 1e-12); f_low *= 2) {
        const double f_high = std::min(2 * f_low, f_max);
        // Lines on an inner band edge are shared half and half; the lines on the outer edges
        // carry the power up to the edge only, and belong wholly to their band.
        const auto k_low = static_cast<std::size_t>(std::lround(f_low * length));
        const auto k_high = static_cast<std::size_t>(std::lround(f_high * length));
        double band = 0.0;
        for (std::size_t k = k_low; k <= k_high; ++k) {
          const bool outer = (k == k_low && f_low == f_min) || (k == k_high && f_high == f_max);
          const bool shared = (k == k_low || k == k_high) && !outer;
          band += (shared ? 0.5 : 1.0) * spectra.power(component, k);
        }
        const double target = integrate(c.spectrum, component, f_low, f_high);
        EXPECT_NEAR(band / target, 1.0, 0.01)
            << static_cast<int>(c.spectrum) << " component " << component << " band " << f_low
            << ".." << f_high << " 1/m";
        worst = std::max(worst, std::abs(band / target - 1.0));
        total += band;
        total_target += target;
      }
      // Nothing outside the band: 1e-6 of the power (spline images and rounding).
      double outside = 0.0;
      for (std::size_t k = 1; k < static_cast<std::size_t>(samples) / 2; ++k) {
        const double f = k / length;
        if (f < f_min * (1 - 1e-9) || f > f_max * (1 + 1e-9))
          outside += spectra.power(component, k);
      }
      EXPECT_LT(outside, 1e-6 * total) << static_cast<int>(c.spectrum) << " " << component;
      RecordProperty("rms_mm_" + std::to_string(static_cast<int>(c.spectrum)) + "_" +
                         std::to_string(component),
                     std::to_string(1e3 * std::sqrt(total)) + " target " +
                         std::to_string(1e3 * std::sqrt(total_target)));
    }
    RecordProperty("worst_band_error_" + std::to_string(static_cast<int>(c.spectrum)),
                   std::to_string(worst));
  }
}

TEST(TrackIrregularity, ChinaSampleRmsMatchesTheReferenceDataHeader) {
  // The reference file's "#rms ... 2-200m" values, by exact integration: profile 1.2203,
  // alignment 0.6678, cross level 0.5235, gauge 0.3437 mm. Tolerance 0.5 % (quadrature 0.1 %).
  const double length = 20000.0;
  const TrackIrregularity irregularity =
      TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, length, 3);
  const std::array<double, 4> expected_mm{1.2203, 0.6678, 0.5235, 0.3437};
  const int samples = 1 << 16;
  std::array<double, 4> sum_squares{};
  double left_right = 0.0, left_left = 0.0, right_right = 0.0;
  for (int n = 0; n < samples; ++n) {
    const IrregularitySample s = irregularity.at(n * length / samples);
    const std::array<double, 4> v{0.5 * (s.left_vertical_m + s.right_vertical_m),
                                  0.5 * (s.left_lateral_m + s.right_lateral_m),
                                  s.left_vertical_m - s.right_vertical_m,
                                  s.left_lateral_m - s.right_lateral_m};
    for (int c = 0; c < 4; ++c) sum_squares[c] += v[c] * v[c];
    left_right += s.left_vertical_m * s.right_vertical_m;
    left_left += s.left_vertical_m * s.left_vertical_m;
    right_right += s.right_vertical_m * s.right_vertical_m;
  }
  // Rails p +- c/2 with independent p and c: correlation (s_p^2 - s_c^2/4) / (s_p^2 + s_c^2/4)
  // = 0.912. The p c products cancel in L R and enter L^2 R^2 only squared; tolerance 0.005.
  const double sp2 = expected_mm[0] * expected_mm[0], sc2 = expected_mm[2] * expected_mm[2];
  EXPECT_NEAR(left_right / std::sqrt(left_left * right_right), (sp2 - sc2 / 4) / (sp2 + sc2 / 4),
              0.005);
  for (int c = 0; c < 4; ++c) {
    const double rms_mm = 1e3 * std::sqrt(sum_squares[c] / samples);
    EXPECT_NEAR(rms_mm / expected_mm[c], 1.0, 0.005) << kChinaNames[c] << " " << rms_mm;
    RecordProperty(std::string("rms_mm_") + kChinaNames[c], std::to_string(rms_mm));
  }
}

// Mean over the in-band lines of cos(phase difference): 1 for equal phases; for independent
// phases zero with standard deviation 1 / sqrt(2 K).
double phaseAgreement(const std::vector<std::complex<double>>& a,
                      const std::vector<std::complex<double>>& b, std::size_t k_low,
                      std::size_t k_high) {
  double sum = 0.0;
  for (std::size_t k = k_low; k <= k_high; ++k) sum += std::cos(std::arg(a[k]) - std::arg(b[k]));
  return sum / static_cast<double>(k_high - k_low + 1);
}

TEST(TrackIrregularity, SeedsRepeatAndRailsAreCorrelatedAsDocumented) {
  const double length = 5000.0;
  const auto make = [&](std::uint64_t seed, bool differences) {
    SpectrumOptions options;
    options.rail_differences = differences;
    return TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, length, seed,
                                           options);
  };
  const TrackIrregularity a = make(11, true), again = make(11, true), other = make(12, true);
  double largest_change = 0.0;
  for (double x = 0.0; x < length; x += 0.77) {
    const IrregularitySample s = a.at(x), t = again.at(x), u = other.at(x);
    EXPECT_EQ(s.left_vertical_m, t.left_vertical_m);  // bit for bit
    EXPECT_EQ(s.right_lateral_slope, t.right_lateral_slope);
    largest_change = std::max(largest_change, std::abs(s.left_vertical_m - u.left_vertical_m));
  }
  EXPECT_GT(largest_change, 1e-3);  // another seed: a different sample (RMS 1.3 mm)

  // Profile, alignment, cross level and gauge have independent phases, and so have two seeds:
  // K = 2476 lines in 2..200 m at 5 km, standard deviation 0.014; tolerance 0.07 (5 sigma).
  const int samples = 1 << 15;
  const LineSpectra sa = lineSpectra(a, length, samples), so = lineSpectra(other, length, samples);
  const std::size_t k_low = 25, k_high = 2500;  // 1/200 and 1/2 1/m at 5 km
  EXPECT_NEAR(phaseAgreement(sa.lines[0], sa.lines[0], k_low, k_high), 1.0, 1e-12);
  for (const auto& [i, j] : {std::pair{0, 2}, std::pair{1, 3}, std::pair{0, 1}, std::pair{2, 3}}) {
    EXPECT_NEAR(phaseAgreement(sa.lines[i], sa.lines[j], k_low, k_high), 0.0, 0.07) << i << j;
  }
  EXPECT_NEAR(phaseAgreement(sa.lines[0], so.lines[0], k_low, k_high), 0.0, 0.07);

  // Without rail differences both rails carry the same profile and alignment, and these are
  // the same as with them (each component has its own random stream).
  const TrackIrregularity same = make(11, false);
  for (double x = 0.0; x < length; x += 3.1) {
    const IrregularitySample s = same.at(x), d = a.at(x);
    EXPECT_EQ(s.left_vertical_m, s.right_vertical_m);
    EXPECT_EQ(s.left_lateral_slope, s.right_lateral_slope);
    // 1e-15 m: the same lines, only the summation order differs.
    EXPECT_NEAR(s.left_vertical_m, 0.5 * (d.left_vertical_m + d.right_vertical_m), 1e-15);
  }
}

TEST(TrackIrregularity, SampleSpacingOnlyChangesTheInterpolation) {
  // lambda_min/16 (default) against lambda_min/8: the spline error at the shortest (2 m) wave
  // is 1e-3 of its amplitude in value and 4e-3 in slope at lambda/8, and that end of the
  // spectrum holds about 0.03 mm and 1e-4 of slope; measured 8e-8 m and 8e-7. Tolerances 1e-6
  // m and 1e-5.
  SpectrumOptions coarse;
  coarse.max_sample_spacing_m = 2.0 / 8;
  const TrackIrregularity fine =
      TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, 2000.0, 5);
  const TrackIrregularity rough =
      TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, 2000.0, 5, coarse);
  EXPECT_LT(fine.sampleSpacing(), 2.0 / 16 + 1e-12);
  EXPECT_GT(rough.sampleSpacing(), fine.sampleSpacing());
  for (double x = 0.0; x < 2000.0; x += 1.37) {
    EXPECT_NEAR(fine.at(x).left_vertical_m, rough.at(x).left_vertical_m, 1e-6) << x;
    EXPECT_NEAR(fine.at(x).right_lateral_slope, rough.at(x).right_lateral_slope, 1e-5) << x;
  }
  // Beyond the run the sample repeats with the run length: 1e-15 m.
  EXPECT_NEAR(fine.at(2000.0 + 123.4).left_vertical_m, fine.at(123.4).left_vertical_m, 1e-15);
}

std::string errorOf(void (*make)()) {
  try {
    make();
  } catch (const ConfigError& error) {
    return error.problems().empty() ? "" : error.problems()[0];
  }
  return "no error";
}

TEST(TrackIrregularity, BadSpectrumRequestsAreRejected) {
  EXPECT_EQ(errorOf([] {
              TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 1.0, 120.0, 1000.0, 1);
            }),
            "China TB/T 3352 spectrum sample: wavelength band [1, 120] m lies outside the range "
            "of the TB/T 3352 coefficients, [2, 200] m");
  EXPECT_EQ(errorOf([] {
              TrackIrregularity::fromSpectrum(Spectrum::kGermanLowInterference, 1.0, 80.0, 50.0, 1);
            }),
            "German low interference spectrum sample: run length 50 m must be at least "
            "lambda_max = 80 m");
  EXPECT_EQ(errorOf([] {
              TrackIrregularity::fromSpectrum(Spectrum::kGermanHighInterference, 5.0, 1.0, 1000.0,
                                              1);
            }),
            "German high interference spectrum sample: wavelength band [5, 1] m must satisfy 0 "
            "< lambda_min < lambda_max");
}

// ---------------------------------------------------------------------------------------------
// Measured irregularity files.

// The formula in the example file's header, mm.
std::array<double, 4> exampleFormula(double x) {
  const auto s = [x](double amplitude, double wavelength, double phase) {
    return amplitude * std::sin(2 * kPi * x / wavelength + phase);
  };
  return {s(-1.2, 40, 0) + s(0.3, 9, 1.0), s(0.8, 60, 0.3) + s(0.2, 12, 2.0),
          s(-1.2, 40, 0) - s(0.25, 11, 0.4), s(0.8, 60, 0.3) - s(0.15, 13, 1.1)};
}
std::array<double, 4> exampleSlope(double x) {
  const auto c = [x](double amplitude, double wavelength, double phase) {
    return amplitude * 2 * kPi / wavelength * std::cos(2 * kPi * x / wavelength + phase);
  };
  return {c(-1.2, 40, 0) + c(0.3, 9, 1.0), c(0.8, 60, 0.3) + c(0.2, 12, 2.0),
          c(-1.2, 40, 0) - c(0.25, 11, 0.4), c(0.8, 60, 0.3) - c(0.15, 13, 1.1)};
}

TEST(TrackIrregularity, MeasuredExampleFileReproducesItsFormula) {
  MeasuredOptions options;
  options.start_m = 100.0;
  const TrackIrregularity irregularity = TrackIrregularity::fromFile(
      kIrregularities + "/example_measured_synthetic.csv", 200.0, options);
  EXPECT_DOUBLE_EQ(irregularity.sampleSpacing(), 0.5);
  // Between the 0.5 m samples, away from the natural spline's end effects (10 m): values to
  // 5e-4 mm (rounding 5e-5 mm, spline 1e-5 mm at 18 samples per 9 m wave) and slopes to 2e-6.
  for (double s = 10.0; s < 190.0; s += 0.37) {
    const IrregularitySample got = irregularity.at(100.0 + s);
    const auto value = exampleFormula(s);
    const auto slope = exampleSlope(s);
    EXPECT_NEAR(got.left_vertical_m, 1e-3 * value[0], 5e-7) << s;
    EXPECT_NEAR(got.left_lateral_m, 1e-3 * value[1], 5e-7) << s;
    EXPECT_NEAR(got.right_vertical_m, 1e-3 * value[2], 5e-7) << s;
    EXPECT_NEAR(got.right_lateral_m, 1e-3 * value[3], 5e-7) << s;
    EXPECT_NEAR(got.left_vertical_slope, 1e-3 * slope[0], 2e-6) << s;
    EXPECT_NEAR(got.right_lateral_slope, 1e-3 * slope[3], 2e-6) << s;
  }
  // At the nodes the data themselves (rounded to 1e-4 mm in the file; 1e-12 m here).
  EXPECT_NEAR(irregularity.at(100.0).left_vertical_m, 0.2524e-3, 1e-12);
  EXPECT_NEAR(irregularity.at(100.5).right_lateral_m, 0.1300e-3, 1e-12);
  EXPECT_EQ(irregularity.at(99.9).left_vertical_m, 0.0);  // before the first row
  // Past the last row (200 m after the first) the last values are held with zero slope.
  EXPECT_EQ(irregularity.at(400.0).left_vertical_m, irregularity.at(300.0).left_vertical_m);
  EXPECT_EQ(irregularity.at(400.0).left_vertical_slope, 0.0);
}

TEST(TrackIrregularity, UnevenlySpacedDataAreResampledToAUniformGrid) {
  // Rows at x = 0, 0.3, 1, 1.2, 2, ... (alternating 0.3 and 0.7 m) of a 20 m sine of 1 mm.
  const std::string path = ::testing::TempDir() + "uneven.csv";
  {
    std::ofstream out(path);
    out << "# units: distance=km irregularity=m\n"
        << "left_lateral,right_lateral,distance,left_vertical,right_vertical,comment\n";
    double x = 0.0;
    for (int i = 0; x <= 100.0; ++i) {
      const double v = 1e-3 * std::sin(2 * kPi * x / 20.0);
      out << v << "," << -v << "," << x / 1000.0 << "," << 2 * v << "," << 0.0 << ",row\n";
      x += i % 2 ? 0.7 : 0.3;
    }
  }
  const TrackIrregularity irregularity = TrackIrregularity::fromFile(path, 99.0);
  EXPECT_NEAR(irregularity.sampleSpacing(), 0.5, 1e-9);  // the mean spacing
  // The two splines (the data's, then the grid's) err by about (k h)^4 / 384 of the amplitude:
  // 1e-7 m here; tolerance 1e-6 m (0.1 %) away from the ends.
  for (double x = 5.0; x < 95.0; x += 0.61) {
    const double v = 1e-3 * std::sin(2 * kPi * x / 20.0);
    EXPECT_NEAR(irregularity.at(x).left_lateral_m, v, 1e-6) << x;
    EXPECT_NEAR(irregularity.at(x).right_lateral_m, -v, 1e-6) << x;
    EXPECT_NEAR(irregularity.at(x).left_vertical_m, 2 * v, 2e-6) << x;
  }
}

std::string writeFile(const std::string& name, const std::string& body) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << body;
  return path;
}

std::string loadError(const std::string& path, double required_length_m) {
  try {
    TrackIrregularity::fromFile(path, required_length_m);
  } catch (const ConfigError& error) {
    return error.problems().empty() ? "" : error.problems()[0];
  }
  return "no error";
}

TEST(TrackIrregularity, BadMeasuredFilesAreRejectedWithFileLineAndReason) {
  const std::string units = "# units: distance=m irregularity=mm\n";
  const std::string names = "distance,left_vertical,left_lateral,right_vertical,right_lateral\n";
  const std::string rows = "0,0,0,0,0\n1,0.1,0,0,0\n2,0.2,0,0,0\n3,0.1,0,0,0\n4,0,0,0,0\n";
  const std::string good = writeFile("good.csv", units + names + rows);
  EXPECT_EQ(loadError(good, 4.0), "no error");

  const std::string no_units = writeFile("no_units.csv", names + rows);
  EXPECT_EQ(loadError(no_units, 4.0),
            no_units + ": missing unit header; add a line '# units: distance=m irregularity=mm'");

  const std::string bad_unit = writeFile("bad_unit.csv", "# units: distance=m irregularity=cm\n");
  EXPECT_EQ(loadError(bad_unit, 4.0),
            bad_unit + ":1: unit 'irregularity=cm' is not supported; use distance=<m|km> " +
                "irregularity=<mm|m>");

  const std::string nan = writeFile("nan.csv", units + names +
                                                   "0,0,0,0,0\n1,0.1,0,0,0\n2,0.2,nan,0,0\n"
                                                   "3,0.1,0,0,0\n4,0,0,0,0\n");
  EXPECT_EQ(loadError(nan, 4.0),
            nan + ":5: value 'nan' in column 'left_lateral' is not a finite number");

  const std::string backwards = writeFile("backwards.csv", units + names +
                                                               "0,0,0,0,0\n1,0.1,0,0,0\n"
                                                               "1,0.2,0,0,0\n3,0.1,0,0,0\n");
  EXPECT_EQ(loadError(backwards, 3.0),
            backwards +
                ":5: value 1 m in column 'distance' does not increase (previous row 1 m); " +
                "the column must increase strictly");

  EXPECT_EQ(loadError(good, 10.0),
            good + ": the data cover 4 m from the first row; the run needs 10 m");

  const std::string no_names = writeFile("no_names.csv", units + rows);
  EXPECT_EQ(loadError(no_names, 4.0),
            no_names + ":2: data before the column names; add a line " +
                "'distance,left_vertical,left_lateral,right_vertical,right_lateral'");

  const std::string missing_column =
      writeFile("missing_column.csv", units + "distance,left_vertical,left_lateral\n" + rows);
  EXPECT_EQ(loadError(missing_column, 4.0),
            missing_column + ":2: column 'right_vertical' is missing; the columns are " +
                "distance,left_vertical,left_lateral,right_vertical,right_lateral");

  const std::string short_row = writeFile("short_row.csv", units + names + "0,0,0\n");
  EXPECT_EQ(loadError(short_row, 0.0), short_row + ":3: 3 values, the column names give 5");

  const std::string few = writeFile("few.csv", units + names + "0,0,0,0,0\n1,0,0,0,0\n");
  EXPECT_EQ(loadError(few, 0.0), few + ": 2 data rows; a measured irregularity needs at least 4");

  EXPECT_EQ(loadError(::testing::TempDir() + "absent.csv", 1.0),
            ::testing::TempDir() + "absent.csv: cannot open measured irregularity file");
}

std::vector<std::string> loadProblems(const std::string& path, double required_length_m) {
  try {
    TrackIrregularity::fromFile(path, required_length_m);
  } catch (const ConfigError& error) {
    return error.problems();
  }
  return {};
}

TEST(TrackIrregularity, EveryProblemOfAMeasuredFileIsReportedWithItsLineColumnAndValue) {
  // A value out of the double range (line 4), a short row (5), a value out of range (6) and a
  // distance that goes back (7); the extra column 'note' is not read. Problems of single lines
  // come in file order, then the order and the range checks of the whole columns.
  const std::string path =
      writeFile("many_problems.csv",
                "# units: distance=km irregularity=mm\n"
                "distance,left_vertical,left_lateral,right_vertical,right_lateral,note\n"
                "0,0,0,0,0,a\n0.001,1e309,0,0,0,b\n0.002,0,0,0\n0.003,0,2000,0,0,c\n"
                "0.0025,0,0,0,0,d\n0.004,0,0,0,-0,e\n");
  const std::vector<std::string> expected{
      path + ":4: value '1e309' in column 'left_vertical' is not a finite number",
      path + ":5: 4 values, the column names give 6",
      path +
          ":7: value 0.0025 km in column 'distance' does not increase (previous row 0.003 km); "
          "the column must increase strictly",
      path +
          ":6: value 2000 mm (2 m) in column 'left_lateral' is out of range; valid range "
          "[-1, 1] m"};
  EXPECT_EQ(loadProblems(path, 0.0), expected);

  const std::string header =
      writeFile("header_problems.csv",
                "# units: distance=m distance=km\n"
                "distance,left_vertical,left_lateral,distance,right_lateral\n0,0,0,0,0\n");
  const std::vector<std::string> header_expected{
      header + ":1: the units line gives distance=<m|km> twice",
      header +
          ":1: the units line does not give irregularity=<mm|m>; write '# units: "
          "distance=<m|km> irregularity=<mm|m>'",
      header + ":2: column 'distance' is named twice (fields 1 and 4)",
      header +
          ":2: column 'right_vertical' is missing; the columns are "
          "distance,left_vertical,left_lateral,right_vertical,right_lateral",
      header + ": 1 data row; a measured irregularity needs at least 4"};
  EXPECT_EQ(loadProblems(header, 0.0), header_expected);
}

// ---------------------------------------------------------------------------------------------
// Wheels, allocation, cost.

TEST(TrackIrregularity, AtWheelsGivesEachWheelItsRailAndRatesVTimesSlope) {
  const TrackIrregularity irregularity =
      TrackIrregularity::fromSpectrum(Spectrum::kGermanLowInterference, 1.0, 80.0, 1000.0, 9);
  const std::array<double, 4> x{117.5, 115.0, 100.0, 97.5};
  const double speed = 200 / 3.6;
  std::array<RailIrregularity, 8> wheels;
  irregularity.atWheels(x.data(), 4, speed, wheels.data());
  for (int w = 0; w < 4; ++w) {
    const IrregularitySample s = irregularity.at(x[w]);
    const RailIrregularity& left = wheels[2 * w];
    const RailIrregularity& right = wheels[2 * w + 1];
    EXPECT_EQ(left.lateral_m, s.left_lateral_m);
    EXPECT_EQ(left.vertical_m, s.left_vertical_m);
    EXPECT_EQ(right.lateral_m, s.right_lateral_m);
    EXPECT_EQ(right.vertical_m, s.right_vertical_m);
    EXPECT_EQ(left.lateral_rate_mps, speed * s.left_lateral_slope);  // exactly V dJ/dx
    EXPECT_EQ(left.vertical_rate_mps, speed * s.left_vertical_slope);
    EXPECT_EQ(right.lateral_rate_mps, speed * s.right_lateral_slope);
    EXPECT_EQ(right.vertical_rate_mps, speed * s.right_vertical_slope);
    EXPECT_NE(left.vertical_m, right.vertical_m);  // cross level is present by default
  }
  // The rate is the time derivative along the run: (J(x + V dt) - J(x - V dt)) / (2 dt) with
  // dt = 1e-5 s, truncation (V dt)^2 / 6 |J'''| V < 1e-8 m/s (|J'''| < 3e-3 1/m^2) and
  // rounding 1e-14 m/s; tolerance 1e-7 m/s.
  const double dt = 1e-5;
  const double rate = (irregularity.at(x[0] + speed * dt).right_vertical_m -
                       irregularity.at(x[0] - speed * dt).right_vertical_m) /
                      (2 * dt);
  EXPECT_NEAR(wheels[1].vertical_rate_mps, rate, 1e-7);
}

TEST(TrackIrregularity, HotCallsDoNotAllocate) {
  // Guard: the hook sees an allocation made here.
  allocations = 0;
  counting = true;
  void* volatile probe = std::malloc(64);
  counting = false;
  std::free(probe);
  EXPECT_GE(allocations.load(), 1);

  const std::vector<TrackIrregularity> kinds{
      TrackIrregularity::none(), TrackIrregularity::periodic(0.01, -0.01, 50.0, 0.0, 20.0),
      TrackIrregularity::fromSpectrum(Spectrum::kChinaHighSpeed, 2.0, 200.0, 1000.0, 1),
      TrackIrregularity::fromFile(kIrregularities + "/example_measured_synthetic.csv", 100.0)};
  std::array<RailIrregularity, 8> wheels;
  double sink = 0.0;
  allocations = 0;
  counting = true;
  for (const TrackIrregularity& irregularity : kinds) {
    for (int n = 0; n < 10000; ++n) {
      const std::array<double, 4> x{17.5 + 0.01 * n, 15.0 + 0.01 * n, 2.5 + 0.01 * n, 0.01 * n};
      irregularity.atWheels(x.data(), 4, 55.6, wheels.data());
      sink += wheels[3].vertical_rate_mps + irregularity.at(0.02 * n).left_lateral_m;
    }
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// Nanoseconds per at() call: the hot-loop pattern (4 wheelsets 2.5 m apart advancing by V dt =
// 0.56 mm per step, cache-resident) or positions drawn over the whole run (cache misses).
double nanosecondsPerCall(const TrackIrregularity& irregularity, bool scattered, double length) {
  const int calls = 2'000'000;
  std::uint64_t state = 12345;
  double sink = 0.0;
  const auto begin = std::chrono::steady_clock::now();
  for (int n = 0; n < calls; ++n) {
    double x = 20.0 + (n >> 2) * 5.56e-4 + 2.5 * (n & 3);
    if (scattered) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;  // LCG, a few ns
      x = length * static_cast<double>(state >> 11) * 0x1.0p-53;
    }
    const IrregularitySample s = irregularity.at(x);
    sink += s.left_vertical_m + s.right_lateral_slope;
  }
  const auto end = std::chrono::steady_clock::now();
  EXPECT_TRUE(std::isfinite(sink));
  return std::chrono::duration<double, std::nano>(end - begin).count() / calls;
}

TEST(TrackIrregularity, CostOfAtIsWellUnderHalfAMicrosecond) {
  // Recorded for docs/PERFORMANCE.md; the bound is the requirement (< 500 ns), kept loose so
  // that a loaded machine does not fail the test.
  const TrackIrregularity periodic = TrackIrregularity::periodic(0.01, -0.01, 50.0, 0.0);
  const TrackIrregularity spectrum =
      TrackIrregularity::fromSpectrum(Spectrum::kGermanLowInterference, 1.0, 80.0, 20000.0, 2);
  const std::array<std::pair<const char*, double>, 3> results{
      std::pair{"periodic_ns", nanosecondsPerCall(periodic, false, 20000.0)},
      std::pair{"spectrum_20km_sequential_ns", nanosecondsPerCall(spectrum, false, 20000.0)},
      std::pair{"spectrum_20km_scattered_ns", nanosecondsPerCall(spectrum, true, 20000.0)}};
  for (const auto& [name, ns] : results) {
    RecordProperty(name, std::to_string(ns));
    std::printf("at(): %s = %.1f\n", name, ns);
    EXPECT_LT(ns, 500.0) << name;
  }
  RecordProperty("spectrum_20km_nodes", std::to_string(spectrum.storedNodes()));
}

}  // namespace
}  // namespace vtd

// Track irregularity of both rails along the track (paper Sec. 5): none, the periodic cosine of
// Sec. 5.1, a random sample synthesised from a track spectrum, or a measured record read from
// CSV. Immutable after construction; at() and atWheels() are the hot-loop calls (4 wheelsets
// per time step) and neither allocates. Conventions and readings are in docs/MODEL.md.
//
// Axes REP-103: lateral (alignment) positive to the left (+y), vertical (profile) positive up
// (+z). The paper's profile amplitude A = -10 mm is therefore a dip: the rail goes down by up to
// 10 mm. Cross level is z_left - z_right; gauge deviation is y_left - y_right (a wider gauge is
// positive).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vtd {

/// Track irregularity at one wheel's rail (m) and its rate d/dt = V dJ/dx (Eq. 26), m/s.
struct RailIrregularity {
  double lateral_m = 0.0;
  double vertical_m = 0.0;
  double lateral_rate_mps = 0.0;
  double vertical_rate_mps = 0.0;
};

/// Irregularity of both rails at one track coordinate: left and right rail lateral (alignment)
/// and vertical (profile), m, and their derivatives d/dx (1, i.e. m/m).
struct IrregularitySample {
  double left_lateral_m = 0.0, left_vertical_m = 0.0;
  double right_lateral_m = 0.0, right_vertical_m = 0.0;
  double left_lateral_slope = 0.0, left_vertical_slope = 0.0;
  double right_lateral_slope = 0.0, right_vertical_slope = 0.0;
};

/// Track spectra with compiled-in coefficients (copies with their sources in
/// config/irregularities/; the test checks the two agree).
enum class Spectrum {
  kChinaHighSpeed,          ///< TB/T 3352-2014 ballastless track, wavelengths 2..200 m
  kGermanLowInterference,   ///< ORE B176 / DB "low interference"
  kGermanHighInterference,  ///< ORE B176 / DB "high interference"
};

/// The four track-geometry processes of a spectrum.
enum class IrregularityComponent {
  kVerticalProfile,  ///< mean of the two rails' vertical, m
  kAlignment,        ///< mean of the two rails' lateral, m
  kCrossLevel,       ///< z_left - z_right, m
  kGauge,            ///< y_left - y_right, m
};

/// One-sided PSD of `component` at spatial frequency `frequency_per_m` (f = 1/wavelength),
/// in m^2/(1/m): its integral over f > 0 is the variance. Converted from each source's form:
/// China S(f) = A f^-n in mm^2/(1/m); Germany S(Omega) in m^2/(rad/m) with Omega = 2 pi f, so
/// S_f(f) = 2 pi S(2 pi f); the German cross level is an angle PSD, times (2 b)^2 for the height.
/// The Chinese spectrum is zero outside its range 0.005..0.5 1/m.
double spectralDensity(Spectrum spectrum, IrregularityComponent component, double frequency_per_m);

/// Options of TrackIrregularity::fromSpectrum().
struct SpectrumOptions {
  double start_m = 0.0;    ///< track coordinate where the sample begins; zero before it
  double lead_in_m = 0.0;  ///< length of the 0.5 (1 - cos) fade-in after start_m; 0 = none
  /// Largest spacing of the stored sample, m (0: lambda_min / 16, where the cubic spline errs
  /// by 6e-5 of the shortest wave's amplitude and 5e-4 of its slope). At most lambda_min / 4.
  double max_sample_spacing_m = 0.0;
  /// True: each rail is profile (alignment) +- half the cross level (gauge), four independent
  /// processes. False: both rails carry the same profile and alignment (as in Sec. 5.1).
  bool rail_differences = true;
};

/// Options of TrackIrregularity::fromFile().
struct MeasuredOptions {
  double start_m = 0.0;    ///< track coordinate of the file's first row; zero before it
  double lead_in_m = 0.0;  ///< length of the 0.5 (1 - cos) fade-in after start_m; 0 = none
};

/// The irregularity of both rails as a function of the track coordinate x. Copies share the
/// stored sample.
///
/// Storage and cost: the periodic form is evaluated in closed form (one sincos). Spectrum and
/// measured irregularities are stored as an interpolating cubic B-spline on a uniform grid,
/// four rails' channels interleaved (32 bytes per node, O(run length / spacing) memory); a call
/// reads 4 consecutive nodes: 15-20 ns in cache (the hot loop's slowly advancing wheelsets),
/// 40-100 ns with a cache miss, whatever the run length.
class TrackIrregularity {
 public:
  /// A smooth track: every value and slope is zero.
  static TrackIrregularity none();

  /// The paper's periodic form 0.5 A (1 - cos 2 pi (x - start) / lambda) on both rails, lateral
  /// amplitude A_y and vertical A_z (peak-to-peak, may be negative), zero before `start_m`, and
  /// multiplied by the fade-in 0.5 (1 - cos pi (x - start) / lead_in) over `lead_in_m`.
  /// Throws ConfigError for a non-positive wavelength, a negative lead-in or a non-finite input.
  static TrackIrregularity periodic(double lateral_amplitude_m, double vertical_amplitude_m,
                                    double wavelength_m, double start_m, double lead_in_m = 0.0);

  /// A random sample of `spectrum` over wavelengths [lambda_min, lambda_max] on a run of
  /// `length_m`, by harmonic superposition (Shinozuka): z(s) = sum_k sqrt(2 S(f_k) df_k)
  /// cos(2 pi f_k s + phi_k) over the lines f_k = k / length_m in the band, df_k = 1 / length_m
  /// (the end lines' cells stop at the band edges), with deterministic amplitudes and phases
  /// uniform in [0, 2 pi) from std::mt19937_64 seeded by (seed, component), summed by one
  /// inverse FFT per component. The sample repeats with period length_m beyond the run.
  /// Throws ConfigError for an empty band, a run shorter than lambda_max, a band outside the
  /// spectrum's range, or a spacing above lambda_min / 4.
  static TrackIrregularity fromSpectrum(Spectrum spectrum, double lambda_min_m, double lambda_max_m,
                                        double length_m, std::uint64_t seed,
                                        const SpectrumOptions& options = {});

  /// A measured irregularity from a CSV file (read by readCsvTable): a
  /// '# units: distance=<m|km> irregularity=<mm|m>' line, the column names
  /// distance,left_vertical,left_lateral,right_vertical,right_lateral (any order, other columns
  /// ignored), then rows of numbers. Distance increases strictly; the first row is at
  /// options.start_m. The data are resampled at their mean spacing by a natural cubic spline.
  /// Throws one ConfigError listing every problem of the file with its line, column and value:
  /// missing units header or column names, a missing column, a row of another length, a value
  /// that is not a finite number or is out of range (|distance| <= 1e9 m, |value| <= 1 m), a
  /// distance that does not increase, fewer than 4 rows; then, for a readable file, data
  /// shorter than `required_length_m`.
  static TrackIrregularity fromFile(const std::string& path, double required_length_m,
                                    const MeasuredOptions& options = {});

  /// Both rails at track coordinate x_m. Before the start everything is zero; past the end of
  /// a measured record its last values are held (zero slope); a spectrum sample repeats.
  IrregularitySample at(double x_m) const;

  /// Fills the wheels' RailIrregularity out[2 w + side] (side 0 left) at the wheelset positions
  /// wheelset_x_m[0 .. wheelsets - 1]; rates are V dJ/dx (paper Eq. 26).
  void atWheels(const double* wheelset_x_m, int wheelsets, double speed_mps,
                RailIrregularity* out) const;

  /// Spacing of the stored sample, m; 0 for the closed forms (none, periodic).
  double sampleSpacing() const { return spacing_m_; }
  /// Number of stored spline nodes (32 bytes each); 0 for the closed forms.
  std::size_t storedNodes() const { return nodes_ ? nodes_->size() : 0; }

 private:
  enum class Kind { kNone, kPeriodic, kGrid };
  /// Spline coefficients of the four channels at one node, in IrregularitySample order.
  struct Node {
    double left_lateral, left_vertical, right_lateral, right_vertical;
  };

  TrackIrregularity() = default;
  /// Uniform cubic B-spline sample; `nodes` holds the coefficients c_-1 .. c_M+1.
  static TrackIrregularity grid(std::vector<Node> nodes, double spacing_m, bool periodic,
                                double start_m, double lead_in_m);
  void evaluateGrid(double from_start_m, IrregularitySample& s) const;

  Kind kind_ = Kind::kNone;
  double start_m_ = 0.0;
  double lead_in_m_ = 0.0;
  // Periodic form.
  double lateral_amplitude_m_ = 0.0, vertical_amplitude_m_ = 0.0;
  double wavenumber_per_m_ = 0.0;  // 2 pi / lambda
  // Grid: M intervals of spacing_m_ from start_m_.
  std::shared_ptr<const std::vector<Node>> nodes_;
  double spacing_m_ = 0.0;
  double inverse_spacing_ = 0.0;
  int intervals_ = 0;
  bool periodic_grid_ = false;
};

}  // namespace vtd

#include "vehicle_track_dynamics/core/track/track_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vehicle_track_dynamics/core/common/errors.hpp"

namespace vtd {

namespace track_dof {
std::string name(int row, int mode) {
  static const char* const kNames[kPerMode] = {
      "left_rail.lateral",  "left_rail.vertical",  "left_rail.torsion",
      "right_rail.lateral", "right_rail.vertical", "right_rail.torsion",
      "sleeper.lateral",    "sleeper.vertical",    "sleeper.roll"};
  return std::string(row >= 0 && row < kPerMode ? kNames[row] : "track") + "[mode " +
         std::to_string(mode) + "]";
}
}  // namespace track_dof

namespace {

using namespace track_dof;
using BlockRow = Eigen::Matrix<double, 1, kPerMode>;

// Two doubles in a register (SSE2 on x86-64, NEON on AArch64, scalar pairs elsewhere); the
// aligned(8) variant loads from any double's address.
typedef double Pair __attribute__((vector_size(16)));
typedef double UnalignedPair __attribute__((vector_size(16), aligned(8)));

inline Pair load(const double* p) { return *reinterpret_cast<const UnalignedPair*>(p); }

void addSpring(const BlockRow& g, double k, double c, TrackMatrix9& stiffness,
               TrackMatrix9& damping) {
  stiffness.noalias() += k * g.transpose() * g;
  damping.noalias() += c * g.transpose() * g;
}

// integral_0^X cos(w s + c) ds
double integralCos(double w, double c, double length) {
  if (std::abs(w) < 1e-14) return length * std::cos(c);
  return (std::sin(w * length + c) - std::sin(c)) / w;
}

}  // namespace

TrackModel::TrackModel(const TrackParameters& parameters)
    : parameters_(parameters),
      modes_(parameters.modes_per_direction),
      sleepers_(parameters.sleepers_in_window),
      window_length_m_((parameters.sleepers_in_window + 1) * parameters.sleeper.spacing_m),
      load_scale_(2.0 / (parameters.sleepers_in_window + 1)) {
  if (modes_ > sleepers_) {
    throw ModelError("track: modes_per_direction (" + std::to_string(modes_) +
                     ") exceeds sleepers_in_window (" + std::to_string(sleepers_) + ")");
  }
  const auto& rail = parameters_.rail;
  const auto& sleeper = parameters_.sleeper;
  const double bay = sleeper.spacing_m;

  // Masses per wavenumber block, normalised by the bay length (see header).
  const double rail_mass = rail.mass_per_length_kg_per_m * bay;
  const double rail_torsion_inertia = rail.density_kg_per_m3 * rail.polar_area_moment_m4 * bay;
  block_mass_ << rail_mass, rail_mass, rail_torsion_inertia, rail_mass, rail_mass,
      rail_torsion_inertia, sleeper.mass_kg, sleeper.mass_kg, sleeper.roll_inertia_kgm2;
  inverse_mass_ = block_mass_.cwiseInverse();

  // Fasteners and subgrade: each element's elongation is a row g over the 9 block DOFs.
  support_stiffness_.setZero();
  damping_.setZero();
  const double a = rail.foot_below_twist_centre_m;
  const double b = rail.fastener_half_spacing_m;
  const double d = rail.half_distance_between_rails_m;
  const auto& fastener = parameters_.fastener;
  const auto& subgrade = parameters_.subgrade;
  for (int r = 0; r < 2; ++r) {
    const double side = r == 0 ? 1.0 : -1.0;  // left rail at +d
    const int o = railRow(r);
    // Lateral fastener at the rail foot: foot moves y_r + a phi_r; sleeper seat moves y_s.
    BlockRow lateral = BlockRow::Zero();
    lateral(o + 0) = 1.0;
    lateral(o + 2) = a;
    lateral(kSleeperLateral) = -1.0;
    addSpring(lateral, fastener.lateral_stiffness_n_per_m, fastener.lateral_damping_ns_per_m,
              support_stiffness_, damping_);
    // Two vertical fastener forces at +/- b from the rail centre line, half the stiffness each.
    for (const double sigma : {1.0, -1.0}) {
      BlockRow vertical = BlockRow::Zero();
      vertical(o + 1) = 1.0;
      vertical(o + 2) = sigma * b;
      vertical(kSleeperVertical) = -1.0;
      vertical(kSleeperRoll) = -(side * d + sigma * b);
      addSpring(vertical, 0.5 * fastener.vertical_stiffness_n_per_m,
                0.5 * fastener.vertical_damping_ns_per_m, support_stiffness_, damping_);
    }
    // Subgrade under this sleeper end.
    BlockRow ground_vertical = BlockRow::Zero();
    ground_vertical(kSleeperVertical) = 1.0;
    ground_vertical(kSleeperRoll) = side * d;
    addSpring(ground_vertical, subgrade.vertical_stiffness_n_per_m,
              subgrade.vertical_damping_ns_per_m, support_stiffness_, damping_);
    BlockRow ground_lateral = BlockRow::Zero();
    ground_lateral(kSleeperLateral) = 1.0;
    addSpring(ground_lateral, subgrade.lateral_stiffness_n_per_m, subgrade.lateral_damping_ns_per_m,
              support_stiffness_, damping_);
  }

  // Beam stiffness of each mode: EI kappa^4 and GJ kappa^2, times the bay normalisation.
  beam_stiffness_.setZero(kPerMode, modes_);
  for (int k = 1; k <= modes_; ++k) {
    const double kappa = k * M_PI / window_length_m_;
    const double lateral =
        rail.youngs_modulus_pa * rail.lateral_bending_area_moment_m4 * std::pow(kappa, 4) * bay;
    const double vertical =
        rail.youngs_modulus_pa * rail.vertical_bending_area_moment_m4 * std::pow(kappa, 4) * bay;
    const double torsion = rail.shear_modulus_pa * rail.torsion_constant_m4 * kappa * kappa * bay;
    for (int r = 0; r < 2; ++r) {
      beam_stiffness_(railRow(r) + 0, k - 1) = lateral;
      beam_stiffness_(railRow(r) + 1, k - 1) = vertical;
      beam_stiffness_(railRow(r) + 2, k - 1) = torsion;
    }
  }
  const TrackMatrix9 scaled_stiffness = inverse_mass_.asDiagonal() * support_stiffness_;
  const TrackMatrix9 scaled_damping = inverse_mass_.asDiagonal() * damping_;
  for (int r = 0; r < kPerMode; ++r) {
    for (int c = 0; c < kPerMode; ++c) {
      if (scaled_stiffness(r, c) != 0.0) {
        inverse_mass_support_stiffness_.push_back({r, c, scaled_stiffness(r, c)});
      }
      if (scaled_damping(r, c) != 0.0)
        inverse_mass_damping_.push_back({r, c, scaled_damping(r, c)});
    }
  }
  inverse_mass_beam_stiffness_ = inverse_mass_.asDiagonal() * beam_stiffness_;
  // The same entries grouped by row for computeAcceleration(), with the column as an offset
  // from the row in the row-major 9 x K block.
  for (int r = 0; r < kPerMode; ++r) {
    stiffness_rows_[r] = static_cast<int>(stiffness_entries_.size());
    damping_rows_[r] = static_cast<int>(damping_entries_.size());
    for (const SparseEntry& entry : inverse_mass_support_stiffness_) {
      if (entry.row == r)
        stiffness_entries_.push_back({static_cast<long>(entry.col - r) * modes_, entry.value});
    }
    for (const SparseEntry& entry : inverse_mass_damping_) {
      if (entry.row == r)
        damping_entries_.push_back({static_cast<long>(entry.col - r) * modes_, entry.value});
    }
  }
  stiffness_rows_[kPerMode] = static_cast<int>(stiffness_entries_.size());
  damping_rows_[kPerMode] = static_cast<int>(damping_entries_.size());

  // Window shift operators. Rails: L2 projection of w(x + L_s) on the modes over [0, L - L_s].
  const double length = window_length_m_;
  Eigen::MatrixXd rail_shift(modes_, modes_);
  for (int k = 1; k <= modes_; ++k) {
    for (int l = 1; l <= modes_; ++l) {
      const double phase = l * M_PI * bay / length;
      const double minus = integralCos((l - k) * M_PI / length, phase, length - bay);
      const double plus = integralCos((l + k) * M_PI / length, phase, length - bay);
      rail_shift(k - 1, l - 1) = (2.0 / length) * 0.5 * (minus - plus);
    }
  }
  // Sleepers: new sleeper j is old sleeper j + 1; the sleeper entering the window is at rest.
  // shift(k, l) = sum over j < J of sin(k theta j) sin(l theta (j + 1)): one product of a table
  // of the sleepers' mode shapes with itself shifted by a sleeper.
  const double theta = M_PI / (sleepers_ + 1);
  Eigen::MatrixXd sleeper_shapes(sleepers_, modes_);  // (j - 1, k - 1): sin(k theta j)
  for (int j = 1; j <= sleepers_; ++j) {
    for (int k = 1; k <= modes_; ++k) sleeper_shapes(j - 1, k - 1) = std::sin(k * theta * j);
  }
  const Eigen::MatrixXd sleeper_shift =
      load_scale_ * (sleeper_shapes.topRows(sleepers_ - 1).transpose() *
                     sleeper_shapes.bottomRows(sleepers_ - 1));
  rail_shift_transposed_ = rail_shift.transpose();
  sleeper_shift_transposed_ = sleeper_shift.transpose();

  for (int k = 1; k <= modes_; ++k) {
    highest_frequency_rad_per_s_ =
        std::max(highest_frequency_rad_per_s_, 2.0 * M_PI * blockFrequenciesHz(k).maxCoeff());
  }
}

TrackMatrix9 TrackModel::blockStiffness(int k) const {
  TrackMatrix9 stiffness = support_stiffness_;
  stiffness.diagonal() += beam_stiffness_.col(k - 1);
  return stiffness;
}

Eigen::Matrix<double, kPerMode, 1> TrackModel::blockFrequenciesHz(int k) const {
  const Eigen::Matrix<double, kPerMode, 1> scale = inverse_mass_.cwiseSqrt();
  const TrackMatrix9 reduced = scale.asDiagonal() * blockStiffness(k) * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<TrackMatrix9> solver(reduced, Eigen::EigenvaluesOnly);
  return solver.eigenvalues().cwiseMax(0.0).cwiseSqrt() / (2.0 * M_PI);
}

TrackState TrackModel::restState(double centre_x_m) const {
  TrackState state;
  state.x.setZero(kPerMode, modes_);
  state.v.setZero(kPerMode, modes_);
  state.a.setZero(kPerMode, modes_);
  state.a_prev.setZero(kPerMode, modes_);
  state.scratch.setZero(kPerMode, modes_);
  state.window_origin_m = centre_x_m - 0.5 * window_length_m_;
  return state;
}

void TrackModel::addLoad(const TrackState& state, const RailLoad& load, TrackBlock& f) const {
  const double local = load.x_m - state.window_origin_m;
  if (local <= 0.0 || local >= window_length_m_) return;  // off the window: carried by nothing
  const double theta = M_PI * local / window_length_m_;
  const double two_cos = 2.0 * std::cos(theta);
  const int row = railRow(static_cast<int>(load.rail));
  const double fy = load_scale_ * load.lateral_n;
  const double fz = load_scale_ * load.vertical_n;
  const double mx = load_scale_ * load.torsion_nm;
  // sin(k theta) by the recurrence sin((k+1)t) = 2 cos t sin(k t) - sin((k-1)t).
  double s_prev = 0.0;
  double s = std::sin(theta);
  for (int k = 0; k < modes_; ++k) {
    f(row + 0, k) += fy * s;
    f(row + 1, k) += fz * s;
    f(row + 2, k) += mx * s;
    const double s_next = two_cos * s - s_prev;
    s_prev = s;
    s = s_next;
  }
}

void TrackModel::modeShapes(const TrackState& state, const double* x_m, int count,
                            ModeShapes& shapes) const {
  constexpr int kMaxSections = 16;
  double two_cos[kMaxSections], s[kMaxSections], s_prev[kMaxSections];
  for (int first = 0; first < count; first += kMaxSections) {
    const int n = std::min(kMaxSections, count - first);
    for (int i = 0; i < n; ++i) {
      const double local = x_m[first + i] - state.window_origin_m;
      const bool inside = local > 0.0 && local < window_length_m_;
      const double theta = inside ? M_PI * local / window_length_m_ : 0.0;
      two_cos[i] = 2.0 * std::cos(theta);
      s[i] = std::sin(theta);  // 0 outside the window: the recurrence then stays at 0
      s_prev[i] = 0.0;
    }
    // Independent recurrences side by side, so their latency chains overlap.
    for (int k = 0; k < modes_; ++k) {
      for (int i = 0; i < n; ++i) {
        shapes(first + i, k) = s[i];
        const double next = two_cos[i] * s[i] - s_prev[i];
        s_prev[i] = s[i];
        s[i] = next;
      }
    }
  }
}

Eigen::Vector3d TrackModel::railPointCompliance(double x_local_m) const {
  // A force F at x gives the modal forces load_scale F sin(k pi x / L) (addLoad) and the point
  // the acceleration sum_k sin(k pi x / L) times those over the block mass.
  double sum_of_squares = 0.0;
  for (int k = 1; k <= modes_; ++k) {
    const double shape = std::sin(k * M_PI * x_local_m / window_length_m_);
    sum_of_squares += shape * shape;
  }
  using namespace track_dof;
  return load_scale_ * sum_of_squares *
         Eigen::Vector3d(inverse_mass_(kLeftLateral), inverse_mass_(kLeftVertical),
                         inverse_mass_(kLeftTorsion));
}

void TrackModel::addLoad(const RailLoad& load, const ModeShapeRow& shape, TrackBlock& f) const {
  const int row = railRow(static_cast<int>(load.rail));
  f.row(row + 0) += (load_scale_ * load.lateral_n) * shape;
  f.row(row + 1) += (load_scale_ * load.vertical_n) * shape;
  f.row(row + 2) += (load_scale_ * load.torsion_nm) * shape;
}

void TrackModel::assembleWheelsetLoads(const RailLoad* loads, int wheelsets,
                                       const ModeShapes& shapes, TrackBlock& f) const {
  // The same sums, in the same order, as setZero() then addLoad() wheel by wheel (0 + x is
  // exact), element by element, so that each rail row is written once.
  constexpr int kMaxWheelsets = 8;
  const int modes = modes_;
  const int count = std::min(wheelsets, kMaxWheelsets);
  for (int r = 0; r < 6; ++r) {
    const int side = r / 3, component = r % 3;
    double c[kMaxWheelsets];
    const double* shape[kMaxWheelsets];
    for (int w = 0; w < count; ++w) {
      const RailLoad& load = loads[2 * w + side];
      c[w] = load_scale_ * (component == 0   ? load.lateral_n
                            : component == 1 ? load.vertical_n
                                             : load.torsion_nm);
      shape[w] = shapes.data() + w * shapes.cols();
    }
    double* const out = f.data() + r * modes;
    if (count == 4) {  // the vehicle's four wheelsets: one fused pass
      for (int k = 0; k < modes; ++k) {
        out[k] = c[0] * shape[0][k] + c[1] * shape[1][k] + c[2] * shape[2][k] + c[3] * shape[3][k];
      }
    } else {
      std::fill(out, out + modes, 0.0);
      for (int w = 0; w < count; ++w) {
        for (int k = 0; k < modes; ++k) out[k] += c[w] * shape[w][k];
      }
    }
  }
  f.bottomRows<3>().setZero();
  for (int w = kMaxWheelsets; w < wheelsets; ++w) {  // beyond the fused ones: as addLoad()
    addLoad(loads[2 * w], shapes.row(w), f);
    addLoad(loads[2 * w + 1], shapes.row(w), f);
  }
}

void TrackModel::railMotionPair(const TrackState& state, const ModeShapeRow& shape,
                                RailSectionMotion& left, RailSectionMotion& right) const {
  // The 12 dot products of both rails' rows with the shape in one pass per rail, each summed
  // in the order of Eigen's vectorised dot (two pair accumulators over blocks of four, joined,
  // a last pair, the halves, then the odd tail), so that the result is that of railMotion().
  const int n = modes_;
  const int end4 = n / 4 * 4, end2 = n / 2 * 2;
  const double* const sh = shape.data();
  for (int side = 0; side < 2; ++side) {
    RailSectionMotion& motion = side == 0 ? left : right;
    const int row = railRow(side);
    const double* rows[6] = {state.x.data() + (row + 0) * n, state.x.data() + (row + 1) * n,
                             state.x.data() + (row + 2) * n, state.v.data() + (row + 0) * n,
                             state.v.data() + (row + 1) * n, state.v.data() + (row + 2) * n};
    double result[6];
    if (end2 == 0) {
      for (int d = 0; d < 6; ++d) {
        result[d] = n == 0 ? 0.0 : sh[0] * rows[d][0];
      }
    } else {
      Pair acc0[6], acc1[6];
      const Pair s0 = load(sh);
      for (int d = 0; d < 6; ++d) acc0[d] = s0 * load(rows[d]);
      if (end2 > 2) {
        const Pair s1 = load(sh + 2);
        for (int d = 0; d < 6; ++d) acc1[d] = s1 * load(rows[d] + 2);
        for (int k = 4; k < end4; k += 4) {
          const Pair a = load(sh + k), b = load(sh + k + 2);
          for (int d = 0; d < 6; ++d) {
            acc0[d] += a * load(rows[d] + k);
            acc1[d] += b * load(rows[d] + k + 2);
          }
        }
        for (int d = 0; d < 6; ++d) acc0[d] += acc1[d];
        if (end2 > end4) {
          const Pair a = load(sh + end4);
          for (int d = 0; d < 6; ++d) acc0[d] += a * load(rows[d] + end4);
        }
      }
      for (int d = 0; d < 6; ++d) result[d] = acc0[d][0] + acc0[d][1];
    }
    for (int k = std::max(end2, 1); k < n; ++k) {
      for (int d = 0; d < 6; ++d) result[d] += sh[k] * rows[d][k];
    }
    motion.lateral_m = result[0];
    motion.vertical_m = result[1];
    motion.roll_rad = result[2];
    motion.lateral_mps = result[3];
    motion.vertical_mps = result[4];
    motion.roll_radps = result[5];
  }
}

RailSectionMotion TrackModel::railMotion(const TrackState& state, RailSide rail,
                                         const ModeShapeRow& shape) const {
  const int row = railRow(static_cast<int>(rail));
  RailSectionMotion motion;
  motion.lateral_m = shape.dot(state.x.row(row + 0));
  motion.vertical_m = shape.dot(state.x.row(row + 1));
  motion.roll_rad = shape.dot(state.x.row(row + 2));
  motion.lateral_mps = shape.dot(state.v.row(row + 0));
  motion.vertical_mps = shape.dot(state.v.row(row + 1));
  motion.roll_radps = shape.dot(state.v.row(row + 2));
  return motion;
}

namespace {

// 2 kPairs wavenumbers of one row of a = M^-1 f - M^-1 K_beam x - (M^-1 K_b) x - (M^-1 C_b) v,
// from element `i` of the block: the tile stays in registers while the support entries of the
// row ([k_begin, k_end) for K, [c_begin, c_end) for C) are applied.
template <int kPairs, class Entry>
inline void accelerationTile(int i, double inverse_mass, const double* beam, const Entry* k_begin,
                             const Entry* k_end, const Entry* c_begin, const Entry* c_end,
                             const double* x, const double* v, const double* f, double* a) {
  const Pair mass = {inverse_mass, inverse_mass};
  Pair acc[kPairs];
  for (int t = 0; t < kPairs; ++t) {
    acc[t] = mass * load(f + i + 2 * t) - load(beam + i + 2 * t) * load(x + i + 2 * t);
  }
  for (const Entry* e = k_begin; e != k_end; ++e) {
    const double* const xc = x + e->offset + i;
    const Pair value = {e->value, e->value};
    for (int t = 0; t < kPairs; ++t) acc[t] -= value * load(xc + 2 * t);
  }
  for (const Entry* e = c_begin; e != c_end; ++e) {
    const double* const vc = v + e->offset + i;
    const Pair value = {e->value, e->value};
    for (int t = 0; t < kPairs; ++t) acc[t] -= value * load(vc + 2 * t);
  }
  for (int t = 0; t < kPairs; ++t) *reinterpret_cast<UnalignedPair*>(a + i + 2 * t) = acc[t];
}

}  // namespace

void TrackModel::computeAcceleration(const TrackBlock& x, const TrackBlock& v, const TrackBlock& f,
                                     TrackBlock& a) const {
  // One pass per row over tiles of wavenumbers held in registers: each support entry costs a
  // load and a multiply-subtract per element instead of a load-modify-store of the whole row.
  // The operations and their order per element are those of the row-wise form (M^-1 f - K_beam
  // x, then the K entries, then the C entries), so the result is the same bit for bit.
  constexpr int kTilePairs = 4;
  const int modes = modes_;
  const double* const beam = inverse_mass_beam_stiffness_.data();
  for (int r = 0; r < kPerMode; ++r) {
    const RowEntry* const k_begin = stiffness_entries_.data() + stiffness_rows_[r];
    const RowEntry* const k_end = stiffness_entries_.data() + stiffness_rows_[r + 1];
    const RowEntry* const c_begin = damping_entries_.data() + damping_rows_[r];
    const RowEntry* const c_end = damping_entries_.data() + damping_rows_[r + 1];
    const double mass = inverse_mass_(r);
    const int row_end = (r + 1) * modes;
    int i = r * modes;
    for (; i + 2 * kTilePairs <= row_end; i += 2 * kTilePairs) {
      accelerationTile<kTilePairs>(i, mass, beam, k_begin, k_end, c_begin, c_end, x.data(),
                                   v.data(), f.data(), a.data());
    }
    for (; i + 2 <= row_end; i += 2) {
      accelerationTile<1>(i, mass, beam, k_begin, k_end, c_begin, c_end, x.data(), v.data(),
                          f.data(), a.data());
    }
    if (i < row_end) {  // an odd K: the last wavenumber alone
      double acc = mass * f.data()[i] - beam[i] * x.data()[i];
      for (const RowEntry* e = k_begin; e != k_end; ++e) acc -= e->value * x.data()[e->offset + i];
      for (const RowEntry* e = c_begin; e != c_end; ++e) acc -= e->value * v.data()[e->offset + i];
      a.data()[i] = acc;
    }
  }
}

RailSectionMotion TrackModel::railMotion(const TrackState& state, RailSide rail, double x_m) const {
  RailSectionMotion motion;
  const double local = x_m - state.window_origin_m;
  if (local <= 0.0 || local >= window_length_m_) return motion;
  const double theta = M_PI * local / window_length_m_;
  const double two_cos = 2.0 * std::cos(theta);
  const int row = railRow(static_cast<int>(rail));
  double s_prev = 0.0;
  double s = std::sin(theta);
  for (int k = 0; k < modes_; ++k) {
    motion.lateral_m += s * state.x(row + 0, k);
    motion.vertical_m += s * state.x(row + 1, k);
    motion.roll_rad += s * state.x(row + 2, k);
    motion.lateral_mps += s * state.v(row + 0, k);
    motion.vertical_mps += s * state.v(row + 1, k);
    motion.roll_radps += s * state.v(row + 2, k);
    const double s_next = two_cos * s - s_prev;
    s_prev = s;
    s = s_next;
  }
  return motion;
}

Eigen::Vector3d TrackModel::sleeperDisplacement(const TrackState& state, int j) const {
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
  const double theta = M_PI * j / (sleepers_ + 1);
  for (int k = 1; k <= modes_; ++k) {
    displacement += std::sin(k * theta) * state.x.block<3, 1>(kSleeperLateral, k - 1);
  }
  return displacement;
}

void TrackModel::solveStatic(const TrackBlock& f, TrackState& state) const {
  for (int k = 1; k <= modes_; ++k) {
    const Eigen::LLT<TrackMatrix9> factor(blockStiffness(k));
    if (factor.info() != Eigen::Success) {
      throw ModelError("track: stiffness block of mode " + std::to_string(k) +
                       " is not positive definite");
    }
    state.x.col(k - 1) = factor.solve(f.col(k - 1));
  }
  state.v.setZero();
  state.a.setZero();
  state.a_prev.setZero();
}

int TrackModel::followVehicle(TrackState& state, double vehicle_centre_x_m) const {
  const double bay = parameters_.sleeper.spacing_m;
  int shifts = 0;
  while (vehicle_centre_x_m - (state.window_origin_m + 0.5 * window_length_m_) >= 0.5 * bay) {
    shiftOneBay(state);
    ++shifts;
  }
  return shifts;
}

void TrackModel::shiftOneBay(TrackState& state) const {
  for (TrackBlock* field : {&state.x, &state.v, &state.a, &state.a_prev}) {
    state.scratch.topRows<6>().noalias() = field->topRows<6>() * rail_shift_transposed_;
    state.scratch.bottomRows<3>().noalias() = field->bottomRows<3>() * sleeper_shift_transposed_;
    field->swap(state.scratch);
  }
  state.window_origin_m += parameters_.sleeper.spacing_m;
  ++state.window_shifts;
}

}  // namespace vtd

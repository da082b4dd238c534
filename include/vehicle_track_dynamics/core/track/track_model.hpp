// The two-layer flexible track of paper Sec. 2.2: two rails as simply supported Euler beams
// (lateral bending, vertical bending, torsion) by modal superposition, on discrete fasteners at
// evenly spaced rigid sleepers (lateral, vertical, roll) on a subgrade.
//
// Representation. With sleepers at x_j = j L_s (j = 1..N_s) and beam length L = (N_s + 1) L_s,
// the mode shapes sin(k pi x / L) sampled at the sleepers form a discrete sine transform (DST-I),
// which is orthogonal. Writing the sleeper displacements in the same DST basis therefore splits
// the paper's M_t, C_t, K_t (Eq. 14-16) exactly into K independent 9-DOF blocks, one per
// wavenumber k: (left rail y, z, phi; right rail y, z, phi; sleeper y, z, phi). A step costs
// O(K) instead of O(K N_s). docs/MODEL.md gives the derivation.
//
// Long runs. The window of N_s sleepers moves with the vehicle: when the vehicle centre passes
// half a bay beyond the window centre, the window advances one sleeper bay and the rail field is
// L2-projected onto the modes of the new window (sleepers are shifted by index). Memory and cost
// per step do not grow with distance.
//
// Axes: REP-103 (x forward, y left, z up); rail torsion phi is a rotation about +x.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "vehicle_track_dynamics/core/common/second_order_state.hpp"
#include "vehicle_track_dynamics/core/track/track_parameters.hpp"

namespace vtd {

namespace track_dof {
constexpr int kPerMode = 9;
enum Local : int {
  kLeftLateral = 0,
  kLeftVertical = 1,
  kLeftTorsion = 2,
  kRightLateral = 3,
  kRightVertical = 4,
  kRightTorsion = 5,
  kSleeperLateral = 6,
  kSleeperVertical = 7,
  kSleeperRoll = 8,
};
/// Row of the first DOF (lateral) of rail 0 (left) or 1 (right).
constexpr int railRow(int rail) { return 3 * rail; }
std::string name(int row, int mode);
}  // namespace track_dof

enum class RailSide : int { kLeft = 0, kRight = 1 };

/// Block coordinates: row = track_dof::Local, column = wavenumber k - 1. Row-major, so that
/// each DOF type is a contiguous vector over the wavenumbers (the hot loop works row by row).
using TrackBlock = Eigen::Matrix<double, track_dof::kPerMode, Eigen::Dynamic, Eigen::RowMajor>;
/// Mode shapes sin(k pi x / L), k = 1..K, one row per track section (e.g. per wheelset).
using ModeShapes = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ModeShapeRow = Eigen::Ref<const Eigen::RowVectorXd>;
using TrackMatrix9 = Eigen::Matrix<double, track_dof::kPerMode, track_dof::kPerMode>;

/// Track state: block coordinates plus the position of the moving window.
struct TrackState : SecondOrderState<TrackBlock> {
  double window_origin_m = 0.0;  ///< track coordinate of the window start (x_local = 0)
  long window_shifts = 0;        ///< number of one-bay shifts so far
  TrackBlock scratch;            ///< preallocated workspace for window shifts
};

/// A load on one rail: forces on the rail (N) in track axes and the torsion moment about the
/// rail's twist centre (N m), applied at track coordinate x_m.
struct RailLoad {
  RailSide rail = RailSide::kLeft;
  double x_m = 0.0;
  double lateral_n = 0.0;
  double vertical_n = 0.0;
  double torsion_nm = 0.0;
};

/// Displacements (m, rad) and velocities (m/s, rad/s) of a rail's twist centre at one section.
struct RailSectionMotion {
  double lateral_m = 0.0;
  double vertical_m = 0.0;
  double roll_rad = 0.0;
  double lateral_mps = 0.0;
  double vertical_mps = 0.0;
  double roll_radps = 0.0;
};

class TrackModel {
 public:
  explicit TrackModel(const TrackParameters& parameters);

  const TrackParameters& parameters() const { return parameters_; }
  int modes() const { return modes_; }
  int sleepers() const { return sleepers_; }
  double windowLength() const { return window_length_m_; }
  double sleeperSpacing() const { return parameters_.sleeper.spacing_m; }
  /// Generalized force of wavenumber k per unit rail load and unit mode shape sin(k pi x / L):
  /// a load F at a section with shapes s_k adds modalLoadScale() F s_k to block k.
  double modalLoadScale() const { return load_scale_; }

  /// Block mass (diagonal, per wavenumber), stiffness and damping of wavenumber k (1-based).
  const Eigen::Matrix<double, track_dof::kPerMode, 1>& blockMass() const { return block_mass_; }
  TrackMatrix9 blockStiffness(int k) const;
  const TrackMatrix9& blockDamping() const { return damping_; }

  /// State at rest with the window centred on track coordinate `centre_x_m`.
  TrackState restState(double centre_x_m) const;

  /// Generalized force of a set of rail loads for the window of `state`. `f` must have K columns.
  template <class Loads>
  void assembleForce(const TrackState& state, const Loads& loads, TrackBlock& f) const {
    f.setZero();
    for (const RailLoad& load : loads) addLoad(state, load, f);
  }
  void addLoad(const TrackState& state, const RailLoad& load, TrackBlock& f) const;

  /// Mode shapes at `count` track coordinates for the window of `state`, into the rows of
  /// `shapes` (pre-sized count x K; a row is zero outside the window). The hot path evaluates
  /// them once per wheelset and step and shares them between rail look-up and load assembly.
  void modeShapes(const TrackState& state, const double* x_m, int count, ModeShapes& shapes) const;

  /// Adds a load whose mode shapes at load.x_m are `shape` (from modeShapes()).
  void addLoad(const RailLoad& load, const ModeShapeRow& shape, TrackBlock& f) const;

  /// a = M^-1 (f - K x - C v) for every block.
  void computeAcceleration(const TrackBlock& x, const TrackBlock& v, const TrackBlock& f,
                           TrackBlock& a) const;

  /// Rail motion at track coordinate x_m (zero outside the window).
  RailSectionMotion railMotion(const TrackState& state, RailSide rail, double x_m) const;

  /// Rail motion at the section whose mode shapes are `shape` (from modeShapes()).
  RailSectionMotion railMotion(const TrackState& state, RailSide rail,
                               const ModeShapeRow& shape) const;

  /// Physical displacement of sleeper j (1..N_s) of the window: {lateral m, vertical m, roll rad}.
  Eigen::Vector3d sleeperDisplacement(const TrackState& state, int j) const;

  /// Static deflection under the generalized force f: x = K^-1 f per block; v = a = 0.
  void solveStatic(const TrackBlock& f, TrackState& state) const;

  /// Advances the window while `vehicle_centre_x_m` is at least half a bay ahead of its centre.
  /// Returns the number of shifts made (usually 0, at most a few).
  int followVehicle(TrackState& state, double vehicle_centre_x_m) const;

  /// Point compliance of a rail's twist centre at window coordinate x_local_m (0..L): the
  /// acceleration of the modal rail alone per unit force, sum_k phi_k(x)^2 / m_k, laterally and
  /// vertically (1/kg) and in torsion per unit moment (1/(kg m^2)). The time-step limit of the
  /// creep forces, which act as a dashpot on this small mass, is built on it.
  Eigen::Vector3d railPointCompliance(double x_local_m) const;

  /// Highest natural frequency over all blocks, rad/s.
  double highestNaturalFrequencyRadPerS() const { return highest_frequency_rad_per_s_; }

  /// Natural frequencies of block k (1-based), Hz, ascending.
  Eigen::Matrix<double, track_dof::kPerMode, 1> blockFrequenciesHz(int k) const;

  // The hot path's fused forms of addLoad() and railMotion(), for the simulation and the contact.
  /// f = the generalized force of 2 w + side loads (left, right per wheelset, at the sections of
  /// the rows of `shapes`): one pass over the rail rows instead of setZero() and 2 n addLoad().
  void assembleWheelsetLoads(const RailLoad* loads, int wheelsets, const ModeShapes& shapes,
                             TrackBlock& f) const;
  /// railMotion() of both rails at the section of `shape`, in one pass over the rail rows.
  void railMotionPair(const TrackState& state, const ModeShapeRow& shape, RailSectionMotion& left,
                      RailSectionMotion& right) const;

 private:
  void shiftOneBay(TrackState& state) const;
  // An entry of M^-1 K_b or M^-1 C_b for the hot loop: its value and the distance from its row to
  // its column in the row-major block, (col - row) K.
  struct RowEntry {
    long offset;
    double value;
  };

  TrackParameters parameters_;
  int modes_;
  int sleepers_;
  double window_length_m_;
  double load_scale_;  // 2 / (N_s + 1): from sum_j sin^2 = (N_s + 1)/2
  Eigen::Matrix<double, track_dof::kPerMode, 1> block_mass_;
  Eigen::Matrix<double, track_dof::kPerMode, 1> inverse_mass_;
  TrackMatrix9 support_stiffness_;  // fastener and subgrade, identical for every block
  TrackMatrix9 damping_;
  TrackBlock beam_stiffness_;  // EI kappa^4 L_s, GJ kappa^2 L_s on the rail rows
  // Precomputed combinations for the hot loop: the non-zero entries of M^-1 K_b and M^-1 C_b,
  // applied row by row as vector updates over the wavenumbers.
  struct SparseEntry {
    int row;
    int col;
    double value;
  };
  std::vector<SparseEntry> inverse_mass_support_stiffness_;
  std::vector<SparseEntry> inverse_mass_damping_;
  std::vector<RowEntry> stiffness_entries_;  // by row; row r is [rows_[r], rows_[r + 1])
  std::vector<RowEntry> damping_entries_;
  std::array<int, track_dof::kPerMode + 1> stiffness_rows_{};
  std::array<int, track_dof::kPerMode + 1> damping_rows_{};
  TrackBlock inverse_mass_beam_stiffness_;
  // Window shift operators (transposed, applied to row vectors of modal amplitudes).
  Eigen::MatrixXd rail_shift_transposed_;
  Eigen::MatrixXd sleeper_shift_transposed_;
  double highest_frequency_rad_per_s_ = 0.0;
};

}  // namespace vtd

#pragma once
// Path-based rollover hazard (paper §3.4.5–3.4.6, eq. 19–37; docs/traversability.md). At each pose
// of a candidate path the four wheel patches are projected on the terrain map; every cell
// under them with data is a point (x, y, z̄) in the vehicle heading frame (x forward,
// y left), and z = a·x + b·y + c is fitted by weighted least squares (LAPACK dgels on the
// √w-scaled system, w = the cell's S_w). Roll = atan(b), pitch = atan(a); σ_φ is the
// standard error of the roll from the fit's covariance, and P(roll) = P(|N(φ, σ_φ²)| >
// φ_max). The paper's eq. 22–29 (homogeneous, trivial solution), eq. 32–35 (angle of a
// vector through the origin) and eq. 36 (σ in metres²) are replaced; docs/traversability.md.
//
// All LAPACK work storage is sized in the constructor; evaluate() allocates nothing.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/terrain/terrain_map.hpp"

namespace terrastat {

struct VehicleFootprint {
  double track_width_m = 1.6;   // between left and right wheel centres
  double wheelbase_m = 2.6;     // between front and rear axles
  double patch_length_m = 0.4;  // wheel contact patch, along the heading
  double patch_width_m = 0.3;   // across it
};

struct RolloverConfig {
  VehicleFootprint vehicle;
  double roll_max_rad = 0.349;  // 20 degrees: the vehicle's static stability limit, derated
  std::uint32_t min_returns_per_cell = 1;
  std::uint32_t min_cells_per_patch = 2;  // fewer known cells under a wheel: unknown
};

const char* check_config(const RolloverConfig& c) noexcept;

// A vehicle pose on a candidate path: centre of the wheel rectangle, heading from east CCW.
struct PathPose {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

// Poses every step_m along an arc of constant curvature (1/m; 0 = straight) from a start
// pose. Writes out.size() poses.
void arc_path(const PathPose& start, double curvature, double step_m,
              std::span<PathPose> out) noexcept;

enum class RollStatus : std::uint8_t {
  kOk = 0,
  kUnknown,        // a wheel patch has too few cells with data
  kOffMap,         // a wheel patch reaches outside the terrain window
  kTooFewCells,    // fewer than 4 points: no residual variance
  kRankDeficient,  // the points do not span a plane
};

struct RollResult {
  RollStatus status = RollStatus::kUnknown;
  double roll_rad = 0.0;         // atan(b): positive when the left side is higher
  double pitch_rad = 0.0;        // atan(a): positive nose up (Pose::pitch is nose down)
  double sigma_roll_rad = 0.0;   // standard error of the roll
  double residual_var_m2 = 0.0;  // s² = weighted ‖ε‖² / (Q − 3)
  double p_roll = 1.0;           // P(roll hazard) = 1 − P(no roll)
  double p_no_roll = 0.0;
  std::uint32_t cells = 0;  // points in the fit (Q)
  [[nodiscard]] bool ok() const noexcept { return status == RollStatus::kOk; }
};

struct PathRollResult {
  bool known = false;  // false if any pose is not kOk: the path is unknown, not safe
  std::size_t poses = 0;
  std::size_t poses_unknown = 0;
  std::size_t worst = 0;  // index of the largest P(roll) among known poses
  double max_p_roll = 0.0;
};

class RolloverAnalysis {
 public:
  // resolution_m: the terrain map's. Throws std::invalid_argument (initialisation only).
  RolloverAnalysis(const RolloverConfig& config, double resolution_m);

  RollResult evaluate(const TerrainMap& map, const PathPose& pose) noexcept;
  // One result per pose into `out` (out.size() >= poses.size(); extra poses are skipped).
  PathRollResult evaluate_path(const TerrainMap& map, std::span<const PathPose> poses,
                               std::span<RollResult> out) noexcept;

  [[nodiscard]] std::size_t max_points() const noexcept { return max_rows_; }
  [[nodiscard]] std::uint64_t lapack_failures() const noexcept { return lapack_failures_; }

 private:
  // Appends the cells of one wheel patch; returns how many had data, or -1 if off the map.
  int gather_patch(const TerrainMap& map, const PathPose& pose, double dx, double dy) noexcept;
  RollResult solve() noexcept;

  RolloverConfig config_;
  double resolution_;
  std::size_t max_rows_;
  std::size_t rows_ = 0;
  double z_ref_ = 0.0;        // first point's elevation: keeps the intercept column well scaled
  std::vector<double> a_;     // column-major max_rows × 3
  std::vector<double> b_;     // max_rows
  std::vector<double> work_;  // dgels workspace, queried once
  std::uint64_t lapack_failures_ = 0;
};

}  // namespace terrastat

#include "core/trav/rollover/rollover.hpp"

#include <lapacke.h>

#include <cmath>
#include <stdexcept>

#include "core/trav/step/obstacle_probability.hpp"

namespace terrastat {

const char* check_config(const RolloverConfig& c) noexcept {
  const VehicleFootprint& v = c.vehicle;
  const double dims[] = {v.track_width_m, v.wheelbase_m, v.patch_length_m, v.patch_width_m};
  for (double d : dims) {
    if (!(d > 0.0) || !(d < 100.0)) {
      return "rollover: vehicle dimensions must be positive and below 100 m";
    }
  }
  if (!(c.roll_max_rad > 0.0 && c.roll_max_rad < 1.5707963267948966)) {
    return "rollover: roll_max_rad must be in (0, pi/2)";
  }
  if (c.min_cells_per_patch == 0) {
    return "rollover: min_cells_per_patch must be at least 1";
  }
  return nullptr;
}

void arc_path(const PathPose& start, double curvature, double step_m,
              std::span<PathPose> out) noexcept {
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double s = step_m * static_cast<double>(k);
    const double yaw = start.yaw + curvature * s;
    if (std::fabs(curvature * s) < 1e-9) {
      out[k] = PathPose{start.x + s * std::cos(start.yaw), start.y + s * std::sin(start.yaw), yaw};
    } else {
      out[k] = PathPose{start.x + (std::sin(yaw) - std::sin(start.yaw)) / curvature,
                        start.y - (std::cos(yaw) - std::cos(start.yaw)) / curvature, yaw};
    }
  }
}

namespace {

RolloverConfig checked(const RolloverConfig& c, double res) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  if (!(res > 0.0) || !std::isfinite(res)) {
    throw std::invalid_argument("rollover: resolution must be positive");
  }
  return c;
}

// Cells a rotated patch can touch: its bounding square over the diagonal, plus a margin.
std::size_t cells_per_patch_bound(const VehicleFootprint& v, double res) {
  // sqrt of squares, not libm hypot (whose rounding may differ by architecture): this sizes
  // buffers, which must not depend on where the binary runs.
  const double diag =
      std::sqrt(v.patch_length_m * v.patch_length_m + v.patch_width_m * v.patch_width_m);
  const auto side = static_cast<std::size_t>(std::ceil(diag / res)) + 2;
  return side * side;
}

}  // namespace

RolloverAnalysis::RolloverAnalysis(const RolloverConfig& config, double resolution_m)
    : config_(checked(config, resolution_m)),
      resolution_(resolution_m),
      max_rows_(4 * cells_per_patch_bound(config.vehicle, resolution_m)),
      a_(max_rows_ * 3),
      b_(max_rows_) {
  double query = 0.0;
  const auto m = static_cast<lapack_int>(max_rows_);
  const lapack_int info =
      LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', m, 3, 1, a_.data(), m, b_.data(), m, &query, -1);
  if (info != 0 || !(query >= 1.0)) {
    throw std::runtime_error("rollover: dgels workspace query failed");
  }
  work_.resize(static_cast<std::size_t>(query));
}

int RolloverAnalysis::gather_patch(const TerrainMap& map, const PathPose& pose, double dx,
                                   double dy) noexcept {
  const double c = std::cos(pose.yaw);
  const double s = std::sin(pose.yaw);
  const double px = pose.x + c * dx - s * dy;  // patch centre, map frame
  const double py = pose.y + s * dx + c * dy;
  const double hl = 0.5 * config_.vehicle.patch_length_m;
  const double hw = 0.5 * config_.vehicle.patch_width_m;
  const double ex = std::fabs(c) * hl + std::fabs(s) * hw;
  const double ey = std::fabs(s) * hl + std::fabs(c) * hw;
  const auto x0 = static_cast<std::int32_t>(std::floor((px - ex) / resolution_));
  const auto x1 = static_cast<std::int32_t>(std::floor((px + ex) / resolution_));
  const auto y0 = static_cast<std::int32_t>(std::floor((py - ey) / resolution_));
  const auto y1 = static_cast<std::int32_t>(std::floor((py + ey) / resolution_));
  if (!map.window().contains(CellIndex{x0, y0}) || !map.window().contains(CellIndex{x1, y1})) {
    return -1;
  }
  int known = 0;
  for (std::int32_t gy = y0; gy <= y1; ++gy) {
    for (std::int32_t gx = x0; gx <= x1; ++gx) {
      const double cx = resolution_ * (gx + 0.5) - px;  // eq. 19–20: the cell centre
      const double cy = resolution_ * (gy + 0.5) - py;
      if (std::fabs(c * cx + s * cy) > hl || std::fabs(-s * cx + c * cy) > hw) {
        continue;  // under the bounding box but not under the patch
      }
      const CellStats* cell = map.find(CellIndex{gx, gy});
      if (cell == nullptr || cell->n < config_.min_returns_per_cell || cell->n == 0 ||
          !(cell->sw > 0.0) || rows_ >= max_rows_) {
        continue;
      }
      // Vehicle heading frame: relative to the pose, rotated by −yaw.
      const double vx = cx + px - pose.x;
      const double vy = cy + py - pose.y;
      const double sw = std::sqrt(cell->sw);
      a_[rows_] = sw * (c * vx + s * vy);
      a_[max_rows_ + rows_] = sw * (-s * vx + c * vy);
      a_[2 * max_rows_ + rows_] = sw;
      if (rows_ == 0) {
        z_ref_ = cell->mean();
      }
      b_[rows_] = sw * (cell->mean() - z_ref_);
      ++rows_;
      ++known;
    }
  }
  return known;
}

RollResult RolloverAnalysis::solve() noexcept {
  RollResult r;
  r.cells = static_cast<std::uint32_t>(rows_);
  if (rows_ < 4) {
    r.status = RollStatus::kTooFewCells;
    return r;
  }
  const auto m = static_cast<lapack_int>(rows_);
  const auto ld = static_cast<lapack_int>(max_rows_);
  const lapack_int info =
      LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', m, 3, 1, a_.data(), ld, b_.data(), ld, work_.data(),
                         static_cast<lapack_int>(work_.size()));
  // R of the QR factorisation is in the upper triangle of a_.
  const auto rr = [&](std::size_t i, std::size_t j) { return a_[j * max_rows_ + i]; };
  const double d0 = std::fabs(rr(0, 0));
  const double d1 = std::fabs(rr(1, 1));
  const double d2 = std::fabs(rr(2, 2));
  const double dmax = std::fmax(d0, std::fmax(d1, d2));
  if (info < 0) {
    ++lapack_failures_;
  }
  if (info != 0 || !(std::fmin(d0, std::fmin(d1, d2)) > 1e-10 * dmax)) {
    r.status = RollStatus::kRankDeficient;
    return r;
  }
  double rss = 0.0;
  for (std::size_t i = 3; i < rows_; ++i) {
    rss += b_[i] * b_[i];
  }
  const double s2 = rss / static_cast<double>(rows_ - 3);
  // Row 1 of R⁻¹ gives [(AᵀWA)⁻¹]_bb = [R⁻¹R⁻ᵀ]_bb.
  const double i22 = 1.0 / rr(2, 2);
  const double i11 = 1.0 / rr(1, 1);
  const double i12 = -rr(1, 2) * i22 * i11;
  const double var_b = s2 * (i11 * i11 + i12 * i12);
  const double a = b_[0];
  const double b = b_[1];
  r.roll_rad = std::atan(b);
  r.pitch_rad = std::atan(a);
  r.sigma_roll_rad = std::sqrt(var_b) / (1.0 + b * b);
  r.residual_var_m2 = s2;
  const StepProbability p =
      step_probability(r.roll_rad, r.sigma_roll_rad * r.sigma_roll_rad, config_.roll_max_rad);
  r.p_roll = p.p_obstacle;
  r.p_no_roll = p.p_flat;
  r.status = std::isfinite(r.roll_rad) && std::isfinite(r.sigma_roll_rad)
                 ? RollStatus::kOk
                 : RollStatus::kRankDeficient;
  return r;
}

RollResult RolloverAnalysis::evaluate(const TerrainMap& map, const PathPose& pose) noexcept {
  RollResult r;
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw)) {
    r.status = RollStatus::kOffMap;
    return r;
  }
  rows_ = 0;
  const double hx = 0.5 * config_.vehicle.wheelbase_m;
  const double hy = 0.5 * config_.vehicle.track_width_m;
  const double corners[4][2] = {{hx, hy}, {hx, -hy}, {-hx, hy}, {-hx, -hy}};
  for (const auto& k : corners) {
    const int known = gather_patch(map, pose, k[0], k[1]);
    if (known < 0) {
      r.status = RollStatus::kOffMap;
      return r;
    }
    if (static_cast<std::uint32_t>(known) < config_.min_cells_per_patch) {
      r.status = RollStatus::kUnknown;
      r.cells = static_cast<std::uint32_t>(rows_);
      return r;
    }
  }
  return solve();
}

PathRollResult RolloverAnalysis::evaluate_path(const TerrainMap& map,
                                               std::span<const PathPose> poses,
                                               std::span<RollResult> out) noexcept {
  PathRollResult p;
  const std::size_t n = poses.size() < out.size() ? poses.size() : out.size();
  p.poses = n;
  bool any = false;
  for (std::size_t k = 0; k < n; ++k) {
    out[k] = evaluate(map, poses[k]);
    if (!out[k].ok()) {
      ++p.poses_unknown;
    } else if (!any || out[k].p_roll > p.max_p_roll) {
      p.max_p_roll = out[k].p_roll;
      p.worst = k;
      any = true;
    }
  }
  p.known = n > 0 && p.poses_unknown == 0 && n == poses.size();
  return p;
}

}  // namespace terrastat

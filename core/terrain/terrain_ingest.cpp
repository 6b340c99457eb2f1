// The ingest hot path of TerrainMap: sensor frame -> map frame -> weight -> cell moments.
// Per return: a 3x3 transform, one division for the weight, no floor() (local coordinates
// are tested non-negative before truncation), no modulo (the ring slot is a conditional
// subtraction), no allocation.
#include <algorithm>
#include <cmath>

#include "core/terrain/rotation.hpp"
#include "core/terrain/terrain_map.hpp"

namespace terrastat {

namespace {
// Returns are processed in chunks: the first pass transforms, gates and locates each return
// and prefetches its cell; the second accumulates. The map (2.9 MB by default) lives in L3,
// so the first pass puts a chunk's worth of cache misses in flight at once instead of the
// handful that out-of-order execution overlaps in a single fused loop.
constexpr std::size_t kChunk = 64;

struct Located {
  std::size_t slot[kChunk];
  std::size_t block[kChunk];
  double z[kChunk];
  double w[kChunk];
  std::size_t n = 0;
};
}  // namespace

IngestCounts TerrainMap::ingest_with(std::span<const LidarPoint> points, const RigidTransform& tf,
                                     const WeightTerms& wt, double vehicle_z) noexcept {
  IngestCounts c;
  const double inv_res = 1.0 / config_.resolution_m;
  const CellIndex o = window_.origin();
  const double x0 = static_cast<double>(o.x) * config_.resolution_m;
  const double y0 = static_cast<double>(o.y) * config_.resolution_m;
  const double nxd = window_.nx();
  const double nyd = window_.ny();
  const double r2_min = config_.min_range_m * config_.min_range_m;
  const double r2_max = config_.max_range_m * config_.max_range_m;
  const double z_lo = vehicle_z + config_.min_height_m;
  const double z_hi = vehicle_z + config_.max_height_m;
  Located loc;
  for (std::size_t begin = 0; begin < points.size(); begin += kChunk) {
    const std::size_t end = std::min(points.size(), begin + kChunk);
    loc.n = 0;
    for (std::size_t i = begin; i < end; ++i) {
      const LidarPoint& p = points[i];
      const double px = p.x, py = p.y, pz = p.z;
      const double r2 = px * px + py * py + pz * pz;
      if (!(r2 >= r2_min && r2 <= r2_max)) {
        // NaN compares false both ways: tell a broken return from a gated one.
        ++(std::isfinite(r2) ? c.out_of_range : c.invalid);
        continue;
      }
      const double mx = tf.r[0] * px + tf.r[1] * py + tf.r[2] * pz + tf.t[0];
      const double my = tf.r[3] * px + tf.r[4] * py + tf.r[5] * pz + tf.t[1];
      const double mz = tf.r[6] * px + tf.r[7] * py + tf.r[8] * pz + tf.t[2];
      if (!(mz >= z_lo && mz <= z_hi)) {
        ++c.out_of_band;
        continue;
      }
      const double lx = (mx - x0) * inv_res;
      const double ly = (my - y0) * inv_res;
      if (!(lx >= 0.0 && lx < nxd && ly >= 0.0 && ly < nyd)) {
        ++c.outside_map;
        continue;
      }
      const CellIndex sxy =
          window_.slot_xy(static_cast<std::int32_t>(lx), static_cast<std::int32_t>(ly));
      const std::size_t slot = window_.slot_of_xy(sxy);
      __builtin_prefetch(&cells_[slot], 1);
      loc.slot[loc.n] = slot;
      loc.block[loc.n] = block_slot(sxy);
      loc.z[loc.n] = mz;
      loc.w[loc.n] = point_weight(wt, r2);
      ++loc.n;
    }
    for (std::size_t k = 0; k < loc.n; ++k) {
      cells_[loc.slot[k]].add(loc.z[k], loc.w[k]);
      changed_[loc.block[k]] = 1;
    }
    c.accepted += loc.n;
  }
  totals_ += c;
  return c;
}

namespace {

// Map <- vehicle <- lidar in one rotation and translation.
RigidTransform compose(const Pose& pose, const Extrinsic& e) noexcept {
  const Mat3 rv = rotation_zyx(pose.roll, pose.pitch, pose.yaw);
  const Mat3 rl = rotation_zyx(e.roll, e.pitch, e.yaw);
  RigidTransform c{mat_mul(rv, rl), {}};
  const double et[3] = {e.x, e.y, e.z};
  const double pt[3] = {pose.x, pose.y, pose.z};
  for (std::size_t i = 0; i < 3; ++i) {
    c.t[i] = rv[3 * i] * et[0] + rv[3 * i + 1] * et[1] + rv[3 * i + 2] * et[2] + pt[i];
  }
  return c;
}

bool finite_pose(const Pose& p) noexcept {
  const double v[] = {p.x, p.y, p.z, p.roll, p.pitch, p.yaw, p.sigma.roll, p.sigma.pitch};
  for (const double d : v) {
    if (!std::isfinite(d)) {
      return false;
    }
  }
  return p.sigma.roll >= 0.0 && p.sigma.pitch >= 0.0;
}

}  // namespace

IngestCounts TerrainMap::ingest(std::span<const LidarPoint> points, const Pose& pose,
                                const Extrinsic& extrinsic) noexcept {
  if (!finite_pose(pose)) {
    IngestCounts c;
    c.invalid = points.size();
    totals_ += c;
    return c;
  }
  return ingest_with(points, compose(pose, extrinsic),
                     weight_terms(config_.weight, pose.sigma.pitch, pose.sigma.roll), pose.z);
}

IngestCounts TerrainMap::ingest(std::span<const LidarPoint> points, std::span<const Pose> poses,
                                const Extrinsic& extrinsic) noexcept {
  IngestCounts c;
  const std::size_t n = points.size() < poses.size() ? points.size() : poses.size();
  for (std::size_t i = 0; i < n; ++i) {
    c += ingest(points.subspan(i, 1), poses[i], extrinsic);
  }
  if (points.size() > n) {
    IngestCounts extra;
    extra.invalid = points.size() - n;
    totals_ += extra;
    c += extra;
  }
  return c;
}

bool TerrainMap::add_sample(double x, double y, double z, double w) noexcept {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || !std::isfinite(w) ||
      !(w > 0.0)) {
    ++totals_.invalid;
    return false;
  }
  const CellIndex g = cell_of(x, y);
  if (!window_.contains(g)) {
    ++totals_.outside_map;
    return false;
  }
  const std::size_t slot = window_.slot(g);
  cells_[slot].add(z, w);
  mark_changed(slot);
  ++totals_.accepted;
  return true;
}

}  // namespace terrastat

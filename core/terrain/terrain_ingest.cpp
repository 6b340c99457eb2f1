// The ingest hot path of TerrainMap: sensor frame -> map frame -> weight -> cell moments.
// Per return: a 3x3 transform, one division for the weight, no floor() (local coordinates
// are tested non-negative before truncation), no modulo (the ring slot is a conditional
// subtraction), no allocation.
#include <algorithm>
#include <cmath>

#include <cstring>

#include "core/terrain/locate_simd.hpp"
#include "core/terrain/rotation.hpp"
#include "core/terrain/terrain_map.hpp"

// This file passes locate_simd.hpp's 32-byte vectors between its own inline functions, which
// GCC flags when AVX is off (baseline x86-64) because such a call's ABI differs with AVX. No
// such call crosses a translation unit, so the warning is off for this file only (the
// header scopes its own suppression with push/pop and no longer leaks it to includers).
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace terrastat {

namespace {
// Returns are processed in chunks: the first pass locates eight returns at a time (SIMD,
// locate_simd.hpp) and prefetches their cells; the second accumulates, in double. The map
// (2.9 MB by default) lives in L3, so a chunk's worth of misses is in flight at once.
constexpr std::size_t kChunk = 64;

using detail::kLanes;
using detail::vf;
using detail::vi;

// Accepted returns of a chunk, compacted (no branch per return: every lane is written and
// the count advances only for accepted ones). kLanes of slack: a group's eight lanes are
// stored at once from the current count, whatever it is.
struct Located {
  std::int32_t index[kChunk + kLanes];  // position in the chunk, for the accepted-return hook
  std::int32_t slot[kChunk + kLanes];
  std::int32_t block[kChunk + kLanes];
  std::int32_t edges[kChunk + kLanes];  // the far cell edges it lies near (note_edges)
  float dz[kChunk + kLanes];
  float w[kChunk + kLanes];
};

detail::LocateParams locate_params(const RigidTransform& tf, const TerrainMapConfig& c,
                                   const RingWindow& w, const RingWindow& blocks,
                                   std::int32_t shift, double vehicle_z, const WeightTerms& wt) {
  detail::LocateParams k{};
  for (std::size_t i = 0; i < 9; ++i) {
    k.r[i] = static_cast<float>(tf.r[i]);
  }
  k.x0 = static_cast<float>(tf.t[0] - static_cast<double>(w.origin().x) * c.resolution_m);
  k.y0 = static_cast<float>(tf.t[1] - static_cast<double>(w.origin().y) * c.resolution_m);
  k.inv_res = static_cast<float>(1.0 / c.resolution_m);
  k.nx = static_cast<float>(w.nx());
  k.ny = static_cast<float>(w.ny());
  k.r2_min = static_cast<float>(c.min_range_m * c.min_range_m);
  k.r2_max = static_cast<float>(c.max_range_m * c.max_range_m);
  k.dz_lo = static_cast<float>(vehicle_z + c.min_height_m - tf.t[2]);
  k.dz_hi = static_cast<float>(vehicle_z + c.max_height_m - tf.t[2]);
  k.nxi = w.nx();
  k.nyi = w.ny();
  const CellIndex so = w.slot_xy(0, 0);
  k.slot_x0 = so.x;
  k.slot_y0 = so.y;
  k.block_shift = shift;
  k.blocks_x = blocks.nx();
  k.weight_mode = wt.mode == WeightMode::kInverseVariance ? 0
                  : wt.mode == WeightMode::kPaperEq5      ? 1
                                                          : 2;
  k.angular_var = static_cast<float>(wt.angular_var);
  k.floor_var = static_cast<float>(wt.floor_var);
  k.zone_lo = static_cast<float>(c.edge_zone_m / c.resolution_m);
  k.zone_hi = 1.0F - k.zone_lo;
  return k;
}

// Total of per-lane counters (each lane counted its true masks by subtracting -1).
std::uint64_t lanes(const vi& c) {
  std::int64_t sum = 0;
  for (int i = 0; i < kLanes; ++i) {
    sum += c[i];
  }
  return static_cast<std::uint64_t>(sum);
}

// The hook path recomputes map-frame x, y in double from the original return: only the
// baselines that need per-return data pay for it.
void give_accepted(ReturnSink& sink, const LidarPoint* chunk, const Located& loc, std::size_t n,
                   const RigidTransform& tf) noexcept {
  for (std::size_t j = 0; j < n; ++j) {
    const LidarPoint& p = chunk[loc.index[j]];
    const double px = p.x, py = p.y, pz = p.z;
    sink.absorb(tf.r[0] * px + tf.r[1] * py + tf.r[2] * pz + tf.t[0],
                tf.r[3] * px + tf.r[4] * py + tf.r[5] * pz + tf.t[1],
                tf.t[2] + static_cast<double>(loc.dz[j]), p.t_ns);
  }
}

}  // namespace

namespace {

// Per-lane counters of one batch (each lane counts by subtracting its -1 masks).
struct LaneCounts {
  vi invalid{}, range{}, band{}, ok{};
};

// Locating pass over one chunk of at most kChunk returns: the accepted ones, compacted into
// `loc` with their cells prefetched; returns how many were accepted.
std::size_t locate_chunk(const detail::LocateParams& k, const LidarPoint* p, std::size_t chunk,
                         const CellStats* cells, const PassStats* passes, Located& loc,
                         LaneCounts& counts) noexcept {
  const vi lane_ids = {0, 1, 2, 3, 4, 5, 6, 7};
  std::size_t n = 0;
  for (std::size_t i = 0; i < chunk; i += kLanes) {
    vf x, y, z;
    vi live = detail::splat_i(-1);
    if (chunk - i >= kLanes) {
      detail::load_oct(p + i, x, y, z);
    } else {
      LidarPoint tail[kLanes] = {};
      const std::size_t m = chunk - i;  // 1 .. kLanes - 1
      std::memcpy(tail, p + i, m * sizeof(LidarPoint));
      detail::load_oct(tail, x, y, z);
      live = lane_ids < static_cast<std::int32_t>(m);
    }
    detail::Located8 q = detail::locate_oct(k, x, y, z);
    q.ok &= live;
    counts.invalid -= q.invalid & live;
    counts.range -= q.out_of_range & live;
    counts.band -= q.out_of_band & live;
    counts.ok -= q.ok;
    for (int lane = 0; lane < kLanes; ++lane) {
      // Every lane names a valid cell (rejected ones the origin's), so all are prefetched.
      __builtin_prefetch(cells + q.slot[lane], 1);
      __builtin_prefetch(passes + q.slot[lane], 1);
    }
    n += detail::compact_oct(q, lane_ids + static_cast<std::int32_t>(i), loc.index + n,
                             loc.slot + n, loc.block + n, loc.edges + n, loc.dz + n, loc.w + n);
  }
  return n;
}

}  // namespace

IngestCounts TerrainMap::ingest_with(std::span<const LidarPoint> points, const RigidTransform& tf,
                                     const WeightTerms& wt, double vehicle_z,
                                     ReturnSink* accepted) noexcept {
  const detail::LocateParams k =
      locate_params(tf, config_, window_, blocks_, block_shift_, vehicle_z, wt);
  const double tz = tf.t[2];
  CellStats* const cells = cells_.data();
  std::uint8_t* const changed = changed_.data();
  LaneCounts lanes_count;
  // Left uninitialised on purpose: the accumulating pass reads only entries [0, n) that the
  // locating pass of the same chunk wrote, and zeroing 1 KiB per batch is wasted work.
  Located loc;  // NOLINT(cppcoreguidelines-pro-type-member-init)
  PassStats* const passes = passes_.data();
  // One pose per call (pass_stats.hpp). Ids start at 1 (0: none) and wrap past 0 after
  // 2³² − 1 poses (16 months at 100 poses a second, 64 days at 780): a wrapped id could pair
  // two poses that far apart, which no cell of a moving vehicle's window holds.
  pose_id_ = pose_id_ == UINT32_MAX ? 1U : pose_id_ + 1U;
  const auto rho = static_cast<float>(wt.shared_ratio);
  const auto kw = static_cast<float>(wt.shared_ratio * wt.floor_var - wt.position_var);
  const double range_var = range_var_;
  const std::int32_t ground_mm = edge_ground_mm();
  for (std::size_t begin = 0; begin < points.size(); begin += kChunk) {
    const LidarPoint* p = points.data() + begin;
    const std::size_t n = locate_chunk(k, p, std::min(points.size() - begin, kChunk), cells, passes,
                                       loc, lanes_count);
    for (std::size_t j = 0; j < n; ++j) {
      const std::int32_t s = loc.slot[j];
      CellStats& cell = cells[s];
      PassStats& ps = passes[s];
      if (cell.n == 0) {
        ps = PassStats{};  // a recycled or new cell: its previous statistics are stale
      }
      const double z = tz + static_cast<double>(loc.dz[j]);
      cell.add(z, static_cast<double>(loc.w[j]));
      const auto d = static_cast<float>(z - static_cast<double>(cell.zref));
      note_edges(ps, static_cast<std::uint32_t>(loc.edges[j]), d, cell.n == 1, ground_mm);
      changed[loc.block[j]] = 1;
      add_return(ps, pose_id_, loc.w[j], d, rho, kw, range_var);
    }
    if (accepted != nullptr) {
      give_accepted(*accepted, p, loc, n, tf);
    }
  }
  IngestCounts c;
  c.accepted = lanes(lanes_count.ok);
  c.invalid = lanes(lanes_count.invalid);
  c.out_of_range = lanes(lanes_count.range);
  c.out_of_band = lanes(lanes_count.band);
  c.outside_map = points.size() - c.accepted - c.invalid - c.out_of_range - c.out_of_band;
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
                                const Extrinsic& extrinsic, ReturnSink* accepted) noexcept {
  if (!finite_pose(pose)) {
    IngestCounts c;
    c.invalid = points.size();
    totals_ += c;
    return c;
  }
  return ingest_with(points, compose(pose, extrinsic),
                     weight_terms(config_.weight, pose.sigma.pitch, pose.sigma.roll), pose.z,
                     accepted);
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
  const CellIndex sxy = window_.slot_xy(g.x - window_.origin().x, g.y - window_.origin().y);
  const std::size_t slot = window_.slot_of_xy(sxy);
  if (cells_[slot].n == 0) {
    passes_[slot] = PassStats{};
  }
  cells_[slot].add(z, w);
  add_independent(passes_[slot], range_var_, w);
  changed_[block_slot(sxy)] = 1;
  ++totals_.accepted;
  return true;
}

}  // namespace terrastat

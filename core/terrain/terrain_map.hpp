#pragma once
// The local, ego-centred, north-referenced, scrolling and wrapping 2.5-D terrain map of
// weighted elevation moments (paper §3.2; docs/terrain.md). Storage is allocated once in the
// constructor and never resized; ingest and scroll allocate nothing and never throw.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "core/common/point.hpp"
#include "core/common/pose.hpp"
#include "core/terrain/cache_aligned.hpp"
#include "core/terrain/cell_sink.hpp"
#include "core/terrain/cell_stats.hpp"
#include "core/terrain/pass_stats.hpp"
#include "core/terrain/return_sink.hpp"
#include "core/terrain/ring_window.hpp"
#include "core/terrain/rotation.hpp"
#include "core/terrain/weight.hpp"

namespace terrastat {

struct TerrainMapConfig {
  std::int32_t cells_x = 300;  // 300 x 0.2 m = 60 m
  std::int32_t cells_y = 300;
  double resolution_m = 0.2;
  // Scroll quantum and change-tracking granularity, in cells (power of two). The
  // traversability map uses blocks as its cells (0.4 m over 0.2 m: 2).
  std::int32_t block_cells = 2;
  double min_height_m = -3.0;  // height band, relative to the vehicle's z
  double max_height_m = 3.0;
  double min_range_m = 0.5;  // returns closer than this hit the vehicle itself
  double max_range_m = 120.0;
  // Returns within this of an edge their ray leaves the cell by are in its edge zone; the
  // cell keeps the edges its returns lie near (PassStats::far_edges, note_edges), so the
  // detector can tell a face on the cell's edge from one inside it
  // (core/trav/step/face_edge.hpp). About 2σ of a face return's horizontal scatter (range
  // noise 0.02 m, the pose's position error 0.02 m). 0: no return is near an edge. Below
  // resolution_m / 2.
  double edge_zone_m = 0.05;
  // Returns within this of the cell's lowest are its ground for the edge bits (the returns
  // above it must all lie along the far edge, those away from it be ground). It must hold the
  // vertical scatter of flat ground's returns on an accumulated map, where each pose adds its
  // attitude error times the range (0.3° at 10 m: σ 0.05 m; the lowest to the highest of a
  // few hundred returns, ~5σ: 0.26 m), and stay below the traversability map's Δz_max (0.35 m),
  // so that nothing it calls ground is a step by itself. 0.3 m: the training seeds' fit
  // (docs/traversability.md, "A face on a cell's edge"). In [0.02, 1] m.
  double edge_ground_m = 0.3;
  WeightParams weight;
};

// nullptr when the configuration is usable, else what is wrong with it.
const char* check_config(const TerrainMapConfig& c) noexcept;

// Returns dropped, by cause; `accepted` went into cells.
struct IngestCounts {
  std::uint64_t accepted = 0;
  std::uint64_t invalid = 0;       // non-finite coordinates or pose
  std::uint64_t out_of_range = 0;  // closer than min_range or further than max_range
  std::uint64_t out_of_band = 0;   // outside the height band
  std::uint64_t outside_map = 0;   // outside the window
  IngestCounts& operator+=(const IngestCounts& o) noexcept;
  [[nodiscard]] std::uint64_t total() const noexcept {
    return accepted + invalid + out_of_range + out_of_band + outside_map;
  }
};

struct ScrollResult {
  CellIndex shift;                 // origin moved by this many cells
  std::size_t cells_recycled = 0;  // cells visited (handed over if non-empty, then cleared)
  std::size_t cells_handed_over = 0;
};

// Thread safety: none inside. One owner (the map task) calls every member, including the
// const readers; another thread sees the map only through a copy or hand-over.
class TerrainMap {
 public:
  // Starts centred on a map-frame position. Throws std::invalid_argument (initialisation
  // only) when check_config fails.
  explicit TerrainMap(const TerrainMapConfig& config, double centre_x = 0.0, double centre_y = 0.0);
  // The block window's sides for `config` (cells / block_cells; 0 for a non-positive size):
  // what block_window() will be, for the structures sized from it before a map exists.
  [[nodiscard]] static CellIndex block_window_size(const TerrainMapConfig& config) noexcept;
  // Bytes the constructor allocates (the memory plan, pipeline/memory_plan.hpp): per fine cell
  // its moments and per-pose statistics, per block a change flag.
  [[nodiscard]] static std::uint64_t bytes_for(const TerrainMapConfig& config) noexcept;

  [[nodiscard]] const TerrainMapConfig& config() const noexcept { return config_; }
  [[nodiscard]] const RingWindow& window() const noexcept { return window_; }
  [[nodiscard]] double resolution() const noexcept { return config_.resolution_m; }
  // The global cell that contains a map-frame position.
  [[nodiscard]] CellIndex cell_of(double x, double y) const noexcept;

  // Re-centres the window on a map-frame position in whole blocks. Cells that leave are
  // handed to `sink` (if not null) and cleared, in time proportional to their number.
  ScrollResult scroll_to(double x, double y, CellSink* sink) noexcept;
  // Hands every non-empty cell to the sink and clears it (shutdown, or before saving).
  std::size_t handover_all(CellSink& sink) noexcept;

  // Sensor-frame returns taken with one pose (mount extrinsic: lidar -> vehicle). Each
  // accepted return is also given to `accepted`, if not null. The call is one pose for the
  // per-pose statistics (pass_slots): its returns share the pose's error.
  IngestCounts ingest(std::span<const LidarPoint> points, const Pose& pose,
                      const Extrinsic& extrinsic, ReturnSink* accepted = nullptr) noexcept;
  // One pose per return (poses.size() == points.size(); extra returns count as invalid).
  IngestCounts ingest(std::span<const LidarPoint> points, std::span<const Pose> poses,
                      const Extrinsic& extrinsic) noexcept;
  // A map-frame elevation sample with a given weight (simulation, tests, replays of maps).
  bool add_sample(double x, double y, double z, double w) noexcept;

  [[nodiscard]] const CellStats* find(CellIndex g) const noexcept {
    return window_.contains(g) ? &cells_[window_.slot(g)] : nullptr;
  }
  [[nodiscard]] std::span<const CellStats> slots() const noexcept { return cells_; }
  // Per-pose statistics of each slot's returns (pass_stats.hpp), same slots as slots(), with
  // the open pose folded in; meaningful only where the cell has returns (a slot's statistics
  // are reset on its first return, not when it is recycled). Each ingest call is one pose;
  // add_sample's samples are independent. Not handed over (the global maps keep the paper's
  // moments).
  // edge_ground_m in whole mm (note_edges, sliver_edges), rounded once at construction: the
  // fine-step grid asks it per derived cell, and libm's lround cost 7 instructions a return.
  [[nodiscard]] std::int32_t edge_ground_mm() const noexcept { return edge_ground_mm_; }
  [[nodiscard]] PassStats pass_stats(std::size_t slot) const noexcept {
    return settled(passes_[slot], range_var_);
  }
  [[nodiscard]] std::span<const PassStats> pass_slots() const noexcept { return passes_; }
  // Poses ingested so far (the id of the last one; 0 before the first).
  [[nodiscard]] std::uint32_t poses() const noexcept { return pose_id_; }
  [[nodiscard]] const IngestCounts& totals() const noexcept { return totals_; }

  // Change tracking: calls f(CellIndex block) for each block (block_cells² cells, in block
  // coordinates: cell / block_cells) whose cells changed, by ingest or by being recycled,
  // since the last call, and forgets them. Bounded by the number of blocks.
  template <class F>
  void drain_changed_blocks(F&& f) noexcept;
  // The blocks' own window: it scrolls in lockstep with the cells' (same ring rule).
  [[nodiscard]] const RingWindow& block_window() const noexcept { return blocks_; }

 private:
  IngestCounts ingest_with(std::span<const LidarPoint> points, const RigidTransform& tf,
                           const WeightTerms& wt, double vehicle_z, ReturnSink* accepted) noexcept;
  // Marks the blocks overlapped by cols x rows cells from storage column/row slot_xy.
  void mark_rect_changed(CellIndex slot_xy, std::int32_t cols, std::int32_t rows) noexcept;
  [[nodiscard]] std::size_t block_slot(CellIndex slot_xy) const noexcept {
    return static_cast<std::size_t>(slot_xy.y >> block_shift_) *
               static_cast<std::size_t>(blocks_.nx()) +
           static_cast<std::size_t>(slot_xy.x >> block_shift_);
  }
  // Window origin that centres a position, in whole blocks.
  [[nodiscard]] static CellIndex origin_for(const TerrainMapConfig& c, double x, double y) noexcept;

  TerrainMapConfig config_;
  RingWindow window_;
  RingWindow blocks_;
  std::int32_t block_shift_;
  // One per slot, allocated once, on a cache line: no 32-byte cell straddles two lines.
  std::vector<CellStats, CacheAlignedAllocator<CellStats>> cells_;
  // One per block slot; rows are scanned 8 flags per load.
  std::vector<std::uint8_t, CacheAlignedAllocator<std::uint8_t>> changed_;
  // Companion of cells_ (same slot): per-pose statistics, one cache line each.
  std::vector<PassStats, CacheAlignedAllocator<PassStats>> passes_;
  double range_var_ = 0.0;           // σ_range², m² (the per-pose statistics' independent part)
  std::int32_t edge_ground_mm_ = 0;  // edge_ground_m in whole mm
  std::uint32_t pose_id_ = 0;
  IngestCounts totals_;
};

template <class F>
void TerrainMap::drain_changed_blocks(F&& f) noexcept {
  // Storage order, eight flags per 64-bit load: after a lidar revolution most flags are
  // clear, so the scan costs a few thousand loads and the slot-to-cell arithmetic is done
  // only for the blocks that changed.
  const std::int32_t bnx = blocks_.nx();
  const std::int32_t bny = blocks_.ny();
  const CellIndex o = blocks_.origin();
  const CellIndex so = blocks_.slot_xy(0, 0);
  for (std::int32_t sy = 0; sy < bny; ++sy) {
    std::uint8_t* row =
        changed_.data() + static_cast<std::size_t>(sy) * static_cast<std::size_t>(bnx);
    const std::int32_t gy = o.y + sy - so.y + (sy < so.y ? bny : 0);
    std::int32_t sx = 0;
    for (; sx + 8 <= bnx; sx += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, row + sx, sizeof word);
      if (word == 0) {
        continue;
      }
      for (std::int32_t k = sx; k < sx + 8; ++k) {
        if (row[k] != 0) {
          row[k] = 0;
          f(CellIndex{o.x + k - so.x + (k < so.x ? bnx : 0), gy});
        }
      }
    }
    for (; sx < bnx; ++sx) {
      if (row[sx] != 0) {
        row[sx] = 0;
        f(CellIndex{o.x + sx - so.x + (sx < so.x ? bnx : 0), gy});
      }
    }
  }
}

}  // namespace terrastat

#include "core/terrain/terrain_map.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace terrastat {
namespace {

bool is_pow2(std::int32_t v) { return v > 0 && (v & (v - 1)) == 0; }

std::int32_t log2i(std::int32_t v) {
  std::int32_t s = 0;
  while ((1 << s) < v && s < 30) {
    ++s;
  }
  return s;
}

}  // namespace

const char* check_config(const TerrainMapConfig& c) noexcept {
  if (c.cells_x <= 0 || c.cells_y <= 0 || c.cells_x > 8192 || c.cells_y > 8192) {
    return "terrain map: cells_x and cells_y must be in 1..8192";
  }
  if (!(c.resolution_m > 0.0) || !std::isfinite(c.resolution_m)) {
    return "terrain map: resolution_m must be a positive number of metres";
  }
  if (!is_pow2(c.block_cells) || c.cells_x % c.block_cells != 0 || c.cells_y % c.block_cells != 0) {
    return "terrain map: block_cells must be a power of two dividing cells_x and cells_y";
  }
  if (!(c.min_height_m < c.max_height_m) || !std::isfinite(c.min_height_m) ||
      !std::isfinite(c.max_height_m)) {
    return "terrain map: height band needs min_height_m < max_height_m";
  }
  if (!(c.min_range_m >= 0.0 && c.min_range_m < c.max_range_m) || !std::isfinite(c.max_range_m)) {
    return "terrain map: range gate needs 0 <= min_range_m < max_range_m";
  }
  if (!(c.edge_zone_m >= 0.0 && c.edge_zone_m < 0.5 * c.resolution_m)) {
    return "terrain map: edge_zone_m must be in [0, resolution_m / 2)";
  }
  if (!(c.edge_ground_m >= 0.02 && c.edge_ground_m <= 1.0)) {
    return "terrain map: edge_ground_m must be in [0.02, 1] m";
  }
  if (!weight_params_valid(c.weight)) {
    return "terrain map: weight parameters must be finite, non-negative, with a range or "
           "position noise floor above zero";
  }
  return nullptr;
}

IngestCounts& IngestCounts::operator+=(const IngestCounts& o) noexcept {
  accepted += o.accepted;
  invalid += o.invalid;
  out_of_range += o.out_of_range;
  out_of_band += o.out_of_band;
  outside_map += o.outside_map;
  return *this;
}

namespace {
TerrainMapConfig checked(const TerrainMapConfig& c) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  return c;
}
}  // namespace

CellIndex TerrainMap::origin_for(const TerrainMapConfig& c, double x, double y) noexcept {
  // Callers check finiteness (scroll_to); a non-finite centre at construction means 0.
  x = std::isfinite(x) ? x : 0.0;
  y = std::isfinite(y) ? y : 0.0;
  const auto cx = static_cast<std::int32_t>(std::floor(x / c.resolution_m));
  const auto cy = static_cast<std::int32_t>(std::floor(y / c.resolution_m));
  const std::int32_t b = c.block_cells;
  return CellIndex{floor_div(cx - c.cells_x / 2, b) * b, floor_div(cy - c.cells_y / 2, b) * b};
}

CellIndex TerrainMap::block_window_size(const TerrainMapConfig& c) noexcept {
  const std::int32_t b = c.block_cells > 0 ? c.block_cells : 1;
  return CellIndex{c.cells_x > 0 ? c.cells_x / b : 0, c.cells_y > 0 ? c.cells_y / b : 0};
}

std::uint64_t TerrainMap::bytes_for(const TerrainMapConfig& c) noexcept {
  const CellIndex b = block_window_size(c);
  const std::uint64_t fine = static_cast<std::uint64_t>(c.cells_x > 0 ? c.cells_x : 0) *
                             static_cast<std::uint64_t>(c.cells_y > 0 ? c.cells_y : 0);
  return fine * (sizeof(CellStats) + sizeof(PassStats)) +
         static_cast<std::uint64_t>(b.x) * static_cast<std::uint64_t>(b.y) * sizeof(std::uint8_t);
}

TerrainMap::TerrainMap(const TerrainMapConfig& config, double centre_x, double centre_y)
    : config_(checked(config)),
      window_(config.cells_x, config.cells_y, origin_for(config, centre_x, centre_y)),
      blocks_(config.cells_x / config.block_cells, config.cells_y / config.block_cells,
              CellIndex{window_.origin().x / config.block_cells,
                        window_.origin().y / config.block_cells}),
      block_shift_(log2i(config.block_cells)),
      cells_(window_.cell_count()),
      changed_(blocks_.cell_count(), 0),
      passes_(window_.cell_count()),
      range_var_(config.weight.range_sigma_m * config.weight.range_sigma_m),
      edge_ground_mm_(static_cast<std::int32_t>(std::lround(config.edge_ground_m * 1000.0))) {}

CellIndex TerrainMap::cell_of(double x, double y) const noexcept {
  return CellIndex{static_cast<std::int32_t>(std::floor(x / config_.resolution_m)),
                   static_cast<std::int32_t>(std::floor(y / config_.resolution_m))};
}

namespace {

// Whether every byte of `cells` cells is zero, hence every count n (an OR of wide loads, no
// branch per cell). Cleared cells are all-zero bytes.
bool all_zero(const CellStats* run, std::size_t cells) noexcept {
  const auto* bytes = reinterpret_cast<const unsigned char*>(run);
  std::uint64_t any = 0;
  for (std::size_t i = 0; i < cells * (sizeof(CellStats) / 8); ++i) {
    std::uint64_t w = 0;
    std::memcpy(&w, bytes + 8 * i, sizeof w);
    any |= w;
  }
  return any == 0;
}

// The non-empty cells of a run to the sink; returns how many there were.
std::size_t hand_over(const CellStats* run, CellIndex g, std::int32_t count,
                      CellSink* sink) noexcept {
  std::size_t handed = 0;
  for (std::int32_t i = 0; i < count; ++i) {
    if (!run[i].empty()) {
      if (sink != nullptr) {
        sink->absorb(CellIndex{g.x + i, g.y}, run[i]);
      }
      ++handed;
    }
  }
  return handed;
}

// A rectangle of leaving cells, `rows` storage rows `stride` cells apart: per row, the
// non-empty cells to the sink, then one memset while the row is still in L1. Returns the
// cells handed over.
std::size_t recycle_rect(CellStats* first, std::size_t stride, CellIndex g, std::int32_t cols,
                         std::int32_t rows, CellSink* sink) noexcept {
  static_assert(std::is_trivially_copyable_v<CellStats>);  // CellStats{} is all-zero bytes
  const auto n = static_cast<std::size_t>(cols);
  std::size_t handed = 0;
  CellStats* run = first;
  for (std::int32_t j = 0; j < rows; ++j, run += stride) {
    // Usually the whole run is empty (its cells were handed over when they left the other
    // way, or never observed): decided without a branch per cell.
    if (!all_zero(run, n)) {
      handed += hand_over(run, CellIndex{g.x, g.y + j}, cols, sink);
    }
    std::memset(static_cast<void*>(run), 0, n * sizeof(CellStats));
  }
  return handed;
}

}  // namespace

void TerrainMap::mark_rect_changed(CellIndex slot_xy, std::int32_t cols,
                                   std::int32_t rows) noexcept {
  // The blocks that cols x rows >= 1 cells from slot_xy overlap: shifts, no division.
  const std::int32_t bx0 = slot_xy.x >> block_shift_;
  const std::int32_t bx1 = (slot_xy.x + cols - 1) >> block_shift_;
  const std::int32_t by0 = slot_xy.y >> block_shift_;
  const std::int32_t by1 = (slot_xy.y + rows - 1) >> block_shift_;
  const auto bnx = static_cast<std::size_t>(blocks_.nx());
  for (std::int32_t by = by0; by <= by1; ++by) {
    std::uint8_t* row = changed_.data() + static_cast<std::size_t>(by) * bnx;
    for (std::int32_t bx = bx0; bx <= bx1; ++bx) {
      row[bx] = 1;
    }
  }
}

ScrollResult TerrainMap::scroll_to(double x, double y, CellSink* sink) noexcept {
  ScrollResult r;
  if (!std::isfinite(x) || !std::isfinite(y)) {
    return r;
  }
  const CellIndex want = origin_for(config_, x, y);
  const CellIndex old = window_.origin();
  if (want == old) {
    return r;
  }
  r.shift = CellIndex{want.x - old.x, want.y - old.y};
  // Per rectangle of leaving cells: per storage row, hand over the non-empty cells and clear
  // the row's run with one memset; then mark the rectangle's blocks. No division, no slot
  // arithmetic per cell.
  const auto stride = static_cast<std::size_t>(window_.nx());
  r.cells_recycled = window_.move_to_rects(
      want, [&](CellIndex g, CellIndex slot_xy, std::int32_t cols, std::int32_t rows) {
        // The per-pose statistics are left: a slot's are reset on its next first return.
        r.cells_handed_over +=
            recycle_rect(cells_.data() + window_.slot_of_xy(slot_xy), stride, g, cols, rows, sink);
        mark_rect_changed(slot_xy, cols, rows);
      });
  blocks_.reset_origin(CellIndex{want.x >> block_shift_, want.y >> block_shift_});
  return r;
}

std::size_t TerrainMap::handover_all(CellSink& sink) noexcept {
  std::size_t handed = 0;
  const auto nx = static_cast<std::size_t>(window_.nx());
  for (std::int32_t sy = 0; sy < window_.ny(); ++sy) {
    for (std::int32_t sx = 0; sx < window_.nx(); ++sx) {
      const CellIndex sxy{sx, sy};
      CellStats& cell = cells_[static_cast<std::size_t>(sy) * nx + static_cast<std::size_t>(sx)];
      if (!cell.empty()) {
        sink.absorb(window_.cell_at_slot(window_.slot_of_xy(sxy)), cell);
        cell.clear();
        changed_[block_slot(sxy)] = 1;
        ++handed;
      }
    }
  }
  return handed;
}

}  // namespace terrastat

#include "core/terrain/terrain_map.hpp"

#include <cmath>
#include <stdexcept>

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

TerrainMap::TerrainMap(const TerrainMapConfig& config, double centre_x, double centre_y)
    : config_(checked(config)),
      window_(config.cells_x, config.cells_y, origin_for(config, centre_x, centre_y)),
      blocks_(config.cells_x / config.block_cells, config.cells_y / config.block_cells,
              CellIndex{window_.origin().x / config.block_cells,
                        window_.origin().y / config.block_cells}),
      block_shift_(log2i(config.block_cells)),
      cells_(window_.cell_count()),
      changed_(blocks_.cell_count(), 0) {}

CellIndex TerrainMap::cell_of(double x, double y) const noexcept {
  return CellIndex{static_cast<std::int32_t>(std::floor(x / config_.resolution_m)),
                   static_cast<std::int32_t>(std::floor(y / config_.resolution_m))};
}

void TerrainMap::mark_changed(std::size_t slot) noexcept {
  const auto nx = static_cast<std::size_t>(window_.nx());
  const std::size_t sx = (slot % nx) >> static_cast<std::size_t>(block_shift_);
  const std::size_t sy = (slot / nx) >> static_cast<std::size_t>(block_shift_);
  changed_[sy * static_cast<std::size_t>(blocks_.nx()) + sx] = 1;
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
  r.cells_recycled = window_.move_to(want, [&](CellIndex g, std::size_t slot) {
    CellStats& cell = cells_[slot];
    if (!cell.empty()) {
      if (sink != nullptr) {
        sink->absorb(g, cell);
      }
      ++r.cells_handed_over;
      cell.clear();
    }
    mark_changed(slot);
  });
  blocks_.move_to(CellIndex{want.x >> block_shift_, want.y >> block_shift_},
                  [](CellIndex, std::size_t) {});
  return r;
}

std::size_t TerrainMap::handover_all(CellSink& sink) noexcept {
  std::size_t handed = 0;
  for (std::size_t s = 0; s < cells_.size(); ++s) {
    if (!cells_[s].empty()) {
      sink.absorb(window_.cell_at_slot(s), cells_[s]);
      cells_[s].clear();
      mark_changed(s);
      ++handed;
    }
  }
  return handed;
}

}  // namespace terrastat

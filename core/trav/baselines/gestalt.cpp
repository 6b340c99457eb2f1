#include "core/trav/baselines/gestalt.hpp"

#include <cmath>
#include <stdexcept>

namespace terrastat {

const char* check_config(const GestaltConfig& c) noexcept {
  if (!(c.dz_max_m > 0.0) || !std::isfinite(c.dz_max_m)) {
    return "gestalt: dz_max_m must be a positive number of metres";
  }
  if (c.margin_cells < 0 || c.margin_cells > 16) {
    return "gestalt: margin_cells must be in 0..16";
  }
  if (c.min_cells < 2) {
    return "gestalt: min_cells must be at least 2 (a difference needs two cells)";
  }
  return nullptr;
}

namespace {
GestaltConfig checked(const GestaltConfig& c) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  return c;
}
}  // namespace

GestaltAnalysis::GestaltAnalysis(const TerrainMap& map, const GestaltConfig& config)
    : config_(checked(config)),
      block_cells_(map.config().block_cells),
      layer_(map.block_window().nx(), map.block_window().ny(), map.block_window().origin(),
             map.resolution() * map.config().block_cells) {}

TravCell GestaltAnalysis::cell(const TerrainMap& map, CellIndex block) const noexcept {
  TravCell out;
  const std::int32_t m = config_.margin_cells;
  const std::int32_t x0 = block.x * block_cells_;
  const std::int32_t y0 = block.y * block_cells_;
  double lo = 0.0;
  double hi = 0.0;
  double own_sum = 0.0;
  std::uint32_t cells = 0;
  std::uint32_t own = 0;
  for (std::int32_t y = y0 - m; y < y0 + block_cells_ + m; ++y) {
    for (std::int32_t x = x0 - m; x < x0 + block_cells_ + m; ++x) {
      const CellStats* c = map.find(CellIndex{x, y});
      if (c == nullptr || c->n == 0 || c->n < config_.min_returns) {
        continue;
      }
      const double z = c->mean();
      lo = cells == 0 || z < lo ? z : lo;
      hi = cells == 0 || z > hi ? z : hi;
      ++cells;
      if (x >= x0 && x < x0 + block_cells_ && y >= y0 && y < y0 + block_cells_) {
        ++own;
        own_sum += z;
        out.returns += c->n;
      }
    }
  }
  if (own == 0 || cells < config_.min_cells) {
    return out;
  }
  const bool obstacle = hi - lo >= config_.dz_max_m;
  out.state = TravState::kKnown;
  out.dz_m = static_cast<float>(hi - lo);
  out.p_obstacle = obstacle ? 1.0F : 0.0F;
  out.p_flat = obstacle ? 0.0F : 1.0F;
  out.mean_z_m = static_cast<float>(own_sum / own);
  return out;
}

void GestaltAnalysis::run(const TerrainMap& map) noexcept {
  RingWindow& w = layer_.mutable_window();
  if (map.block_window().nx() != w.nx() || map.block_window().ny() != w.ny()) {
    return;
  }
  w.move_to(map.block_window().origin(), [](CellIndex, std::size_t) {});
  const CellIndex o = w.origin();
  std::span<TravCell> cells = layer_.mutable_slots();
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < w.nx(); ++lx) {
      const CellIndex b{o.x + lx, o.y + ly};
      cells[w.slot(b)] = cell(map, b);
    }
  }
}

}  // namespace terrastat

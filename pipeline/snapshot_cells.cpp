#include "pipeline/snapshot_cells.hpp"

#include <cstring>

namespace terrastat::pipeline {

SnapshotCells::SnapshotCells(std::size_t slots) : cost_(slots, kCostUnknown), p_(slots, -1.0F) {}

void SnapshotCells::refresh_all(const TravLayer& layer) noexcept {
  const std::span<const TravCell> cells = layer.slots();
  std::uint32_t known = 0;
  for (std::size_t s = 0; s < cells.size(); ++s) {
    known += publish_cell(cells[s], p_[s], cost_[s]) ? 1U : 0U;
  }
  known_ = known;
  ++counts_.whole_fills;
}

// The storage rows stamped after seen_, and in them the slots: the known count moves by
// what each slot had and has.
void SnapshotCells::refresh_changed(const TravLayer& layer) noexcept {
  const TravCell* cells = layer.slots().data();
  const std::uint64_t* stamp = layer.stamps().data();
  const std::span<const std::uint64_t> rows = layer.row_stamps();
  const auto nx = static_cast<std::size_t>(layer.window().nx());
  // Locals: the stores below could otherwise alias the members, reloaded per slot.
  const std::uint64_t seen = seen_;
  std::uint8_t* cost = cost_.data();
  float* p = p_.data();
  std::uint32_t known = known_;
  std::uint64_t updated = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r] <= seen) {
      continue;
    }
    for (std::size_t s = r * nx; s < (r + 1) * nx; ++s) {
      if (stamp[s] <= seen) {
        continue;
      }
      known -= cost[s] != kCostUnknown ? 1U : 0U;
      known += publish_cell(cells[s], p[s], cost[s]) ? 1U : 0U;
      ++updated;
    }
  }
  known_ = known;
  counts_.slots_updated += updated;
}

void SnapshotCells::fill(const TravLayer& layer, CostSnapshot& out) noexcept {
  if (seen_ == 0 || layer.whole_change() > seen_) {
    refresh_all(layer);
  } else if (layer.version() > seen_) {
    refresh_changed(layer);
  }
  seen_ = layer.version();
  ++counts_.fills;
  fill_window(layer, out);
  const RingWindow& w = layer.window();
  out.known_cells = known_;
  const auto nx = static_cast<std::size_t>(w.nx());
  std::size_t k = 0;
  for (std::int32_t ly = 0; ly < w.ny(); ++ly) {
    // A window row is two runs of storage slots: from the origin's column to the end of
    // the storage row, then from its start (the ring's wrap).
    const std::size_t first = w.slot_local(0, ly);
    const std::size_t row = first - first % nx;
    const std::size_t head = row + nx - first;
    std::memcpy(&out.cost[k], &cost_[first], head);
    std::memcpy(&out.cost[k + head], &cost_[row], nx - head);
    std::memcpy(&out.p_obstacle[k], &p_[first], head * sizeof(float));
    std::memcpy(&out.p_obstacle[k + head], &p_[row], (nx - head) * sizeof(float));
    k += nx;
  }
}

}  // namespace terrastat::pipeline

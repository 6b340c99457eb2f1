#pragma once
// The published snapshot's cells, kept per traversability slot and brought up to date from
// the layer's change stamps (core/trav/grid/trav_layer.hpp) instead of re-quantised from the
// whole layer on every publication: an HDL-64E scan (a tenth of a revolution) changes about
// a tenth of the cells, and the full fill was 8 % of the pipeline's instructions. The cells
// stay in ring-slot order, so a scroll moves nothing here either; fill() writes them into
// the snapshot unwrapped (two runs a row, as fill_cells does). The result equals
// fill_cells(layer, out) byte for byte (test/firmware/snapshot_cells_test.cpp).
//
// Owner: the map stage, beside the layer it mirrors; one layer per mirror (a mirror that
// was filled from another layer must be reset()). Storage is allocated in the constructor;
// fill() allocates nothing, never throws, never blocks, and is bounded by the layer's slots.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/trav/grid/trav_layer.hpp"
#include "pipeline/cost_snapshot.hpp"

namespace terrastat::pipeline {

class SnapshotCells {
 public:
  // For layers of `slots` cells (nx·ny of the traversability window).
  explicit SnapshotCells(std::size_t slots);
  // Bytes the constructor allocates for `slots` (the memory report, tools/terrastat
  // memory_check.hpp): a cost byte and a P(O) float per slot.
  [[nodiscard]] static constexpr std::size_t bytes_for(std::size_t slots) noexcept {
    return slots * (sizeof(std::uint8_t) + sizeof(float));
  }

  // As fill_cells(layer, out): geometry, cost, P(O) and the known count. Only the slots
  // stamped since the previous fill are quantised again (every slot on the first fill and
  // after a whole change of the layer). Precondition: layer.slots().size() == slots.
  void fill(const TravLayer& layer, CostSnapshot& out) noexcept;
  // Forget what was seen: the next fill quantises every slot.
  void reset() noexcept { seen_ = 0; }

  struct Counts {
    std::uint64_t fills = 0;
    std::uint64_t whole_fills = 0;    // every slot quantised (first fill, whole change)
    std::uint64_t slots_updated = 0;  // slots quantised again by the other fills
  };
  [[nodiscard]] const Counts& counts() const noexcept { return counts_; }

 private:
  void refresh_all(const TravLayer& layer) noexcept;
  void refresh_changed(const TravLayer& layer) noexcept;

  std::vector<std::uint8_t> cost_;  // per slot: quantise_cost
  std::vector<float> p_;            // per slot: P(O), -1 where unknown
  std::uint32_t known_ = 0;
  std::uint64_t seen_ = 0;  // the layer version these reflect (0: none)
  Counts counts_;
};

}  // namespace terrastat::pipeline

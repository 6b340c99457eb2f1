#pragma once
// Adapts a TravLayer to the encoder's CostSnapshot (header-only; the caller links
// terrastat_core). Classes follow the hybrid interpretation (trav_cell.hpp): unknown,
// cost below p_max, lethal at or above. The spans must hold layer.slots().size() cells;
// they are filled in the layer's ring order, so the snapshot uses SnapshotLayout::ring.
// No allocation; O(cells).
#include <cstddef>
#include <span>

#include "core/cancost/cost_snapshot.hpp"
#include "core/trav/grid/trav_layer.hpp"

namespace terrastat::cancost {

inline CostSnapshot snapshot_from_layer(const TravLayer& layer, double p_max,
                                        std::span<float> p_obstacle, std::span<CellClass> cls) {
  const auto slots = layer.slots();
  for (std::size_t k = 0; k < slots.size() && k < p_obstacle.size() && k < cls.size(); ++k) {
    const HybridCost h = hybrid_cost(slots[k], p_max);
    p_obstacle[k] = slots[k].p_obstacle;
    cls[k] = h.kind == HybridClass::kUnknown  ? CellClass::unknown
             : h.kind == HybridClass::kLethal ? CellClass::lethal
                                              : CellClass::cost;
  }
  CostSnapshot s;
  s.p_obstacle = p_obstacle;
  s.cls = cls;
  s.nx = layer.window().nx();
  s.ny = layer.window().ny();
  s.origin_x = layer.window().origin().x;
  s.origin_y = layer.window().origin().y;
  s.resolution_m = layer.resolution();
  s.layout = SnapshotLayout::ring;
  return s;
}

}  // namespace terrastat::cancost

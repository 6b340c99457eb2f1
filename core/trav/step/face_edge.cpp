#include "core/trav/step/face_edge.hpp"

#include <array>
#include <cmath>

#include "core/terrain/pass_stats.hpp"

namespace terrastat {

bool sliver_of_neighbour(const RingWindow& fine, const FineDerived* derived, CellIndex f,
                         const FineDerived& d, double dz_max) noexcept {
  if (d.far_edges == 0) {
    return false;
  }
  struct Across {
    std::uint32_t bit = 0;
    CellIndex step;
  };
  static constexpr std::array<Across, 4> kAcross = {{{kEdgeWest, CellIndex{-1, 0}},
                                                     {kEdgeEast, CellIndex{1, 0}},
                                                     {kEdgeSouth, CellIndex{0, -1}},
                                                     {kEdgeNorth, CellIndex{0, 1}}}};
  const double reach = d.lo + dz_max;
  for (const Across& a : kAcross) {
    const CellIndex n{f.x + a.step.x, f.y + a.step.y};
    if ((d.far_edges & a.bit) == 0 || !fine.contains(n)) {
      continue;
    }
    const FineDerived& o = derived[fine.slot(n)];
    if (!o.valid || o.far_edges != 0) {
      continue;  // an empty f' takes nothing; a sliver never takes another's returns
    }
    if (o.hi >= reach) {
      return true;  // f' holds the step over f's bottom
    }
    // Or f' spans f's heights: its top reaches f's top and its bottom lies below f's, each by
    // more than two standard deviations of the difference of their means (then every rise f
    // makes, f' makes too, and f' holds the face f's returns came off, not the same flat
    // ground). The square root only here: most neighbours are decided above.
    const double t = 2.0 * std::sqrt(d.var + o.var);
    if (o.hi >= d.hi - t && o.lo <= d.lo - t) {
      return true;
    }
  }
  return false;
}

}  // namespace terrastat

#include "core/terrain/cell_stats.hpp"

namespace terrastat {

void CellStats::merge(const CellStats& o) noexcept {
  if (o.n == 0) {
    return;
  }
  if (n == 0) {
    *this = o;
    return;
  }
  CellStats base = sw >= o.sw ? *this : o;
  const CellStats& other = sw >= o.sw ? o : *this;
  // Shift `other` to base's reference: d' = d + delta with delta = zref_o - zref_base.
  const double delta = static_cast<double>(other.zref) - static_cast<double>(base.zref);
  base.sw += other.sw;
  base.swd += other.swd + delta * other.sw;
  base.swd2 += other.swd2 + 2.0 * delta * other.swd + delta * delta * other.sw;
  const std::uint64_t total = std::uint64_t{base.n} + other.n;
  base.n = total > UINT32_MAX ? UINT32_MAX : static_cast<std::uint32_t>(total);
  *this = base;
}

RawMoments CellStats::raw() const noexcept {
  const double r = static_cast<double>(zref);
  return RawMoments{sw, swd + r * sw, swd2 + 2.0 * r * swd + r * r * sw};
}

}  // namespace terrastat

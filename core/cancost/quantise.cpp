#include "core/cancost/quantise.hpp"

#include <cmath>

namespace terrastat::cancost {

CodeScale code_scale(std::uint32_t cost_levels, double lethal_p) noexcept {
  CodeScale s;
  s.levels = static_cast<std::uint8_t>(cost_levels);
  s.lethal_raw = static_cast<std::uint8_t>(std::lround(lethal_p / kLethalScale));
  return s;
}

std::uint8_t quantise(CellClass cls, float p_obstacle, const CodeScale& s,
                      bool& bad_value) noexcept {
  bad_value = false;
  switch (cls) {
    case CellClass::unknown:
      return kCodeUnknown;
    case CellClass::lethal:
      return kCodeLethal;
    case CellClass::cost:
      break;
    default:
      bad_value = true;
      return kCodeUnknown;
  }
  const auto p = static_cast<double>(p_obstacle);
  if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
    bad_value = true;
    return kCodeUnknown;
  }
  const double lethal = s.lethal_p();
  if (p >= lethal) {
    return kCodeLethal;
  }
  const auto bin = static_cast<std::uint32_t>(p / lethal * static_cast<double>(s.levels));
  return static_cast<std::uint8_t>(bin < s.levels ? bin : s.levels - 1U);
}

}  // namespace terrastat::cancost

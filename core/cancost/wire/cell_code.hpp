#pragma once
// Cell codes <-> cost (docs/can-protocol.md §Quantisation). Freestanding.
//   code 0..levels-1 : cost bin [code, code + 1) * lethal_p / levels of P(O)
//   14               : lethal (P(O) >= lethal_p)
//   15               : unknown (no data) -- never 0, so no cost can be read from it
#include <cstdint>

#include "core/cancost/wire/layout.hpp"

namespace terrastat::cancost {

struct CodeScale {
  std::uint8_t levels = kMaxCostLevels;  // 2..14
  std::uint8_t lethal_raw = 200;         // lethal_p in 1/250: 200 = 0.8
  [[nodiscard]] constexpr double lethal_p() const noexcept {
    return static_cast<double>(lethal_raw) * kLethalScale;
  }
};

constexpr bool is_cost_code(std::uint8_t code, const CodeScale& s) noexcept {
  return code < s.levels;
}

// Centre of the code's bin; 1 for lethal; negative (-1) for unknown or a code the scale
// does not define, so a caller that forgets to check cannot read it as a low cost.
constexpr double code_to_cost(std::uint8_t code, const CodeScale& s) noexcept {
  if (code == kCodeLethal) {
    return 1.0;
  }
  if (!is_cost_code(code, s)) {
    return -1.0;
  }
  return (static_cast<double>(code) + 0.5) * s.lethal_p() / static_cast<double>(s.levels);
}

}  // namespace terrastat::cancost

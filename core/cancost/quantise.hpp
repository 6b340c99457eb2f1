#pragma once
// Cost -> 4-bit cell code (core/cancost/wire/cell_code.hpp for the inverse). Pure, no
// allocation.
#include <cstdint>

#include "core/cancost/cost_snapshot.hpp"
#include "core/cancost/wire/cell_code.hpp"

namespace terrastat::cancost {

// The wire scale of a configuration: lethal_p rounded to the header's 1/250 steps, which
// the bins then use, so the encoder and the receiver agree on every bin edge.
CodeScale code_scale(std::uint32_t cost_levels, double lethal_p) noexcept;

// unknown -> 15; lethal, or cost with P(O) >= lethal_p -> 14; cost -> bin. A cost cell whose
// P(O) is not a finite number in [0, 1] is unknown (bad_value set: the caller counts it).
std::uint8_t quantise(CellClass cls, float p_obstacle, const CodeScale& s,
                      bool& bad_value) noexcept;

}  // namespace terrastat::cancost

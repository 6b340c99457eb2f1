#include "core/cancost/can_output_config.hpp"

#include <cmath>

#include "core/cancost/bus_time.hpp"
#include "core/cancost/wire/layout.hpp"

namespace terrastat::cancost {

std::int32_t roi_cells_x(const CanOutputConfig& c) noexcept {
  return static_cast<std::int32_t>(
      std::lround((c.roi_ahead_m + c.roi_behind_m) / c.roi_resolution_m));
}

std::int32_t roi_cells_y(const CanOutputConfig& c) noexcept {
  return static_cast<std::int32_t>(std::lround(c.roi_width_m / c.roi_resolution_m));
}

std::uint32_t cells_per_frame(const CanOutputConfig& c) noexcept {
  return c.fd ? cells::kPerFdFrame : cells::kPerClassicFrame;
}

namespace {

const char* check_ids(const CanOutputConfig& c) noexcept {
  const std::uint32_t top = c.base_id + kFdIdOffset + kKindCount - 1;
  if (c.extended_ids ? top > 0x1FFFFFFFU : top > 0x7FFU) {
    return "can_output.base_id leaves no room for its 12 identifiers";
  }
  return nullptr;
}

const char* check_region(const CanOutputConfig& c) noexcept {
  if (!(c.roi_resolution_m >= 0.05 && c.roi_resolution_m <= 10.0)) {
    return "can_output.roi_resolution_m must be in [0.05, 10]";
  }
  if (!(c.roi_ahead_m >= 0.0 && c.roi_behind_m >= 0.0 && c.roi_width_m > 0.0)) {
    return "can_output.roi_ahead_m, roi_behind_m >= 0 and roi_width_m > 0";
  }
  const std::int32_t nx = roi_cells_x(c);
  const std::int32_t ny = roi_cells_y(c);
  if (nx < 1 || ny < 1 || nx > static_cast<std::int32_t>(kMaxCellsPerAxis) ||
      ny > static_cast<std::int32_t>(kMaxCellsPerAxis)) {
    return "can_output: the region needs 1..255 cells per axis";
  }
  if (static_cast<std::uint32_t>(nx * ny) > kMaxRegionCells) {
    return "can_output: the region exceeds the DBC's 4096 cells";
  }
  return nullptr;
}

// The fixed frames of a cycle (status, header pages, commit) must fit the budget.
const char* check_budget(const CanOutputConfig& c) noexcept {
  if (!(c.budget_fraction > 0.0 && c.budget_fraction <= 1.0)) {
    return "can_output.budget_fraction must be in (0, 1]";
  }
  if (!(c.period_s >= 0.005 && c.period_s <= 10.0) || c.slices_per_period < 1 ||
      c.slices_per_period > 100) {
    return "can_output.period_s must be in [0.005, 10] and slices_per_period in 1..100";
  }
  const BusRates rates{c.bit_rate, c.data_bit_rate};
  const auto len = c.fd ? kFdControlLen : kClassicLen;
  const WireBits ctl = c.fd ? fd_worst_bits(len, c.extended_ids)
                            : WireBits{classic_worst_bits(len, c.extended_ids), 0};
  const WireBits cellb = c.fd ? fd_worst_bits(kFdCellsLen, c.extended_ids) : ctl;
  const double budget_ns = c.budget_fraction * c.period_s * 1e9;
  const double fixed_ns = static_cast<double>((2 + header::kPageCount) * bus_time_ns(ctl, rates) +
                                              bus_time_ns(cellb, rates) * c.slices_per_period);
  if (fixed_ns > budget_ns) {
    return "can_output: the budget cannot carry status, header, commit and one cell frame";
  }
  return nullptr;
}

}  // namespace

const char* check_config(const CanOutputConfig& c) noexcept {
  if (c.bit_rate < 10'000 || c.bit_rate > 1'000'000) {
    return "can_output.bit_rate must be in [10000, 1000000]";
  }
  if (c.fd && (c.data_bit_rate < c.bit_rate || c.data_bit_rate > 8'000'000)) {
    return "can_output.data_bit_rate must be in [bit_rate, 8000000]";
  }
  if (c.cost_levels < 2 || c.cost_levels > kMaxCostLevels) {
    return "can_output.cost_levels must be in 2..14";
  }
  if (!(c.lethal_p > 0.0 && c.lethal_p <= 1.0)) {
    return "can_output.lethal_p must be in (0, 1]";
  }
  if (!(c.refresh_period_s >= c.period_s) || !(c.stale_after_s > 0.0)) {
    return "can_output.refresh_period_s must be >= period_s and stale_after_s > 0";
  }
  if (c.txqueuelen < 1 || c.txqueuelen > 100000) {
    return "can_output.txqueuelen must be in 1..100000";
  }
  if (const char* why = check_ids(c)) {
    return why;
  }
  if (const char* why = check_region(c)) {
    return why;
  }
  return check_budget(c);
}

}  // namespace terrastat::cancost

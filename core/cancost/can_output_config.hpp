#pragma once
// [can_output] of terrastat.toml: the cost-cell output's protocol parameters. Plain values;
// check_config() refuses impossible ones at start-up, and the encoder's buffers are sized
// from them once (CostEncoder::init).
#include <cstdint>

namespace terrastat::cancost {

struct CanOutputConfig {
  bool enabled = true;
  bool fd = false;                          // CAN FD 64-byte frames with bit-rate switch
  std::uint32_t bit_rate = 500'000;         // nominal bit rate, bit/s
  std::uint32_t data_bit_rate = 2'000'000;  // FD data phase, bit/s
  bool extended_ids = false;                // 29-bit identifiers
  std::uint32_t base_id = 0x600;            // status = base, header +1, cells +2, commit +3 (FD +8)
  double budget_fraction = 0.4;             // share of bus time the scheduler may use
  double period_s = 0.1;                    // one snapshot cycle
  std::uint32_t slices_per_period = 1;      // transmitter jobs per cycle sharing the budget
  double roi_ahead_m = 30.0;                // region: from -roi_behind_m to +roi_ahead_m forward
  double roi_behind_m = 0.0;
  double roi_width_m = 20.0;  // centred on the vehicle's x axis
  double roi_resolution_m = 0.4;
  double refresh_period_s = 1.0;   // every block re-sent at least this often (budget allowing)
  std::uint32_t cost_levels = 14;  // cost bins below lethal_p (2..14)
  double lethal_p = 0.8;           // P(O) at or above: lethal code
  double stale_after_s = 0.5;      // status says stale when the snapshot is older
  std::uint32_t txqueuelen = 256;  // device queue the protocol assumes (checked at open)
};

// Derived sizes.
std::int32_t roi_cells_x(const CanOutputConfig& c) noexcept;
std::int32_t roi_cells_y(const CanOutputConfig& c) noexcept;
std::uint32_t cells_per_frame(const CanOutputConfig& c) noexcept;

// nullptr when valid, else the reason, naming the key.
const char* check_config(const CanOutputConfig& c) noexcept;

}  // namespace terrastat::cancost

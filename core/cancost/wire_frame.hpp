#pragma once
// A frame as the encoder produces it. core cannot see hal::CanFrame (hal sits above core),
// so this is the same shape; hal/can/cost_transmitter converts field by field.
#include <cstdint>
#include <type_traits>

namespace terrastat::cancost {

struct WireFrame {
  std::uint32_t id = 0;   // 11- or 29-bit identifier, no flag bits
  bool extended = false;  // 29-bit identifier
  bool fd = false;        // CAN FD frame with bit-rate switch
  std::uint8_t len = 0;   // payload bytes: 8 classic; 12 or 64 FD
  std::uint8_t data[64] = {};
};
static_assert(std::is_trivially_copyable_v<WireFrame>);

}  // namespace terrastat::cancost

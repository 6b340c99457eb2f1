#pragma once
// A CAN or CAN FD frame as the codecs see it, independent of SocketCAN's struct so that
// codecs stay testable on byte buffers and on any OS.
#include <array>
#include <cstdint>
#include <type_traits>

namespace terrastat::hal {

struct CanFrame {
  std::uint32_t id = 0;   // 11-bit or 29-bit identifier, without flag bits
  bool extended = false;  // 29-bit identifier
  bool fd = false;        // CAN FD frame (payload up to 64 bytes)
  bool brs = false;       // CAN FD bit-rate switch
  std::uint8_t len = 0;   // payload length in bytes (0..8 classic, 0..64 FD)
  std::array<std::uint8_t, 64> data{};
  bool rtr = false;  // classic remote-transmission request (no payload on the bus)
};
static_assert(std::is_trivially_copyable_v<CanFrame>);

}  // namespace terrastat::hal

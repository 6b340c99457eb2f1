#pragma once
// Conversion between CanFrame and the kernel's can_frame / canfd_frame, and decoding of
// error frames. Pure functions: unit-tested on any host, even one whose kernel has no AF_CAN.
#include <linux/can.h>
#include <linux/can/error.h>

#include <cstddef>
#include <cstdint>

#include "hal/can/can_frame.hpp"
#include "hal/can/can_status.hpp"

namespace terrastat::hal {

// What an error frame (CAN_ERR_FLAG) says, from linux/can/error.h's layout.
struct CanErrorInfo {
  std::uint32_t classes = 0;           // CAN_ERR_* class bits of the identifier
  std::uint8_t arbitration_bit = 0;    // data[0], valid with CAN_ERR_LOSTARB
  std::uint8_t controller = 0;         // data[1], CAN_ERR_CRTL_*
  std::uint8_t protocol_type = 0;      // data[2], CAN_ERR_PROT_*
  std::uint8_t protocol_location = 0;  // data[3], CAN_ERR_PROT_LOC_*
  std::uint8_t transceiver = 0;        // data[4], CAN_ERR_TRX_*
  std::uint8_t tx_error_count = 0;     // data[6], valid with CAN_ERR_CNT
  std::uint8_t rx_error_count = 0;     // data[7], valid with CAN_ERR_CNT

  bool bus_off() const noexcept { return (classes & CAN_ERR_BUSOFF) != 0; }
  bool restarted() const noexcept { return (classes & CAN_ERR_RESTARTED) != 0; }
  bool counters_valid() const noexcept { return (classes & CAN_ERR_CNT) != 0; }
};

// True when len is a length a CAN FD frame can carry (0..8, 12, 16, 20, 24, 32, 48, 64).
bool is_valid_fd_length(std::uint8_t len) noexcept;

// Fills out and the number of bytes to write (CAN_MTU or CANFD_MTU). invalid_frame for an
// identifier or length out of range; fd_allowed false makes FD frames invalid.
CanIo encode_frame(const CanFrame& in, bool fd_allowed, canfd_frame& out,
                   std::size_t& wire_size) noexcept;

// Decodes nbytes read from a CAN_RAW socket. ok for a data frame, error_frame (with err
// filled) for an error frame, malformed for a size that is neither CAN_MTU nor CANFD_MTU or
// a length field out of range.
CanIo decode_frame(const canfd_frame& in, std::size_t nbytes, CanFrame& out,
                   CanErrorInfo& err) noexcept;

}  // namespace terrastat::hal

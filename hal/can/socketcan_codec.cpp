#include "hal/can/socketcan_codec.hpp"

#include <linux/can/error.h>

#include <algorithm>
#include <cstring>

namespace terrastat::hal {

bool is_valid_fd_length(std::uint8_t len) noexcept {
  if (len <= 8) {
    return true;
  }
  switch (len) {
    case 12:
    case 16:
    case 20:
    case 24:
    case 32:
    case 48:
    case 64:
      return true;
    default:
      return false;
  }
}

namespace {

bool id_in_range(const CanFrame& f) noexcept {
  return f.extended ? f.id <= CAN_EFF_MASK : f.id <= CAN_SFF_MASK;
}

bool length_in_range(const CanFrame& f) noexcept {
  if (f.fd) {
    return !f.rtr && is_valid_fd_length(f.len);
  }
  return f.len <= CAN_MAX_DLEN && !f.brs;
}

CanErrorInfo decode_error(const canfd_frame& in) noexcept {
  CanErrorInfo e;
  e.classes = in.can_id & CAN_ERR_MASK;
  e.arbitration_bit = in.data[0];
  e.controller = in.data[1];
  e.protocol_type = in.data[2];
  e.protocol_location = in.data[3];
  e.transceiver = in.data[4];
  e.tx_error_count = in.data[6];
  e.rx_error_count = in.data[7];
  return e;
}

}  // namespace

CanIo encode_frame(const CanFrame& in, bool fd_allowed, canfd_frame& out,
                   std::size_t& wire_size) noexcept {
  if (!id_in_range(in) || !length_in_range(in) || (in.fd && !fd_allowed)) {
    return CanIo::invalid_frame;
  }
  std::memset(&out, 0, sizeof(out));
  out.can_id = in.id;
  if (in.extended) {
    out.can_id |= CAN_EFF_FLAG;
  }
  if (in.rtr) {
    out.can_id |= CAN_RTR_FLAG;
  }
  out.len = in.len;
  if (in.fd) {
    out.flags = static_cast<std::uint8_t>(CANFD_FDF | (in.brs ? CANFD_BRS : 0));
  }
  if (!in.rtr) {
    std::copy_n(in.data.begin(), in.len, out.data);
  }
  wire_size = in.fd ? CANFD_MTU : CAN_MTU;
  return CanIo::ok;
}

CanIo decode_frame(const canfd_frame& in, std::size_t nbytes, CanFrame& out,
                   CanErrorInfo& err) noexcept {
  const bool fd = nbytes == CANFD_MTU;
  if (!fd && nbytes != CAN_MTU) {
    return CanIo::malformed;
  }
  if ((in.can_id & CAN_ERR_FLAG) != 0) {
    err = decode_error(in);
    return CanIo::error_frame;
  }
  if (in.len > (fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN)) {
    return CanIo::malformed;
  }
  out = CanFrame{};
  out.extended = (in.can_id & CAN_EFF_FLAG) != 0;
  out.id = in.can_id & (out.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
  out.fd = fd;
  out.brs = fd && (in.flags & CANFD_BRS) != 0;
  out.rtr = !fd && (in.can_id & CAN_RTR_FLAG) != 0;
  out.len = in.len;
  if (!out.rtr) {
    std::copy_n(in.data, in.len, out.data.begin());
  }
  return CanIo::ok;
}

}  // namespace terrastat::hal

// The codec against the kernel ABI written out by hand (linux/can.h, linux/can/error.h):
// identifiers, flag bits, byte offsets and sizes are literal numbers here, not the header's
// macros, so a wrong macro or a wrong field would show.
#include <catch2/catch.hpp>
#include <cstring>

#include "hal/can/socketcan_codec.hpp"

using terrastat::hal::CanErrorInfo;
using terrastat::hal::CanFrame;
using terrastat::hal::CanIo;

namespace {

std::uint32_t read_u32(const unsigned char* p) {
  std::uint32_t v = 0;
  std::memcpy(&v, p, 4);  // host byte order, as the kernel ABI
  return v;
}

}  // namespace

TEST_CASE("kernel frame sizes are the SocketCAN MTUs", "[can]") {
  CHECK(CAN_MTU == 16);
  CHECK(CANFD_MTU == 72);
  CHECK(sizeof(canfd_frame) == 72);
}

TEST_CASE("classic extended frame encodes to the kernel layout", "[can]") {
  CanFrame f;
  f.id = 0x18FEF100;
  f.extended = true;
  f.len = 3;
  f.data[0] = 0xAA;
  f.data[1] = 0xBB;
  f.data[2] = 0xCC;
  canfd_frame k{};
  std::memset(&k, 0xEE, sizeof(k));  // encode must clear what it does not set
  std::size_t size = 0;
  REQUIRE(encode_frame(f, false, k, size) == CanIo::ok);
  unsigned char raw[72];
  std::memcpy(raw, &k, sizeof(raw));
  CHECK(size == 16);
  CHECK(read_u32(raw) == (0x18FEF100U | 0x80000000U));  // CAN_EFF_FLAG
  CHECK(raw[4] == 3);                                   // len
  CHECK(raw[8] == 0xAA);
  CHECK(raw[9] == 0xBB);
  CHECK(raw[10] == 0xCC);
  CHECK(raw[11] == 0);
}

TEST_CASE("FD frame with bit-rate switch encodes flags and 64 bytes", "[can]") {
  CanFrame f;
  f.id = 0x123;
  f.fd = true;
  f.brs = true;
  f.len = 64;
  for (std::size_t i = 0; i < 64; ++i) {
    f.data[i] = static_cast<std::uint8_t>(i * 3);
  }
  canfd_frame k{};
  std::memset(&k, 0xEE, sizeof(k));  // encode must clear what it does not set
  std::size_t size = 0;
  REQUIRE(encode_frame(f, true, k, size) == CanIo::ok);
  unsigned char raw[72];
  std::memcpy(raw, &k, sizeof(raw));
  CHECK(size == 72);
  CHECK(read_u32(raw) == 0x123U);
  CHECK(raw[4] == 64);
  CHECK(raw[5] == (0x01 | 0x04));  // CANFD_BRS | CANFD_FDF
  CHECK(raw[8 + 63] == static_cast<unsigned char>(63 * 3));

  CanFrame back;
  CanErrorInfo err;
  REQUIRE(decode_frame(k, size, back, err) == CanIo::ok);
  CHECK(back.fd);
  CHECK(back.brs);
  CHECK(back.id == 0x123);
  CHECK_FALSE(back.extended);
  CHECK(back.len == 64);
  CHECK(back.data == f.data);
}

TEST_CASE("out-of-range frames are rejected before they reach the kernel", "[can]") {
  canfd_frame k{};
  std::memset(&k, 0xEE, sizeof(k));  // encode must clear what it does not set
  std::size_t size = 0;
  CanFrame f;
  f.id = 0x800;  // 12 bits in a standard identifier
  CHECK(encode_frame(f, true, k, size) == CanIo::invalid_frame);
  f.id = 0x7FF;
  f.len = 9;
  CHECK(encode_frame(f, true, k, size) == CanIo::invalid_frame);
  f.extended = true;
  f.id = 0x20000000;
  f.len = 8;
  CHECK(encode_frame(f, true, k, size) == CanIo::invalid_frame);
  f.id = 0x1FFFFFFF;
  CHECK(encode_frame(f, true, k, size) == CanIo::ok);
  f.fd = true;
  f.len = 13;  // not a CAN FD length: the driver would pad it to 16
  CHECK(encode_frame(f, true, k, size) == CanIo::invalid_frame);
  f.len = 12;
  CHECK(encode_frame(f, true, k, size) == CanIo::ok);
  CHECK(encode_frame(f, false, k, size) == CanIo::invalid_frame);  // classic-only socket
  f.rtr = true;
  CHECK(encode_frame(f, true, k, size) == CanIo::invalid_frame);  // FD has no remote frames
}

TEST_CASE("CAN FD lengths are exactly the DLC table", "[can]") {
  int valid = 0;
  for (int len = 0; len <= 255; ++len) {
    valid += terrastat::hal::is_valid_fd_length(static_cast<std::uint8_t>(len)) ? 1 : 0;
  }
  CHECK(valid == 16);  // one length per DLC code 0..15
}

TEST_CASE("a read that is no CAN frame is malformed", "[can]") {
  canfd_frame k{};
  CanFrame out;
  CanErrorInfo err;
  CHECK(decode_frame(k, 15, out, err) == CanIo::malformed);
  CHECK(decode_frame(k, 0, out, err) == CanIo::malformed);
  k.len = 9;  // classic frame claiming 9 bytes
  CHECK(decode_frame(k, 16, out, err) == CanIo::malformed);
}

TEST_CASE("remote frame decodes without payload", "[can]") {
  canfd_frame k{};
  k.can_id = 0x321U | 0x40000000U;  // CAN_RTR_FLAG
  k.len = 4;
  k.data[0] = 0x55;
  CanFrame out;
  CanErrorInfo err;
  REQUIRE(decode_frame(k, 16, out, err) == CanIo::ok);
  CHECK(out.rtr);
  CHECK(out.id == 0x321);
  CHECK(out.len == 4);
  CHECK(out.data[0] == 0);
}

TEST_CASE("bus-off error frame is decoded from the error classes", "[can]") {
  canfd_frame k{};
  // CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_CNT
  k.can_id = 0x20000000U | 0x4U | 0x40U | 0x200U;
  k.len = 8;
  k.data[1] = 0x20;  // CAN_ERR_CRTL_TX_PASSIVE
  k.data[6] = 255;
  k.data[7] = 7;
  CanFrame out;
  CanErrorInfo err;
  REQUIRE(decode_frame(k, 16, out, err) == CanIo::error_frame);
  CHECK(err.bus_off());
  CHECK_FALSE(err.restarted());
  CHECK(err.counters_valid());
  CHECK(err.controller == 0x20);
  CHECK(err.tx_error_count == 255);
  CHECK(err.rx_error_count == 7);
  CHECK(err.classes == (0x4U | 0x40U | 0x200U));

  k.can_id = 0x20000000U | 0x100U;  // CAN_ERR_RESTARTED
  REQUIRE(decode_frame(k, 16, out, err) == CanIo::error_frame);
  CHECK(err.restarted());
  CHECK_FALSE(err.bus_off());
}

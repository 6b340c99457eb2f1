// The SocketCAN wrapper against an independent implementation of the same wire format:
// Debian's can-utils (cansend, candump) from the host root, in the x86-64 bench VM.
#include <stdio.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <string>

#include "hal/can/socketcan.hpp"
#include "test/vm/vm_support.hpp"

using terrastat::hal::CanFrame;
using terrastat::hal::CanIo;
using terrastat::hal::CanOpenStatus;
using terrastat::hal::CanSocket;
using terrastat::test::vm::wait_readable;

namespace {

CanFrame receive_after(CanSocket& rx, const std::string& command) {
  REQUIRE(std::system(command.c_str()) == 0);
  REQUIRE(wait_readable(rx.native_handle(), 2000));
  CanFrame f;
  REQUIRE(rx.receive(f) == CanIo::ok);
  return f;
}

// Sends `f` every 100 ms until candump (started first) prints a line; returns it without
// the leading "(timestamp) ".
std::string candump_line(CanSocket& tx, const CanFrame& f) {
  FILE* dump = ::popen("timeout 20 candump -L -n 1 vcan0", "r");
  REQUIRE(dump != nullptr);
  std::string line;
  for (int i = 0; i < 100 && line.empty(); ++i) {
    REQUIRE(tx.send(f) == CanIo::ok);
    if (wait_readable(::fileno(dump), 100)) {
      char buf[512] = {};
      if (std::fgets(buf, sizeof(buf), dump) != nullptr) {
        line = buf;
      }
    }
  }
  ::pclose(dump);
  const auto space = line.find(") ");
  line = space == std::string::npos ? line : line.substr(space + 2);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) {
    line.pop_back();
  }
  return line;
}

}  // namespace

TEST_CASE("frames from cansend decode as cansend meant them", "[vm][can]") {
  CanSocket rx;
  REQUIRE(rx.open("vcan0") == CanOpenStatus::ok);
  const CanFrame ext = receive_after(rx, "cansend vcan0 18FEF100#0102030405060708");
  CHECK(ext.extended);
  CHECK_FALSE(ext.fd);
  CHECK(ext.id == 0x18FEF100);
  CHECK(ext.len == 8);
  CHECK(ext.data[0] == 0x01);
  CHECK(ext.data[7] == 0x08);

  const CanFrame rtr = receive_after(rx, "cansend vcan0 123#R");
  CHECK(rtr.rtr);
  CHECK(rtr.id == 0x123);

  std::string fd_cmd = "cansend vcan0 7A5##1";  // flags nibble 1: bit-rate switch
  for (int i = 0; i < 24; ++i) {
    static const char* hex = "0123456789ABCDEF";
    fd_cmd += hex[(i * 5) % 16];
    fd_cmd += hex[i % 16];
  }
  const CanFrame fd = receive_after(rx, fd_cmd);
  CHECK(fd.fd);
  CHECK(fd.brs);
  CHECK(fd.id == 0x7A5);
  CHECK(fd.len == 24);
  CHECK(fd.data[0] == 0x00);
  CHECK(fd.data[1] == 0x51);
  CHECK(fd.data[11] == 0x7B);
  CHECK(fd.data[23] == 0x37);
}

TEST_CASE("frames we send print in candump as we meant them", "[vm][can]") {
  CanSocket tx;
  REQUIRE(tx.open("vcan0") == CanOpenStatus::ok);
  CanFrame c;
  c.id = 0x1ABCDEF;
  c.extended = true;
  c.len = 3;
  c.data[0] = 0xDE;
  c.data[1] = 0xAD;
  c.data[2] = 0x01;
  CHECK(candump_line(tx, c) == "vcan0 01ABCDEF#DEAD01");

  CanFrame f;
  f.id = 0x42;
  f.fd = true;
  f.brs = true;
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) {
    f.data[i] = static_cast<std::uint8_t>(0x10 * i + i);
  }
  // Flags nibble 5: CANFD_BRS (1) and CANFD_FDF (4), which the encoder sets on FD frames.
  CHECK(candump_line(tx, f) == "vcan0 042##50011223344556677");
}

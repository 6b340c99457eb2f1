// hal/serial over a pseudo-terminal pair: raw mode really is raw (every byte value passes
// unchanged, no CR/LF translation, no echo), reads never block, errors come back as values.
#include <catch2/catch.hpp>

#include <termios.h>

#include <array>
#include <thread>

#include "hal/serial/serial_port.hpp"
#include "test/ins/pty_pair.hpp"
#include "test/ins/sample_stream.hpp"
#include "test/ins/serial_feed.hpp"
#include "test/support/alloc_counter.hpp"

namespace sr = terrastat::hal::serial;
using terrastat::test::PtyPair;

TEST_CASE("serial: open errors are reported, not thrown", "[ins][serial]") {
  sr::SerialPort port;
  CHECK(port.open({.device = "/nonexistent/tty", .baud = 115200}) == sr::SerialError::kOpenFailed);
  CHECK(port.last_errno() == ENOENT);
  CHECK(port.open({.device = "/dev/null", .baud = 115200}) == sr::SerialError::kNotATerminal);
  CHECK(port.open({.device = "/dev/null", .baud = 12345}) == sr::SerialError::kUnsupportedBaud);
  std::array<std::byte, 16> buf{};
  CHECK(port.read(buf).error == sr::SerialError::kNotOpen);
  CHECK(sr::describe(sr::SerialError::kHangup) == "device hung up");
}

TEST_CASE("serial: raw mode at the configured rate over a pty", "[ins][serial]") {
  PtyPair pty;
  REQUIRE(pty.ok());
  sr::SerialPort port;
  REQUIRE(port.open({.device = pty.slave_path(), .baud = 460800}) == sr::SerialError::kNone);
  termios tio{};
  REQUIRE(::tcgetattr(port.fd(), &tio) == 0);
  CHECK(::cfgetispeed(&tio) == B460800);
  CHECK((tio.c_lflag & (ICANON | ECHO | ISIG)) == 0);
  CHECK((tio.c_iflag & (ICRNL | IXON | ISTRIP)) == 0);
  CHECK((tio.c_oflag & OPOST) == 0);

  std::array<std::byte, 256> all{};
  for (std::size_t i = 0; i < all.size(); ++i) {
    all[i] = static_cast<std::byte>(i);
  }
  std::array<std::byte, 64> small{};
  const auto empty = port.read(small);
  CHECK(empty.ok());
  CHECK(empty.bytes == 0);  // nothing waiting: returns at once

  REQUIRE(pty.write_master(all) == all.size());
  std::array<std::byte, 512> got_buf{};
  std::size_t got_n = 0;
  {
    terrastat::test::AllocationScope scope;  // the read path allocates nothing
    for (int i = 0; i < 100 && got_n < all.size(); ++i) {
      port.wait_readable(10);
      const auto r = port.read(small);
      REQUIRE(r.ok());
      std::copy_n(small.begin(), r.bytes, got_buf.begin() + static_cast<std::ptrdiff_t>(got_n));
      got_n += r.bytes;
    }
    CHECK(scope.count() == 0);
  }
  const std::span<const std::byte> got(got_buf.data(), got_n);
  CHECK(std::equal(got.begin(), got.end(), all.begin(), all.end()));
  CHECK(port.stats().full_reads >= 3);  // a 64-byte buffer for 256 bytes fills up

  // Nothing echoes back to the device side.
  std::array<std::byte, 64> echo{};
  CHECK(pty.read_master(echo) == 0);
  // The writing side works as well (commands to the receiver).
  const auto w = port.write(std::as_bytes(std::span("LOG INSPVAXB ONTIME 0.05\r\n", 26)));
  CHECK(w.ok());
  CHECK(w.bytes == 26);
}

TEST_CASE("serial: encoded INSPVAX stream frames completely through the pty", "[ins][serial]") {
  PtyPair pty;
  REQUIRE(pty.ok());
  sr::SerialPort port;
  REQUIRE(port.open({.device = pty.slave_path(), .baud = 921600}) == sr::SerialError::kNone);
  const auto stream = terrastat::test::inspvax_stream(500);
  const auto r = terrastat::test::feed_through_pty(pty, port, stream);
  CHECK(r.all_delivered);
  CHECK(r.census.by_name.at("1465") == 500);
  CHECK(r.census.framer.crc_errors == 0);
}

TEST_CASE("serial: the device going away is a hangup result", "[ins][serial]") {
  PtyPair pty;
  REQUIRE(pty.ok());
  sr::SerialPort port;
  REQUIRE(port.open({.device = pty.slave_path(), .baud = 115200}) == sr::SerialError::kNone);
  pty.close_master();
  std::array<std::byte, 64> buf{};
  const auto r = port.read(buf);
  CHECK(r.error == sr::SerialError::kHangup);
  CHECK(r.sys_errno == EIO);  // EIO from read(2), or reported so when poll says POLLHUP
  CHECK(port.stats().read_errors == 1);
}

TEST_CASE("serial: read size for the rate", "[ins][serial]") {
  // 460800 baud, 8N1: 46080 B/s; a 10 ms period holds 460.8 -> 461 B, doubled for slack.
  CHECK(sr::read_size_for(460800, 10 * terrastat::kNsPerMs) == 922);
  CHECK(sr::read_size_for(9600, terrastat::kNsPerMs) == 64);
  CHECK(sr::baud_supported(115200));
  CHECK_FALSE(sr::baud_supported(115201));
}

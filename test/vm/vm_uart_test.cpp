// Bytes through a real 8250 UART in the bench VM, with the product's serial layer
// (hal/serial). QEMU connects the guest's second UART to a UDP socket on the host that
// sends to itself, so everything written comes back on the receive side after a round trip
// through the host (tools/benchvm/run.sh).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "hal/serial/serial_port.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/vm/vm_support.hpp"

using terrastat::hal::serial::SerialError;
using terrastat::hal::serial::SerialPort;
using terrastat::test::vm::read_text;

namespace {

// The guest's init names the port: ttyS1 on x86-64, a PCI 16550 (ttyS0) on arm64.
std::string uart_path() {
  const char* env = std::getenv("TERRASTAT_BENCHVM_UART_DEV");
  return env != nullptr ? env : "/dev/ttyS1";
}

void open_port(SerialPort& port) {
  const SerialError e = port.open({uart_path(), 115200});
  INFO("open " << uart_path() << ": " << describe(e) << " errno " << port.last_errno());
  REQUIRE(e == SerialError::kNone);
  REQUIRE(port.flush_input() == SerialError::kNone);
}

// Reads until `want` bytes arrived or nothing came for a second.
std::vector<std::byte> read_n(SerialPort& port, std::size_t want) {
  std::vector<std::byte> got;
  std::array<std::byte, 256> buf{};
  while (got.size() < want) {
    const auto w = port.wait_readable(1000);
    if (!w.ok() || w.bytes == 0) {
      break;
    }
    const auto r = port.read(buf);
    REQUIRE(r.ok());
    got.insert(got.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.bytes));
  }
  return got;
}

// Writes all of data, waiting a millisecond whenever the driver's buffer is full.
std::size_t write_all(SerialPort& port, const std::byte* data, std::size_t n) {
  std::size_t done = 0;
  for (int stalls = 0; done < n && stalls < 1000;) {
    const auto r = port.write({data + done, n - done});
    REQUIRE(r.ok());
    done += r.bytes;
    if (r.bytes == 0) {
      ++stalls;
      ::usleep(1000);
    }
  }
  return done;
}

}  // namespace

TEST_CASE("the UART under test is a real 8250 port", "[vm][uart]") {
  const std::string dev = uart_path();
  const std::string line = dev.substr(dev.find_last_not_of("0123456789") + 1) + ": uart:16550A";
  const std::string info = read_text("/proc/tty/driver/serial");
  INFO(info);
  CHECK(info.find(line) != std::string::npos);
}

TEST_CASE("every byte value goes out and comes back unchanged in raw mode", "[vm][uart]") {
  SerialPort port;
  open_port(port);
  std::vector<std::byte> sent;
  for (int round = 0; round < 4; ++round) {
    for (int b = 0; b < 256; ++b) {
      sent.push_back(static_cast<std::byte>(b));
    }
  }
  // Chunks of 64 bytes, each read back before the next: the UDP loop carries one datagram
  // per byte and would drop bytes past its socket buffer (a few hundred datagrams).
  std::vector<std::byte> got;
  for (std::size_t off = 0; off < sent.size(); off += 64) {
    REQUIRE(write_all(port, sent.data() + off, 64) == 64);
    const auto back = read_n(port, 64);
    got.insert(got.end(), back.begin(), back.end());
    if (back.size() != 64) {
      break;
    }
  }
  const auto diff = std::mismatch(got.begin(), got.end(), sent.begin(), sent.end());
  INFO("received " << got.size() << " of " << sent.size() << " bytes; first difference at "
                   << (diff.first - got.begin()));
  CHECK(got.size() == sent.size());
  CHECK((diff.first == got.end() && diff.second == sent.end()));
  CHECK(port.stats().bytes_written == sent.size());
  CHECK(port.stats().bytes_read == sent.size());
  CHECK(port.stats().read_errors == 0);
}

TEST_CASE("reading and writing the UART allocate nothing", "[vm][uart][alloc]") {
  SerialPort port;
  open_port(port);
  const std::array<std::byte, 16> out{std::byte{0x55}, std::byte{0xAA}, std::byte{0x0D},
                                      std::byte{0x0A}};
  std::array<std::byte, 64> in{};
  std::size_t written = 0;
  std::size_t received = 0;
  {
    const terrastat::test::AllocationScope scope;
    for (int i = 0; i < 20; ++i) {
      const auto w = port.write(out);
      written += w.ok() ? w.bytes : 0;
      if (port.wait_readable(1000).bytes == 1) {
        const auto r = port.read(in);
        received += r.ok() ? r.bytes : 0;
      }
    }
    CHECK(scope.count() == 0);
  }
  const auto rest = read_n(port, written - received);
  CHECK(written == 20 * out.size());
  CHECK(received + rest.size() == written);
}

// SocketCAN wrapper against a real kernel (bench VM): vcan0 and vcan2 are plain CAN FD and
// classic buses; vcan1 is put behind a 1 kbit/s token bucket here so its queue fills.
#include <linux/can.h>
#include <linux/can/error.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstring>

#include "hal/can/socketcan.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/vm/tbf_qdisc.hpp"
#include "test/vm/vm_support.hpp"

using terrastat::TimeNs;
using terrastat::hal::CanFilterRule;
using terrastat::hal::CanFrame;
using terrastat::hal::CanIo;
using terrastat::hal::CanOpenStatus;
using terrastat::hal::CanSocket;
using terrastat::hal::CanSocketOptions;
using terrastat::test::vm::wait_readable;

namespace {

void open_or_fail(CanSocket& s, const char* ifname, const CanSocketOptions& o = {}) {
  const CanOpenStatus st = s.open(ifname, o);
  INFO("open " << ifname << ": " << to_string(st) << " (errno " << s.last_errno() << ")");
  REQUIRE(st == CanOpenStatus::ok);
}

// Next frame within a second, or would_block.
CanIo receive_within(CanSocket& s, CanFrame& f) {
  if (!wait_readable(s.native_handle(), 1000)) {
    return CanIo::would_block;
  }
  return s.receive(f);
}

CanFrame frame(std::uint32_t id, std::uint8_t len, bool fd = false, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.len = len;
  f.fd = fd;
  f.extended = extended;
  for (std::size_t i = 0; i < len; ++i) {
    f.data[i] = static_cast<std::uint8_t>(id + i * 7U);
  }
  return f;
}

// Writes an error frame straight to the bus, as a controller driver would deliver it.
void inject_error_frame(std::uint32_t classes) {
  CanSocket raw;
  CanSocketOptions o;
  o.fd = false;
  open_or_fail(raw, "vcan0", o);
  can_frame k{};
  k.can_id = CAN_ERR_FLAG | classes;
  k.len = CAN_ERR_DLC;
  REQUIRE(::write(raw.native_handle(), &k, sizeof(k)) == static_cast<ssize_t>(sizeof(k)));
}

}  // namespace

TEST_CASE("classic and extended frames pass between two sockets on vcan0", "[vm][can]") {
  CanSocket tx;
  CanSocket rx;
  open_or_fail(tx, "vcan0");
  open_or_fail(rx, "vcan0");
  const CanFrame sent[] = {frame(0x123, 8), frame(0x18FEF100, 3, false, true), frame(0x7FF, 0)};
  for (const CanFrame& f : sent) {
    REQUIRE(tx.send(f) == CanIo::ok);
  }
  for (const CanFrame& f : sent) {
    CanFrame got;
    REQUIRE(receive_within(rx, got) == CanIo::ok);
    CHECK(got.id == f.id);
    CHECK(got.extended == f.extended);
    CHECK_FALSE(got.fd);
    CHECK(got.len == f.len);
    CHECK(std::memcmp(got.data.data(), f.data.data(), f.len) == 0);
  }
  CanFrame none;
  CHECK(rx.receive(none) == CanIo::would_block);
  CHECK(tx.counters().sent == 3);
  CHECK(rx.counters().received == 3);
}

TEST_CASE("64-byte CAN FD frames with bit-rate switch arrive intact", "[vm][can]") {
  CanSocket tx;
  CanSocket rx;
  open_or_fail(tx, "vcan0");
  open_or_fail(rx, "vcan0");
  CanFrame f = frame(0x1ABCDE, 64, true, true);
  f.brs = true;
  REQUIRE(tx.send(f) == CanIo::ok);
  CanFrame got;
  REQUIRE(receive_within(rx, got) == CanIo::ok);
  CHECK(got.fd);
  CHECK(got.brs);
  CHECK(got.extended);
  CHECK(got.id == 0x1ABCDE);
  CHECK(got.len == 64);
  CHECK(got.data == f.data);
}

TEST_CASE("a filter passes only the matching identifiers of its kind", "[vm][can]") {
  CanSocket tx;
  CanSocket rx;
  open_or_fail(tx, "vcan0");
  const CanFilterRule rules[] = {{0x100, 0x7F0, false, false}};
  CanSocketOptions o;
  o.filters = rules;
  open_or_fail(rx, "vcan0", o);
  for (const CanFrame& f : {frame(0x105, 1), frame(0x200, 1), frame(0x105, 1, false, true),
                            frame(0x10F, 2), frame(0x110, 1)}) {
    REQUIRE(tx.send(f) == CanIo::ok);
  }
  CanFrame got;
  REQUIRE(receive_within(rx, got) == CanIo::ok);
  CHECK(got.id == 0x105);
  CHECK_FALSE(got.extended);
  REQUIRE(receive_within(rx, got) == CanIo::ok);
  CHECK(got.id == 0x10F);
  CHECK(receive_within(rx, got) == CanIo::would_block);
}

TEST_CASE("own frames come back only when asked for", "[vm][can]") {
  CanSocketOptions own;
  own.receive_own = true;
  CanSocket a;
  CanSocket b;
  open_or_fail(a, "vcan0", own);
  open_or_fail(b, "vcan0");
  REQUIRE(a.send(frame(0x42, 2)) == CanIo::ok);
  REQUIRE(b.send(frame(0x43, 2)) == CanIo::ok);
  CanFrame got;
  REQUIRE(receive_within(a, got) == CanIo::ok);
  CHECK(got.id == 0x42);
  REQUIRE(receive_within(a, got) == CanIo::ok);
  CHECK(got.id == 0x43);
  REQUIRE(receive_within(b, got) == CanIo::ok);
  CHECK(got.id == 0x42);
  CHECK(receive_within(b, got) == CanIo::would_block);
}

TEST_CASE("a full device queue is reported as no_buffer, never as a block", "[vm][can]") {
  // 125 B/s, a 1600-byte bucket and a 1000-byte queue: a burst of about 22 FD frames gets
  // through, about 13 wait, the next is dropped by the qdisc and the kernel says ENOBUFS.
  REQUIRE(terrastat::test::vm::replace_root_tbf("vcan1", 125, 1600, 1000) == 0);
  CanSocket tx;
  open_or_fail(tx, "vcan1");
  const CanFrame f = frame(0x321, 64, true);
  int attempts = 0;
  CanIo last = CanIo::ok;
  while (attempts < 10000 && last == CanIo::ok) {
    last = tx.send(f);
    ++attempts;
  }
  INFO("stopped after " << attempts << " sends: " << to_string(last));
  CHECK(last == CanIo::no_buffer);
  CHECK(tx.last_errno() == ENOBUFS);
  CHECK(tx.counters().tx_no_buffer == 1);
  CHECK(tx.counters().sent == static_cast<std::uint64_t>(attempts - 1));
  CHECK(attempts > 1);  // the token bucket let the first burst through
}

TEST_CASE("bus-off from an error frame stops sending until the restart", "[vm][can]") {
  CanSocket s;
  open_or_fail(s, "vcan0");
  inject_error_frame(CAN_ERR_BUSOFF | CAN_ERR_CRTL);
  CanFrame got;
  REQUIRE(receive_within(s, got) == CanIo::error_frame);
  CHECK(s.last_error().bus_off());
  CHECK(s.bus_off());
  CHECK(s.send(frame(0x10, 1)) == CanIo::bus_off);
  CHECK(s.counters().tx_bus_off == 1);
  CHECK(s.counters().bus_off_events == 1);
  CHECK(s.counters().sent == 0);
  inject_error_frame(CAN_ERR_RESTARTED);
  REQUIRE(receive_within(s, got) == CanIo::error_frame);
  CHECK(s.last_error().restarted());
  CHECK_FALSE(s.bus_off());
  CHECK(s.send(frame(0x10, 1)) == CanIo::ok);
  CHECK(s.counters().rx_error_frames == 2);
}

TEST_CASE("sockets without error frames do not see them", "[vm][can]") {
  CanSocketOptions quiet;
  quiet.error_frames = false;
  CanSocket s;
  open_or_fail(s, "vcan0", quiet);
  inject_error_frame(CAN_ERR_BUSOFF);
  CanFrame got;
  CHECK(receive_within(s, got) == CanIo::would_block);
  CHECK_FALSE(s.bus_off());
}

TEST_CASE("interfaces that cannot serve the request are named", "[vm][can]") {
  CanSocket s;
  CHECK(s.open("nosuchcan9") == CanOpenStatus::no_such_interface);
  CHECK(s.open("vcan2") == CanOpenStatus::fd_not_supported);  // classic MTU
  CanSocketOptions classic;
  classic.fd = false;
  open_or_fail(s, "vcan2", classic);
  CHECK(s.send(frame(0x1, 12, true)) == CanIo::invalid_frame);
  CHECK(s.send(frame(0x1, 8)) == CanIo::ok);
  CHECK(s.counters().tx_invalid == 1);
}

TEST_CASE("receive times come from the kernel when asked for", "[vm][can]") {
  CanSocketOptions stamped;
  stamped.timestamps = true;
  CanSocket tx;
  CanSocket rx;
  CanSocket plain;
  open_or_fail(tx, "vcan0");
  open_or_fail(rx, "vcan0", stamped);
  open_or_fail(plain, "vcan0");
  const TimeNs before = terrastat::test::vm::realtime_now_ns();
  REQUIRE(tx.send(frame(0x77, 4)) == CanIo::ok);
  REQUIRE(wait_readable(rx.native_handle(), 1000));
  CanFrame got;
  TimeNs stamp = -1;
  REQUIRE(rx.receive(got, stamp) == CanIo::ok);
  const TimeNs after = terrastat::test::vm::realtime_now_ns();
  CHECK(got.id == 0x77);
  CHECK(stamp >= before);
  CHECK(stamp <= after);
  REQUIRE(wait_readable(plain.native_handle(), 1000));
  REQUIRE(plain.receive(got, stamp) == CanIo::ok);
  CHECK(stamp == 0);
  CHECK(rx.receive(got, stamp) == CanIo::would_block);
}

TEST_CASE("send and receive allocate nothing", "[vm][can][alloc]") {
  CanSocket tx;
  CanSocket rx;
  open_or_fail(tx, "vcan0");
  open_or_fail(rx, "vcan0");
  const CanFrame f = frame(0x55, 64, true);
  CanFrame got;
  TimeNs stamp = 0;
  int received = 0;
  const terrastat::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    if (tx.send(f) == CanIo::ok && wait_readable(rx.native_handle(), 1000) &&
        ((i & 1) != 0 ? rx.receive(got) : rx.receive(got, stamp)) == CanIo::ok) {
      ++received;
    }
  }
  CHECK(scope.count() == 0);
  CHECK(received == 100);
}

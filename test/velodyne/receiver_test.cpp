// The UDP receiver over loopback: exact-size packets from the configured source pass with
// a kernel timestamp; wrong size, wrong source port and wrong address are counted and
// dropped; poll() never blocks and allocates nothing.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <ctime>
#include <thread>
#include <vector>

#include "hal/velodyne/encoder.hpp"
#include "hal/velodyne/udp_receiver.hpp"
#include "test/support/alloc_counter.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

constexpr std::uint32_t kLoopback = 0x7F000001;

struct Sender {
  int fd;
  std::uint16_t port;
  // Bound to `source_ip` (loopback holds all of 127/8: 127.0.0.2 is a second host).
  explicit Sender(std::uint32_t source_ip = kLoopback)
      : fd(::socket(AF_INET, SOCK_DGRAM, 0)), port(0) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(source_ip);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
  }
  Sender(const Sender&) = delete;
  Sender& operator=(const Sender&) = delete;
  Sender(Sender&&) = delete;
  Sender& operator=(Sender&&) = delete;
  ~Sender() { ::close(fd); }
  void send(std::uint16_t to, const void* data, std::size_t n) const {
    sockaddr_in d{};
    d.sin_family = AF_INET;
    d.sin_port = htons(to);
    d.sin_addr.s_addr = htonl(kLoopback);
    REQUIRE(::sendto(fd, data, n, 0, reinterpret_cast<sockaddr*>(&d), sizeof d) ==
            static_cast<ssize_t>(n));
  }
};

struct Recorder final : PacketHandler {
  std::vector<TimeNs> data_times;
  std::size_t positions = 0;
  std::uint8_t first_byte = 0;
  std::array<std::size_t, 256> by_first_byte{};  // which sender's packets arrived
  void on_data(std::span<const std::uint8_t> p, TimeNs t) noexcept override {
    first_byte = p[0];
    ++by_first_byte[p[0]];
    data_times.push_back(t);
  }
  void on_position(std::span<const std::uint8_t>, TimeNs) noexcept override { ++positions; }
};

TimeNs realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

}  // namespace

TEST_CASE("loopback receiver filters by source and size and stamps in the kernel", "[velodyne]") {
  Sender sensor;
  Sender intruder;
  ReceiverConfig cfg;
  cfg.bind_ip = kLoopback;
  cfg.data_port = 0;
  cfg.position_port = 0;
  cfg.sensor_ip = kLoopback;
  cfg.sensor_data_src_port = sensor.port;
  cfg.receive_buffer_bytes = 1 << 20;
  cfg.batch = 8;
  UdpReceiver rx;
  std::string error;
  REQUIRE(rx.open(cfg, &error));
  CHECK(rx.effective_receive_buffer() >= (1 << 20));
  Recorder rec;
  rec.data_times.reserve(64);
  {
    test::AllocationScope scope;
    CHECK(rx.poll(rec) == 0);  // nothing there: returns at once
    CHECK(scope.count() == 0);
  }
  std::array<std::uint8_t, 1300> bytes{};
  bytes[0] = 0xFF;
  const TimeNs before = realtime_ns();
  for (int i = 0; i < 20; ++i) {
    sensor.send(rx.bound_data_port(), bytes.data(), kDataPacketSize);
  }
  sensor.send(rx.bound_data_port(), bytes.data(), kDataPacketSize - 1);
  sensor.send(rx.bound_data_port(), bytes.data(), kDataPacketSize + 1);
  intruder.send(rx.bound_data_port(), bytes.data(), kDataPacketSize);
  const auto pos = encode_position_packet(0, PpsStatus::kLocked, "");
  sensor.send(rx.bound_position_port(), pos.data(), pos.size());
  sensor.send(rx.bound_position_port(), pos.data(), 100);
  test::AllocationScope scope;
  for (int tries = 0; tries < 200 && rx.counters().datagrams < 25; ++tries) {
    (void)rx.poll(rec);
    if (rx.counters().datagrams < 25) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  CHECK(scope.count() == 0);
  // Loopback delivery (and so the kernel stamp) may trail sendto(): the bound is the
  // moment we had them all.
  const TimeNs after = realtime_ns();
  const ReceiverCounters& c = rx.counters();
  CHECK(c.datagrams == 25);
  CHECK(c.data_accepted == 20);
  CHECK(c.position_accepted == 1);
  CHECK(c.wrong_size == 3);
  CHECK(c.wrong_source == 1);
  CHECK(c.missing_timestamp == 0);
  CHECK(rec.first_byte == 0xFF);
  REQUIRE(rec.data_times.size() == 20);
  for (std::size_t i = 0; i < rec.data_times.size(); ++i) {
    CHECK(rec.data_times[i] >= (i == 0 ? before : rec.data_times[i - 1]));
    CHECK(rec.data_times[i] <= after);
  }
}

TEST_CASE("receiver binds to the configured interface or refuses to open", "[velodyne]") {
  ReceiverConfig cfg;
  cfg.bind_ip = kLoopback;
  cfg.data_port = 0;
  cfg.position_port = 0;
  cfg.sensor_ip = kLoopback;
  cfg.bind_interface = "lo";
  UdpReceiver rx;
  std::string error;
  REQUIRE(rx.open(cfg, &error));
  Sender sensor;
  Recorder rec;
  std::array<std::uint8_t, kDataPacketSize> bytes{};
  sensor.send(rx.bound_data_port(), bytes.data(), bytes.size());
  for (int tries = 0; tries < 200 && rx.counters().datagrams < 1; ++tries) {
    (void)rx.poll(rec);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  CHECK(rx.counters().data_accepted == 1);  // loopback traffic arrives on "lo"
  // An interface that does not exist: open fails and says which (never a silent "any").
  cfg.bind_interface = "nosuch0";
  UdpReceiver other;
  CHECK_FALSE(other.open(cfg, &error));
  CHECK(error.find("nosuch0") != std::string::npos);
  cfg.bind_interface = std::string(40, 'x');
  CHECK_FALSE(other.open(cfg, &error));
  CHECK(error.find("too long") != std::string::npos);
}

// The source-address filter on its own: two hosts on loopback, 127.0.0.1 and 127.0.0.2,
// each sending the same valid packets from any port. With sensor_ip = 127.0.0.1 only the
// first passes, the second's are dropped and counted as wrong source (not wrong size);
// with sensor_ip = 127.0.0.2 the roles swap, and with 0 (any) both pass: the control that
// the drops come from the address, not from the second socket.
TEST_CASE("receiver drops datagrams not from the sensor's address and counts them", "[velodyne]") {
  constexpr std::uint32_t kSecondHost = 0x7F000002;  // 127.0.0.2
  struct Case {
    std::uint32_t sensor_ip;
    std::uint64_t from_first;  // accepted data packets from 127.0.0.1
    std::uint64_t from_second;
  };
  for (const Case k : {Case{kLoopback, 5, 0}, Case{kSecondHost, 0, 5}, Case{0, 5, 5}}) {
    INFO("sensor_ip " << std::hex << k.sensor_ip);
    ReceiverConfig cfg;
    cfg.bind_ip = kLoopback;
    cfg.data_port = 0;
    cfg.position_port = 0;
    cfg.sensor_ip = k.sensor_ip;
    cfg.batch = 16;
    UdpReceiver rx;
    std::string error;
    REQUIRE(rx.open(cfg, &error));
    Sender first(kLoopback);
    Sender second(kSecondHost);
    Recorder rec;
    rec.data_times.reserve(16);
    std::array<std::uint8_t, kDataPacketSize> one{};
    std::array<std::uint8_t, kDataPacketSize> two{};
    one[0] = 1;  // tells the senders apart at the handler
    two[0] = 2;
    for (int i = 0; i < 5; ++i) {
      first.send(rx.bound_data_port(), one.data(), one.size());
      second.send(rx.bound_data_port(), two.data(), two.size());
    }
    test::AllocationScope scope;
    for (int tries = 0; tries < 200 && rx.counters().datagrams < 10; ++tries) {
      (void)rx.poll(rec);
      if (rx.counters().datagrams < 10) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    CHECK(scope.count() == 0);
    const ReceiverCounters& c = rx.counters();
    CHECK(c.datagrams == 10);
    CHECK(c.data_accepted == k.from_first + k.from_second);
    CHECK(rec.by_first_byte[1] == k.from_first);
    CHECK(rec.by_first_byte[2] == k.from_second);
    CHECK(c.wrong_source == 10 - k.from_first - k.from_second);
    CHECK(c.wrong_size == 0);
  }
}

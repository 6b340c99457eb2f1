#pragma once
// Linux UDP receiver for the data (2368) and position (8308) ports. Non-blocking: poll()
// drains at most one recvmmsg batch per socket and returns. Kernel receive timestamps
// (SO_TIMESTAMPNS, CLOCK_REALTIME), a configured SO_RCVBUF, and a strict filter: only the
// configured source address/port and the exact payload size pass; everything else is
// counted by cause and dropped. All buffers are sized in open(): no allocation in poll().
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/common/time.hpp"

namespace terrastat::hal::velodyne {

// On the ECU the sensor sits on its own Ethernet port: bind to that interface and that
// address, and accept only the sensor's source address, so nothing else on the vehicle
// network reaches the decoder (what is dropped is counted, wrong_source).
struct ReceiverConfig {
  std::uint32_t bind_ip = 0;  // host byte order; 0 = INADDR_ANY
  // SO_BINDTODEVICE: only datagrams that arrived on this interface ("" = any). Since Linux
  // 5.7 an unprivileged process may bind an unbound socket to a device, so this needs no
  // CAP_NET_RAW on the ECU's kernel (docs/hardening.md).
  std::string bind_interface;
  std::uint16_t data_port = 2368;  // 0 = ephemeral (tests)
  std::uint16_t position_port = 8308;
  std::uint32_t sensor_ip = 0;                 // accepted source address; 0 = any
  std::uint16_t sensor_data_src_port = 0;      // 0 = any
  std::uint16_t sensor_position_src_port = 0;  // 0 = any
  int receive_buffer_bytes = 4 << 20;
  std::uint32_t batch = 32;  // datagrams per recvmmsg call (1..256)
};

struct ReceiverCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t data_accepted = 0;
  std::uint64_t position_accepted = 0;
  std::uint64_t wrong_source = 0;
  std::uint64_t wrong_size = 0;
  std::uint64_t missing_timestamp = 0;  // accepted with the host clock instead
  std::uint64_t receive_errors = 0;     // recvmmsg failures other than EAGAIN
};

class PacketHandler {
 public:
  PacketHandler() = default;
  PacketHandler(const PacketHandler&) = default;
  PacketHandler& operator=(const PacketHandler&) = default;
  PacketHandler(PacketHandler&&) = default;
  PacketHandler& operator=(PacketHandler&&) = default;
  virtual ~PacketHandler() = default;
  virtual void on_data(std::span<const std::uint8_t> payload, TimeNs kernel_ns) noexcept = 0;
  virtual void on_position(std::span<const std::uint8_t> payload, TimeNs kernel_ns) noexcept = 0;
};

class UdpReceiver {
 public:
  UdpReceiver();
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;
  UdpReceiver(UdpReceiver&&) = delete;
  UdpReceiver& operator=(UdpReceiver&&) = delete;

  bool open(const ReceiverConfig& config, std::string* error);
  // Real-time path: never blocks; returns the number of packets handed to the handler.
  std::size_t poll(PacketHandler& handler) noexcept;
  [[nodiscard]] std::uint16_t bound_data_port() const noexcept;
  [[nodiscard]] std::uint16_t bound_position_port() const noexcept;
  [[nodiscard]] int effective_receive_buffer() const noexcept;
  [[nodiscard]] const ReceiverCounters& counters() const noexcept { return counters_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  ReceiverCounters counters_{};
};

}  // namespace terrastat::hal::velodyne

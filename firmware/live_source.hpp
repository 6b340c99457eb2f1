#pragma once
// The live sources: the Velodyne UDP receiver (hal/velodyne UdpReceiver: non-blocking
// recvmmsg, kernel CLOCK_REALTIME receive stamps, which the lidar stage converts to GPS in
// pipeline/clock_domains.hpp) and the NovAtel serial port (hal/serial SerialPort:
// non-blocking raw reads into the framer → gate → pose ring).
//
// Clock: the INS source turns each accepted pose (its GPS time, and the host monotonic
// time of the read that delivered it) into an observation of hal/ins GpsHostClock, whose
// estimate (the smallest host − GPS offset over a recent window: the transport delay
// bounds it from above) is the run's monotonic ↔ GPS mapping; PPS edges, when a line is
// set (set_pps), pin it while fresh. Until the first pose the mapping is the host's CLOCK_REALTIME
// (assumed GPS-disciplined, e.g. chrony), and the lidar's top-of-hour stamps are resolved against
// the kernel receive stamp, which needs the host's UTC within 30 minutes.
//
// open() is start-up (allocates the read buffer, opens sockets and the device, validates
// the configuration; nullptr-free error strings). poll() never allocates or blocks and is
// bounded per job (kMaxBatchesPerJob receive batches, kMaxReadsPerJob serial reads).
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/firmware_config.hpp"
#include "firmware/input_source.hpp"
#include "hal/gpio/gpio_line.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/serial/serial_port.hpp"
#include "hal/velodyne/udp_receiver.hpp"

namespace terrastat::firmware {

struct LiveLidarCounters {
  std::uint64_t polls = 0;
  std::uint64_t batch_limit = 0;  // jobs that left datagrams for the next job
};

class LiveLidarSource final : public LidarSource, private hal::velodyne::PacketHandler {
 public:
  static constexpr int kMaxBatchesPerJob = 8;
  // Binds both sockets to [lidar] address (and interface, SO_BINDTODEVICE, when set) and
  // accepts only datagrams from [lidar] sensor_address (when not 0.0.0.0); the receiver
  // counts what it drops by cause (wrong source, wrong size). False with the reason in
  // *error (bad address or port, missing interface, socket refused).
  bool open(const config::LiveInputConfig& c, std::string* error);
  std::size_t poll(pipeline::GpsNs now, pipeline::Pipeline& p) noexcept override;

  [[nodiscard]] const hal::velodyne::UdpReceiver& receiver() const noexcept { return rx_; }
  // The receive buffer asked for each socket, and what the kernel granted (SO_RCVBUF is
  // capped at net.core.rmem_max without CAP_NET_ADMIN; docs/hardening.md), in bytes of
  // payload budget (the kernel reports twice what it grants, for its own overhead).
  [[nodiscard]] int receive_buffer_asked() const noexcept { return asked_rcvbuf_; }
  [[nodiscard]] int receive_buffer_granted() const noexcept {
    return rx_.effective_receive_buffer() / 2;
  }
  [[nodiscard]] const LiveLidarCounters& counters() const noexcept { return counters_; }

 private:
  void on_data(std::span<const std::uint8_t> payload, TimeNs kernel_ns) noexcept override;
  void on_position(std::span<const std::uint8_t> payload, TimeNs kernel_ns) noexcept override;

  hal::velodyne::UdpReceiver rx_;
  int asked_rcvbuf_ = 0;
  pipeline::Pipeline* p_ = nullptr;  // set for the duration of poll()
  LiveLidarCounters counters_;
};

struct LiveInsCounters {
  std::uint64_t polls = 0;
  std::uint64_t hangups = 0;      // the device went away (reads fail until it returns)
  std::uint64_t read_errors = 0;  // other read failures
  std::uint64_t read_limit = 0;   // jobs that left bytes for the next job
};

class LiveInsSource final : public InsSource {
 public:
  static constexpr int kMaxReadsPerJob = 4;
  // Opens the device raw at the configured baud; the read buffer holds twice one INS
  // period's bytes at that rate. False with the reason in *error (missing device, not a
  // tty, unsupported baud).
  bool open(const config::LiveInputConfig& c, TimeNs ins_period_ns, std::string* error);
  std::size_t poll(pipeline::GpsNs now, pipeline::Pipeline& p) noexcept override;
  // Single word written by the INS task, read by every task (relaxed: any recent value
  // is a valid mapping).
  [[nodiscard]] std::optional<TimeNs> gps_minus_mono(pipeline::MonoNs now) const noexcept override;

  // Start-up: a PPS line (rising edges, gpio_roles.hpp) whose edges poll() reads, at most
  // kMaxPpsEdgesPerJob per job, into the clock (GpsHostClock::observe_pps). Null: none.
  static constexpr int kMaxPpsEdgesPerJob = 4;
  void set_pps(hal::GpioInput* pps) noexcept { pps_ = pps; }

  [[nodiscard]] const hal::serial::SerialPort& port() const noexcept { return port_; }
  [[nodiscard]] const hal::ins::ClockMappingStats& clock() const noexcept { return clock_.stats(); }
  [[nodiscard]] const LiveInsCounters& counters() const noexcept { return counters_; }

 private:
  hal::serial::SerialPort port_;
  std::vector<std::byte> buf_;
  hal::ins::GpsHostClock clock_;
  hal::GpioInput* pps_ = nullptr;
  std::uint64_t poses_seen_ = 0;
  std::atomic<TimeNs> gps_minus_mono_{0};
  std::atomic<bool> mapped_{false};
  LiveInsCounters counters_;
};

}  // namespace terrastat::firmware

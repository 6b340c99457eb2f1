// The HIL rig's feeders (hil_rig.hpp): the INS frames with their faults into the INS
// line, the capture's datagrams to loopback UDP (straight, through a lossy network, or a
// flood from another host), paced on the data's clock.
#include "test/vm/hil_rig.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <sstream>
#include <thread>

#include "core/cancost/bus_time.hpp"
#include "core/common/crc.hpp"
#include "hal/can/socketcan.hpp"
#include "hal/ins/novatel_protocol.hpp"
#include "hal/replay/replay_feed.hpp"
#include "hal/serial/serial_port.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "hal/velodyne/pcap_reader.hpp"
#include "hal/velodyne/replayer.hpp"
#include "pipeline/clock_domains.hpp"
#include "test/vm/can_record_process.hpp"
#include "test/vm/vm_support.hpp"

#include "test/vm/hil_rig_detail.hpp"

namespace terrastat::test::hil {

using detail::selected_feed;
using detail::sleep_until_mono;
using vm::monotonic_now_ns;

FeedTimes feed_times() {
  const auto& f = selected_feed();
  FeedTimes t;
  const auto gps = [](TimeNs rt) {
    return pipeline::gps_from_realtime(pipeline::RealtimeNs{rt}, pipeline::kDefaultLeapSeconds).ns;
  };
  t.first_pcap_gps = gps(f.datagrams().front().capture_realtime_ns);
  t.last_pcap_gps = gps(f.datagrams().back().capture_realtime_ns);
  t.first_ins_gps = f.ins_frames().front().t_gps_ns;
  t.last_ins_gps = f.ins_frames().back().t_gps_ns;
  return t;
}

namespace {
// One INS frame with the faults switched on now applied to it (bad status, corruption).
struct FaultDraws {
  std::mt19937_64 rng{12};  // fixed: the same draws every run
  std::uniform_real_distribution<double> u{0.0, 1.0};
  std::uniform_int_distribution<int> flip{1, 255};
};
void apply_faults(std::vector<std::byte>& own, InsFaults& faults, InsFed& n, FaultDraws& d) {
  // INS status: the first body word of INSPVAX (long header), the CRC over the rest.
  constexpr std::size_t kBody = hal::novatel::kLongHeaderBytes;
  if (faults.bad.load() &&
      own.size() == kBody + hal::novatel::kInsPvaXBody + hal::novatel::kCrcBytes) {
    std::memcpy(own.data() + kBody, &faults.bad_status, sizeof faults.bad_status);
    const std::uint32_t crc = crc32_novatel(std::span<const std::byte>(own.data(), own.size() - 4));
    std::memcpy(own.data() + own.size() - 4, &crc, sizeof crc);
    ++n.frames_bad_status;
  }
  if (faults.corrupt.load()) {
    bool corrupted = false;
    for (std::byte& b : own) {
      if (d.u(d.rng) < faults.corrupt_fraction) {
        b ^= static_cast<std::byte>(d.flip(d.rng));
        ++n.bytes_corrupted;
        corrupted = true;
      }
    }
    n.frames_corrupted += corrupted ? 1U : 0U;
  }
}
}  // namespace

void feed_ins(const std::string& device, TimeNs t0_mono, std::atomic<bool>& stop, InsFaults* faults,
              InsFed* fed) {
  InsFed local;
  InsFed& n = fed != nullptr ? *fed : local;
  FaultDraws draws;
  std::vector<std::byte> own;
  hal::serial::SerialPort port;
  // 115200 baud: the guest's 8250 (1.8432 MHz clock) goes no faster; 50 INSPVAX/s of
  // 158 bytes take 69 % of it.
  if (port.open({device, 115200}) != hal::serial::SerialError::kNone) {
    return;  // the run's checks then fail on the missing poses
  }
  const auto frames = selected_feed().ins_frames();
  for (const auto& f : frames) {
    if (stop.load()) {
      break;
    }
    const TimeNs due = t0_mono + (f.t_gps_ns - frames[0].t_gps_ns);
    sleep_until_mono(due);
    n.last_frame_mono.store(due);
    n.max_late_ns.store(std::max(n.max_late_ns.load(), monotonic_now_ns() - due));
    if (faults != nullptr && faults->silent.load()) {
      ++n.frames_silenced;
      continue;
    }
    const auto src = selected_feed().ins_bytes(f);
    own.assign(src.begin(), src.end());
    if (faults != nullptr) {
      apply_faults(own, *faults, n, draws);
    }
    ++n.frames_sent;
    n.bytes_sent += own.size();
    std::span<const std::byte> bytes(own);
    const TimeNs give_up = monotonic_now_ns() + kNsPerS;
    while (!bytes.empty() && monotonic_now_ns() < give_up) {
      const hal::serial::IoResult r = port.write(bytes);
      bytes = bytes.subspan(r.bytes);
      if (r.bytes == 0) {
        std::this_thread::sleep_for(std::chrono::microseconds(500));
      }
    }
  }
  // Let the UART drain before the port closes.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

void feed_lidar(std::uint16_t data_port, std::uint16_t position_port, TimeNs t0_mono,
                FeedTimes& times, std::uint64_t max_datagrams) {
  sleep_until_mono(t0_mono + (times.first_pcap_gps - times.first_ins_gps));
  hal::velodyne::ReplayConfig rc;
  rc.capture_path = drive().pcap;
  rc.data_port = data_port;
  rc.position_port = position_port;
  rc.speed = 1.0;
  rc.max_datagrams = max_datagrams;
  hal::velodyne::ReplayStats st;
  std::string err;
  times.lidar_start_realtime = realtime_ns();
  if (!hal::velodyne::replay_capture(rc, &st, &err)) {
    std::fprintf(stderr, "hil: replayer: %s\n", err.c_str());  // off the main thread: no CHECK
  }
}

void feed_lidar_through(std::uint16_t data_port, std::uint16_t position_port, TimeNs t0_mono,
                        FeedTimes& times, const hal::velodyne::ReplayConfig& net,
                        hal::velodyne::ReplayStats* sent) {
  sleep_until_mono(t0_mono + (times.first_pcap_gps - times.first_ins_gps));
  hal::velodyne::ReplayConfig rc = net;
  rc.capture_path = drive().pcap;
  rc.data_port = data_port;
  rc.position_port = position_port;
  rc.speed = 1.0;
  std::string err;
  times.lidar_start_realtime = realtime_ns();
  if (!hal::velodyne::replay_capture(rc, sent, &err)) {
    std::fprintf(stderr, "hil: replayer: %s\n", err.c_str());  // off the main thread: no CHECK
  }
}

namespace {

// The capture's data datagrams, read once (re-reading it over the guest's 9p root costs
// more than sending them), and the span of their capture times. Empty on failure (said).
struct FloodData {
  std::vector<std::vector<std::uint8_t>> datagrams;
  TimeNs first = -1;
  TimeNs last = 0;
};

FloodData load_flood_data() {
  FloodData f;
  hal::velodyne::PcapReader reader;
  std::string err;
  if (!reader.open(drive().pcap, &err)) {
    std::fprintf(stderr, "hil: flood: %s\n", err.c_str());
    return f;
  }
  hal::velodyne::UdpDatagram d;
  while (reader.next(d)) {
    if (d.dst_port == hal::velodyne::kDataPort) {
      f.datagrams.emplace_back(d.payload.begin(), d.payload.end());
      f.first = f.first < 0 ? d.capture_time_ns : f.first;
      f.last = d.capture_time_ns;
    }
  }
  if (f.datagrams.size() < 2 || f.last <= f.first) {
    std::fprintf(stderr, "hil: flood: no data datagrams in the capture\n");
    f.datagrams.clear();
  }
  return f;
}

// A UDP socket bound to source_ip:source_port (0: ephemeral); -1 on failure (said).
int flood_socket(std::uint32_t source_ip, std::uint16_t source_port) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in src{};
  src.sin_family = AF_INET;
  src.sin_port = htons(source_port);
  src.sin_addr.s_addr = htonl(source_ip);
  if (fd < 0 || bind(fd, reinterpret_cast<const sockaddr*>(&src), sizeof src) != 0) {
    std::fprintf(stderr, "hil: flood: bind: %s\n", std::strerror(errno));
    if (fd >= 0) {
      close(fd);
    }
    return -1;
  }
  return fd;
}

}  // namespace

void flood_lidar(std::uint16_t data_port, std::uint32_t source_ip, std::uint16_t source_port,
                 double speed, std::atomic<bool>& stop, std::atomic<std::uint64_t>* sent) {
  FloodData data = load_flood_data();  // not const: iovec takes non-const bases
  const int fd = data.datagrams.empty() ? -1 : flood_socket(source_ip, source_port);
  if (fd < 0) {
    return;
  }
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(data_port);
  dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // Sent in bursts every 5 ms, as many as are due (sendmmsg): a wake-up per datagram at
  // 7.5 kHz is more than the emulated guest's timer and scheduler keep up with.
  const std::size_t count = data.datagrams.size();
  const double per_ns =
      speed * static_cast<double>(count - 1) / static_cast<double>(data.last - data.first);
  constexpr std::size_t kBurst = 256;
  std::array<mmsghdr, kBurst> msgs{};
  std::array<iovec, kBurst> iov{};
  const TimeNs start = monotonic_now_ns();
  std::uint64_t done = 0;
  std::size_t next = 0;
  while (!stop.load()) {
    sleep_until_mono(monotonic_now_ns() + 5 * kNsPerMs);
    const auto due =
        static_cast<std::uint64_t>(per_ns * static_cast<double>(monotonic_now_ns() - start));
    // Behind by more than a burst (the harness preempted): the rest is skipped, no pile-up.
    std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(due - done, kBurst));
    done = std::max(done, due - n);
    for (std::size_t k = 0; k < n; ++k) {
      auto& p = data.datagrams[next++ % count];
      iov[k] = {p.data(), p.size()};
      msgs[k] = {};
      msgs[k].msg_hdr.msg_name = &dst;
      msgs[k].msg_hdr.msg_namelen = sizeof dst;
      msgs[k].msg_hdr.msg_iov = &iov[k];
      msgs[k].msg_hdr.msg_iovlen = 1;
    }
    const int sent_now = n == 0 ? 0 : sendmmsg(fd, msgs.data(), static_cast<unsigned>(n), 0);
    if (sent_now > 0) {
      sent->fetch_add(static_cast<std::uint64_t>(sent_now));
    }
    done += n;
  }
  close(fd);
}

}  // namespace terrastat::test::hil

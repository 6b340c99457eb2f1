#include "hal/velodyne/replayer.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "hal/velodyne/packet_format.hpp"
#include "hal/velodyne/pcap_reader.hpp"

namespace terrastat::hal::velodyne {
namespace {

TimeNs monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleep_until(TimeNs t) {
  timespec ts{static_cast<time_t>(t / kNsPerS), static_cast<long>(t % kNsPerS)};
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

struct Socket {
  int fd = -1;
  Socket() = default;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  Socket(Socket&&) = delete;
  Socket& operator=(Socket&&) = delete;
  ~Socket() {
    if (fd >= 0) {
      ::close(fd);
    }
  }
};

}  // namespace

bool replay_capture(const ReplayConfig& config, ReplayStats* stats, std::string* error) {
  PcapReader reader;
  if (!reader.open(config.capture_path, error)) {
    return false;
  }
  Socket sock;
  sock.fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in src{};
  src.sin_family = AF_INET;
  src.sin_port = htons(config.source_port);
  if (sock.fd < 0 || ::bind(sock.fd, reinterpret_cast<const sockaddr*>(&src), sizeof src) != 0) {
    *error = std::string("replay socket: ") + std::strerror(errno);
    return false;
  }
  *stats = {};
  UdpDatagram d;
  TimeNs first_capture = 0;
  TimeNs last_capture = 0;
  const TimeNs wall_start = monotonic_ns();
  while (reader.next(d)) {
    if (config.max_datagrams != 0 &&
        stats->sent_data + stats->sent_position >= config.max_datagrams) {
      break;
    }
    const bool data = d.dst_port == kDataPort;
    if (!data && d.dst_port != kPositionPort) {
      ++stats->skipped;
      continue;
    }
    if (first_capture == 0) {
      first_capture = d.capture_time_ns;
    }
    last_capture = d.capture_time_ns;
    if (config.speed > 0.0) {
      const double offset = static_cast<double>(d.capture_time_ns - first_capture) / config.speed;
      sleep_until(wall_start + static_cast<TimeNs>(offset));
    }
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_port = htons(data ? config.data_port : config.position_port);
    dst.sin_addr.s_addr = htonl(config.dest_ip);
    const ssize_t n = ::sendto(sock.fd, d.payload.data(), d.payload.size(), 0,
                               reinterpret_cast<const sockaddr*>(&dst), sizeof dst);
    if (n != static_cast<ssize_t>(d.payload.size())) {
      ++stats->send_errors;
      continue;
    }
    ++(data ? stats->sent_data : stats->sent_position);
  }
  stats->wall_seconds = to_seconds(monotonic_ns() - wall_start);
  stats->capture_seconds = to_seconds(last_capture - first_capture);
  return true;
}

}  // namespace terrastat::hal::velodyne

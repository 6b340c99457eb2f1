#include "hal/velodyne/replayer.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <random>
#include <span>
#include <vector>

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

bool faults_ok(const ReplayConfig& c) {
  const auto prob_ok = [](double p) { return p >= 0.0 && p <= 1.0; };
  return prob_ok(c.loss) && prob_ok(c.reorder) && prob_ok(c.duplicate) &&
         c.loss + c.reorder + c.duplicate <= 1.0;
}

// The sending end: datagrams to the configured address, the data ones through the faults.
class Sender {
 public:
  Sender(const ReplayConfig& c, int fd, ReplayStats& stats)
      : c_(c), fd_(fd), stats_(stats), rng_(c.fault_seed) {}

  void position(std::span<const std::uint8_t> payload) {
    ++(send(payload, c_.position_port) ? stats_.sent_position : stats_.send_errors);
  }

  void data(std::span<const std::uint8_t> payload) {
    const double u = draw_(rng_);
    if (u < c_.loss) {
      ++stats_.lost;
      return;
    }
    if (u < c_.loss + c_.reorder && held_.empty()) {
      held_.assign(payload.begin(), payload.end());
      ++stats_.reordered;
      return;
    }
    const bool twice = u >= c_.loss + c_.reorder && u < c_.loss + c_.reorder + c_.duplicate;
    one(payload);
    if (twice) {
      one(payload);
      ++stats_.duplicated;
    }
    flush();
  }

  // A held datagram goes out after its successor, or last when the capture ends behind it.
  void flush() {
    if (!held_.empty()) {
      one(held_);
      held_.clear();
    }
  }

 private:
  void one(std::span<const std::uint8_t> payload) {
    ++(send(payload, c_.data_port) ? stats_.sent_data : stats_.send_errors);
  }
  bool send(std::span<const std::uint8_t> payload, std::uint16_t port) const {
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_port = htons(port);
    dst.sin_addr.s_addr = htonl(c_.dest_ip);
    const ssize_t n = ::sendto(fd_, payload.data(), payload.size(), 0,
                               reinterpret_cast<const sockaddr*>(&dst), sizeof dst);
    return n == static_cast<ssize_t>(payload.size());
  }

  const ReplayConfig& c_;
  int fd_;
  ReplayStats& stats_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> draw_{0.0, 1.0};
  std::vector<std::uint8_t> held_;
};

}  // namespace

bool replay_capture(const ReplayConfig& config, ReplayStats* stats, std::string* error) {
  if (!faults_ok(config)) {
    *error = "replay faults: loss, reorder and duplicate must be in [0, 1] and sum to at most 1";
    return false;
  }
  PcapReader reader;
  if (!reader.open(config.capture_path, error)) {
    return false;
  }
  Socket sock;
  sock.fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in src{};
  src.sin_family = AF_INET;
  src.sin_port = htons(config.source_port);
  src.sin_addr.s_addr = htonl(config.source_ip);
  if (sock.fd < 0 || ::bind(sock.fd, reinterpret_cast<const sockaddr*>(&src), sizeof src) != 0) {
    *error = std::string("replay socket: ") + std::strerror(errno);
    return false;
  }
  *stats = {};
  Sender sender(config, sock.fd, *stats);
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
    if (data) {
      sender.data(d.payload);
    } else {
      sender.position(d.payload);
    }
  }
  sender.flush();
  stats->wall_seconds = to_seconds(monotonic_ns() - wall_start);
  stats->capture_seconds = to_seconds(last_capture - first_capture);
  return true;
}

}  // namespace terrastat::hal::velodyne

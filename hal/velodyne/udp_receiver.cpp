#include "hal/velodyne/udp_receiver.hpp"

#include <arpa/inet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <vector>

#include "hal/velodyne/packet_format.hpp"

namespace terrastat::hal::velodyne {
namespace {

constexpr std::size_t kSlotBytes = 2048;  // larger than either payload: oversize is visible
constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(timespec));

int open_socket(std::uint32_t ip, std::uint16_t port, const std::string& device, int rcvbuf,
                std::string* error) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    *error = std::string("socket: ") + std::strerror(errno);
    return -1;
  }
  if (!device.empty() && ::setsockopt(fd, SOL_SOCKET, SO_BINDTODEVICE, device.c_str(),
                                      static_cast<socklen_t>(device.size())) != 0) {
    *error = "cannot bind to interface " + device + ": " + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  const int one = 1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(ip);
  if (::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) != 0 ||
      ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf) != 0 ||
      ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    *error = std::string("socket setup: ") + std::strerror(errno);
    ::close(fd);
    return -1;
  }
  return fd;
}

std::uint16_t bound_port(int fd) {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  if (fd < 0 || ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    return 0;
  }
  return ntohs(addr.sin_port);
}

TimeNs kernel_time(msghdr& h, bool& found) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      found = true;
      return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
    }
  }
  found = false;
  timespec now{};
  ::clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<TimeNs>(now.tv_sec) * kNsPerS + now.tv_nsec;
}

}  // namespace

struct UdpReceiver::Impl {
  ReceiverConfig config;
  int fds[2] = {-1, -1};  // data, position
  std::vector<std::uint8_t> buffers;
  std::vector<std::uint8_t> control;
  std::vector<sockaddr_in> sources;
  std::vector<iovec> iovs;
  std::vector<mmsghdr> msgs;
  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  Impl(Impl&&) = delete;
  Impl& operator=(Impl&&) = delete;
  ~Impl() {
    for (int fd : fds) {
      if (fd >= 0) {
        ::close(fd);
      }
    }
  }
  void reset_headers() noexcept {
    for (std::size_t i = 0; i < msgs.size(); ++i) {
      iovs[i] = {buffers.data() + i * kSlotBytes, kSlotBytes};
      msghdr& h = msgs[i].msg_hdr;
      h.msg_name = &sources[i];
      h.msg_namelen = sizeof(sockaddr_in);
      h.msg_iov = &iovs[i];
      h.msg_iovlen = 1;
      h.msg_control = control.data() + i * kControlBytes;
      h.msg_controllen = kControlBytes;
      h.msg_flags = 0;
    }
  }
};

UdpReceiver::UdpReceiver() : impl_(std::make_unique<Impl>()) {}
UdpReceiver::~UdpReceiver() = default;

bool UdpReceiver::open(const ReceiverConfig& config, std::string* error) {
  if (config.batch < 1 || config.batch > 256 || config.receive_buffer_bytes <= 0) {
    *error = "receiver: batch must be 1..256 and the receive buffer positive";
    return false;
  }
  impl_ = std::make_unique<Impl>();
  impl_->config = config;
  if (config.bind_interface.size() >= IFNAMSIZ) {
    *error = "receiver: interface name too long: " + config.bind_interface;
    return false;
  }
  impl_->fds[0] = open_socket(config.bind_ip, config.data_port, config.bind_interface,
                              config.receive_buffer_bytes, error);
  if (impl_->fds[0] < 0) {
    return false;
  }
  impl_->fds[1] = open_socket(config.bind_ip, config.position_port, config.bind_interface,
                              config.receive_buffer_bytes, error);
  if (impl_->fds[1] < 0) {
    return false;
  }
  const std::size_t n = config.batch;
  impl_->buffers.assign(n * kSlotBytes, 0);
  impl_->control.assign(n * kControlBytes, 0);
  impl_->sources.assign(n, sockaddr_in{});
  impl_->iovs.assign(n, iovec{});
  impl_->msgs.assign(n, mmsghdr{});
  counters_ = {};
  return true;
}

std::size_t UdpReceiver::poll(PacketHandler& handler) noexcept {
  std::size_t handed = 0;
  const ReceiverConfig& cfg = impl_->config;
  for (int s = 0; s < 2; ++s) {
    if (impl_->fds[s] < 0) {
      continue;
    }
    impl_->reset_headers();
    const int got = ::recvmmsg(impl_->fds[s], impl_->msgs.data(),
                               static_cast<unsigned>(impl_->msgs.size()), MSG_DONTWAIT, nullptr);
    if (got < 0) {
      counters_.receive_errors += (errno == EAGAIN || errno == EWOULDBLOCK) ? 0U : 1U;
      continue;
    }
    const std::size_t expected = s == 0 ? kDataPacketSize : kPositionPacketSize;
    const std::uint16_t want_port =
        s == 0 ? cfg.sensor_data_src_port : cfg.sensor_position_src_port;
    for (int i = 0; i < got; ++i) {
      mmsghdr& m = impl_->msgs[static_cast<std::size_t>(i)];
      const sockaddr_in& src = impl_->sources[static_cast<std::size_t>(i)];
      ++counters_.datagrams;
      if ((cfg.sensor_ip != 0 && ntohl(src.sin_addr.s_addr) != cfg.sensor_ip) ||
          (want_port != 0 && ntohs(src.sin_port) != want_port)) {
        ++counters_.wrong_source;
        continue;
      }
      if (m.msg_len != expected || (m.msg_hdr.msg_flags & MSG_TRUNC) != 0) {
        ++counters_.wrong_size;
        continue;
      }
      bool stamped = false;
      const TimeNs t = kernel_time(m.msg_hdr, stamped);
      counters_.missing_timestamp += stamped ? 0U : 1U;
      const std::span<const std::uint8_t> payload(
          impl_->buffers.data() + static_cast<std::size_t>(i) * kSlotBytes, expected);
      if (s == 0) {
        ++counters_.data_accepted;
        handler.on_data(payload, t);
      } else {
        ++counters_.position_accepted;
        handler.on_position(payload, t);
      }
      ++handed;
    }
  }
  return handed;
}

std::uint16_t UdpReceiver::bound_data_port() const noexcept { return bound_port(impl_->fds[0]); }
std::uint16_t UdpReceiver::bound_position_port() const noexcept {
  return bound_port(impl_->fds[1]);
}

int UdpReceiver::effective_receive_buffer() const noexcept {
  int v = 0;
  socklen_t len = sizeof v;
  if (impl_->fds[0] < 0 || ::getsockopt(impl_->fds[0], SOL_SOCKET, SO_RCVBUF, &v, &len) != 0) {
    return 0;
  }
  return v;
}

}  // namespace terrastat::hal::velodyne

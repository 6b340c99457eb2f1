#include "hal/can/socketcan.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <utility>

namespace terrastat::hal {

namespace {

can_filter to_kernel_filter(const CanFilterRule& r) noexcept {
  can_filter f{};
  if (r.extended) {
    f.can_id = (r.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
    f.can_mask = (r.mask & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    f.can_id = r.id & CAN_SFF_MASK;
    f.can_mask = (r.mask & CAN_SFF_MASK) | CAN_EFF_FLAG;
  }
  if (r.invert) {
    f.can_id |= CAN_INV_FILTER;
  }
  return f;
}

template <typename T>
bool set_option(int fd, int level, int name, const T& value) noexcept {
  return ::setsockopt(fd, level, name, &value, sizeof(value)) == 0;
}

bool set_filters(int fd, std::span<const CanFilterRule> rules) noexcept {
  std::array<can_filter, CanSocket::max_filters> kernel{};
  for (std::size_t i = 0; i < rules.size(); ++i) {
    kernel[i] = to_kernel_filter(rules[i]);
  }
  const auto bytes = static_cast<socklen_t>(rules.size() * sizeof(can_filter));
  return ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kernel.data(), bytes) == 0;
}

CanOpenStatus status_from_errno(int err) noexcept {
  switch (err) {
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT:
      return CanOpenStatus::not_supported;
    case ENODEV:
    case ENXIO:
      return CanOpenStatus::no_such_interface;
    case EPERM:
    case EACCES:
      return CanOpenStatus::permission_denied;
    default:
      return CanOpenStatus::os_error;
  }
}

}  // namespace

CanSocket::~CanSocket() { close(); }

CanSocket::CanSocket(CanSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      fd_enabled_(other.fd_enabled_),
      bus_off_(other.bus_off_),
      last_errno_(other.last_errno_),
      last_error_(other.last_error_),
      counters_(other.counters_) {}

CanSocket& CanSocket::operator=(CanSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    fd_enabled_ = other.fd_enabled_;
    bus_off_ = other.bus_off_;
    last_errno_ = other.last_errno_;
    last_error_ = other.last_error_;
    counters_ = other.counters_;
  }
  return *this;
}

void CanSocket::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

CanOpenStatus CanSocket::fail_open(CanOpenStatus status) noexcept {
  last_errno_ = errno;
  close();
  return status == CanOpenStatus::os_error ? status_from_errno(last_errno_) : status;
}

CanOpenStatus CanSocket::open(const char* ifname, const CanSocketOptions& options) noexcept {
  close();
  *this = CanSocket{};
  if (ifname == nullptr || std::strlen(ifname) >= IFNAMSIZ || ifname[0] == '\0') {
    return CanOpenStatus::name_too_long;
  }
  if (options.filters.size() > max_filters) {
    return CanOpenStatus::too_many_filters;
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    return fail_open(CanOpenStatus::os_error);
  }
  return configure(ifname, options);
}

CanOpenStatus CanSocket::configure(const char* ifname, const CanSocketOptions& options) noexcept {
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, ifname, IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) {
    return fail_open(CanOpenStatus::os_error);
  }
  const int ifindex = ifr.ifr_ifindex;
  if (options.fd) {
    if (::ioctl(fd_, SIOCGIFMTU, &ifr) != 0) {
      return fail_open(CanOpenStatus::os_error);
    }
    if (ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
      return fail_open(CanOpenStatus::fd_not_supported);
    }
    if (!set_option(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1)) {
      return fail_open(CanOpenStatus::fd_not_supported);
    }
  }
  const can_err_mask_t err_mask = options.error_frames ? CAN_ERR_MASK : 0U;
  const bool ok =
      set_option(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, options.receive_own ? 1 : 0) &&
      set_option(fd_, SOL_CAN_RAW, CAN_RAW_LOOPBACK, options.loopback ? 1 : 0) &&
      set_option(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, err_mask) &&
      (options.filters.empty() || set_filters(fd_, options.filters)) &&
      (options.send_buffer_bytes <= 0 ||
       set_option(fd_, SOL_SOCKET, SO_SNDBUF, options.send_buffer_bytes)) &&
      (!options.timestamps || set_option(fd_, SOL_SOCKET, SO_TIMESTAMPNS, 1)) &&
      (!options.count_drops || set_option(fd_, SOL_SOCKET, SO_RXQ_OVFL, 1)) &&
      (options.receive_buffer_bytes <= 0 ||
       set_option(fd_, SOL_SOCKET, SO_RCVBUFFORCE, options.receive_buffer_bytes) ||
       set_option(fd_, SOL_SOCKET, SO_RCVBUF, options.receive_buffer_bytes));
  if (!ok) {
    return fail_open(CanOpenStatus::os_error);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    return fail_open(CanOpenStatus::os_error);
  }
  fd_enabled_ = options.fd;
  return CanOpenStatus::ok;
}

CanIo CanSocket::send(const CanFrame& frame) noexcept {
  if (fd_ < 0) {
    return CanIo::not_open;
  }
  if (bus_off_) {
    ++counters_.tx_bus_off;
    return CanIo::bus_off;
  }
  canfd_frame kf{};
  std::size_t size = 0;
  if (encode_frame(frame, fd_enabled_, kf, size) != CanIo::ok) {
    ++counters_.tx_invalid;
    return CanIo::invalid_frame;
  }
  const ssize_t n = ::write(fd_, &kf, size);
  if (n == static_cast<ssize_t>(size)) {
    ++counters_.sent;
    return CanIo::ok;
  }
  last_errno_ = n < 0 ? errno : EIO;
  switch (last_errno_) {
    case EAGAIN:
      ++counters_.tx_would_block;
      return CanIo::would_block;
    case ENOBUFS:
      ++counters_.tx_no_buffer;
      return CanIo::no_buffer;
    case ENETDOWN:
      ++counters_.tx_link_down;
      return CanIo::link_down;
    case EINVAL:
      ++counters_.tx_invalid;
      return CanIo::invalid_frame;
    default:
      ++counters_.tx_os_error;
      return CanIo::os_error;
  }
}

CanIo CanSocket::note_error_frame() noexcept {
  ++counters_.rx_error_frames;
  if (last_error_.bus_off() && !bus_off_) {
    bus_off_ = true;
    ++counters_.bus_off_events;
  }
  if (last_error_.restarted()) {
    bus_off_ = false;
  }
  return CanIo::error_frame;
}

CanIo CanSocket::finish_receive(const canfd_frame& kf, ssize_t n, CanFrame& frame) noexcept {
  if (n < 0) {
    last_errno_ = errno;
    if (last_errno_ == EAGAIN) {
      return CanIo::would_block;
    }
    ++counters_.rx_os_error;
    return last_errno_ == ENETDOWN ? CanIo::link_down : CanIo::os_error;
  }
  const CanIo r = decode_frame(kf, static_cast<std::size_t>(n), frame, last_error_);
  if (r == CanIo::error_frame) {
    return note_error_frame();
  }
  if (r != CanIo::ok) {
    ++counters_.rx_malformed;
    return r;
  }
  ++counters_.received;
  return CanIo::ok;
}

CanIo CanSocket::receive(CanFrame& frame) noexcept {
  if (fd_ < 0) {
    return CanIo::not_open;
  }
  canfd_frame kf{};
  return finish_receive(kf, ::read(fd_, &kf, sizeof(kf)), frame);
}

CanIo CanSocket::receive(CanFrame& frame, TimeNs& kernel_rx_realtime_ns) noexcept {
  CanRxMeta meta;
  const CanIo r = receive(frame, meta);
  kernel_rx_realtime_ns = meta.kernel_rx_realtime_ns;
  return r;
}

CanIo CanSocket::receive(CanFrame& frame, CanRxMeta& meta) noexcept {
  meta = CanRxMeta{};
  if (fd_ < 0) {
    return CanIo::not_open;
  }
  canfd_frame kf{};
  iovec iov{&kf, sizeof(kf)};
  alignas(cmsghdr)
      std::array<unsigned char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
          control{};
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control.data();
  msg.msg_controllen = control.size();
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); n >= 0 && c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      meta.kernel_rx_realtime_ns = static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
    } else if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
      std::memcpy(&meta.drops_total, CMSG_DATA(c), sizeof(meta.drops_total));
      meta.has_drops = true;
    }
  }
  return finish_receive(kf, n, frame);
}

int CanSocket::receive_buffer_granted() const noexcept {
  if (fd_ < 0) {
    return -1;
  }
  int v = 0;
  socklen_t len = sizeof v;
  return ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &v, &len) == 0 ? v : -1;
}

}  // namespace terrastat::hal

#include "test/vm/tbf_qdisc.hpp"

#include <linux/netlink.h>
#include <linux/pkt_sched.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace terrastat::test::vm {

namespace {

struct Request {
  nlmsghdr header;
  tcmsg tc;
  alignas(NLMSG_ALIGNTO) unsigned char attributes[256];
};

rtattr* add_attribute(Request& r, unsigned short type, const void* data, std::size_t len) {
  const std::size_t offset = NLMSG_ALIGN(r.header.nlmsg_len);
  auto* attr = reinterpret_cast<rtattr*>(reinterpret_cast<unsigned char*>(&r) + offset);
  attr->rta_type = type;
  attr->rta_len = static_cast<unsigned short>(RTA_LENGTH(len));
  if (len > 0) {
    std::memcpy(reinterpret_cast<unsigned char*>(attr) + RTA_LENGTH(0), data, len);
  }
  r.header.nlmsg_len = static_cast<std::uint32_t>(offset + RTA_ALIGN(attr->rta_len));
  return attr;
}

int talk(Request& r) {
  const int fd = ::socket(AF_NETLINK, SOCK_RAW | SOCK_CLOEXEC, NETLINK_ROUTE);
  if (fd < 0) {
    return -errno;
  }
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  int result = 0;
  if (::sendto(fd, &r, r.header.nlmsg_len, 0, reinterpret_cast<const sockaddr*>(&kernel),
               sizeof(kernel)) < 0) {
    result = -errno;
  } else {
    alignas(nlmsghdr) unsigned char reply[1024];
    const ssize_t n = ::recv(fd, reply, sizeof(reply), 0);
    nlmsghdr h{};
    nlmsgerr e{};
    if (n >= static_cast<ssize_t>(NLMSG_LENGTH(sizeof(nlmsgerr)))) {
      std::memcpy(&h, reply, sizeof(h));
      std::memcpy(&e, reply + NLMSG_HDRLEN, sizeof(e));
    }
    if (h.nlmsg_type != NLMSG_ERROR) {
      result = n < 0 ? -errno : -EPROTO;
    } else {
      result = e.error;
    }
  }
  ::close(fd);
  return result;
}

}  // namespace

int replace_root_tbf(const char* ifname, std::uint32_t rate_bytes_per_s, std::uint32_t burst_bytes,
                     std::uint32_t limit_bytes) {
  const unsigned ifindex = ::if_nametoindex(ifname);
  if (ifindex == 0) {
    return -errno;
  }
  Request r{};
  r.header.nlmsg_len = NLMSG_LENGTH(sizeof(tcmsg));
  r.header.nlmsg_type = RTM_NEWQDISC;
  r.header.nlmsg_flags = NLM_F_REQUEST | NLM_F_ACK | NLM_F_CREATE | NLM_F_REPLACE;
  r.tc.tcm_family = AF_UNSPEC;
  r.tc.tcm_ifindex = static_cast<int>(ifindex);
  r.tc.tcm_parent = TC_H_ROOT;
  add_attribute(r, TCA_KIND, "tbf", 4);

  tc_tbf_qopt q{};
  q.rate.rate = rate_bytes_per_s;
  q.rate.linklayer = TC_LINKLAYER_ETHERNET;  // a set link layer needs no rate table
  q.limit = limit_bytes;
  rtattr* options = add_attribute(r, TCA_OPTIONS, nullptr, 0);
  add_attribute(r, TCA_TBF_PARMS, &q, sizeof(q));
  add_attribute(r, TCA_TBF_BURST, &burst_bytes, sizeof(burst_bytes));
  options->rta_len =
      static_cast<unsigned short>(reinterpret_cast<unsigned char*>(&r) + r.header.nlmsg_len -
                                  reinterpret_cast<unsigned char*>(options));
  return talk(r);
}

}  // namespace terrastat::test::vm

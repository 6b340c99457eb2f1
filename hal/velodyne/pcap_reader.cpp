#include "hal/velodyne/pcap_reader.hpp"

#include <pcap/pcap.h>

#include <array>
#include <optional>

namespace terrastat::hal::velodyne {
namespace {

constexpr int kLinkEthernet = 1;  // DLT_EN10MB
constexpr int kLinkRaw = 12;      // DLT_RAW (some platforms: 14)
constexpr int kLinkRawAlt = 14;
constexpr int kLinkLinuxSll = 113;  // DLT_LINUX_SLL
constexpr int kLinkIpv4 = 228;      // DLT_IPV4

std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8U) | p[1]);
}
std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24U) | (static_cast<std::uint32_t>(p[1]) << 16U) |
         (static_cast<std::uint32_t>(p[2]) << 8U) | p[3];
}

// Offset of the IPv4 header inside a link-layer frame, or nullopt when it is not IPv4.
std::optional<std::size_t> ipv4_offset(int link, std::span<const std::uint8_t> f) {
  if (link == kLinkRaw || link == kLinkRawAlt || link == kLinkIpv4) {
    return 0;
  }
  std::size_t type_at = 0;
  if (link == kLinkEthernet) {
    type_at = 12;
  } else if (link == kLinkLinuxSll) {
    type_at = 14;
  } else {
    return std::nullopt;
  }
  for (int tags = 0; tags < 2 && type_at + 2 <= f.size(); ++tags) {  // up to QinQ
    const std::uint16_t type = be16(f.data() + type_at);
    if (type == 0x0800)
      return type_at + 2;
    if (type != 0x8100 && type != 0x88A8)
      return std::nullopt;
    type_at += 4;
  }
  return std::nullopt;
}

}  // namespace

struct PcapReader::Impl {
  pcap_t* handle = nullptr;
  int link = 0;
  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  Impl(Impl&&) = delete;
  Impl& operator=(Impl&&) = delete;
  ~Impl() {
    if (handle != nullptr)
      pcap_close(handle);
  }
};

PcapReader::PcapReader() : impl_(std::make_unique<Impl>()) {}
PcapReader::~PcapReader() = default;

bool PcapReader::open(const std::string& path, std::string* error) {
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  // pcap_open_offline reads both pcap and pcapng.
  impl_->handle =
      pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err.data());
  if (impl_->handle == nullptr) {
    *error = std::string("pcap: ") + err.data();
    return false;
  }
  impl_->link = pcap_datalink(impl_->handle);
  return true;
}

bool PcapReader::next(UdpDatagram& out) {
  if (impl_->handle == nullptr)
    return false;
  for (;;) {
    pcap_pkthdr* hdr = nullptr;
    const u_char* data = nullptr;
    const int rc = pcap_next_ex(impl_->handle, &hdr, &data);
    if (rc == PCAP_ERROR_BREAK)
      return false;
    if (rc < 0) {
      error_ = pcap_geterr(impl_->handle);
      return false;
    }
    if (rc == 0)
      continue;
    ++counters_.records;
    const std::span<const std::uint8_t> frame(data, hdr->caplen);
    const auto ip = ipv4_offset(impl_->link, frame);
    if (!ip || *ip + 20 > frame.size() || (frame[*ip] >> 4U) != 4 || frame[*ip + 9] != 17) {
      ++counters_.not_ipv4_udp;
      continue;
    }
    const std::size_t ihl = static_cast<std::size_t>(frame[*ip] & 0x0FU) * 4U;
    const std::uint16_t frag = be16(frame.data() + *ip + 6);
    if ((frag & 0x3FFFU) != 0) {  // more-fragments flag or non-zero offset
      ++counters_.fragments;
      continue;
    }
    const std::size_t udp = *ip + ihl;
    if (ihl < 20 || udp + 8 > frame.size()) {
      ++counters_.truncated;
      continue;
    }
    const std::size_t udp_len = be16(frame.data() + udp + 4);
    if (udp_len < 8 || udp + udp_len > frame.size()) {
      ++counters_.truncated;
      continue;
    }
    out.capture_time_ns = static_cast<TimeNs>(hdr->ts.tv_sec) * kNsPerS +
                          static_cast<TimeNs>(hdr->ts.tv_usec);  // nanosecond precision
    out.src_ip = be32(frame.data() + *ip + 12);
    out.dst_ip = be32(frame.data() + *ip + 16);
    out.src_port = be16(frame.data() + udp);
    out.dst_port = be16(frame.data() + udp + 2);
    out.payload = frame.subspan(udp + 8, udp_len - 8);
    ++counters_.udp;
    return true;
  }
}

}  // namespace terrastat::hal::velodyne

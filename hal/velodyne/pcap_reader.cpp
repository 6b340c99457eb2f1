#include "hal/velodyne/pcap_reader.hpp"

#include <pcap/pcap.h>
#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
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
    if (type == 0x0800) {
      return type_at + 2;
    }
    if (type != 0x8100 && type != 0x88A8) {
      return std::nullopt;
    }
    type_at += 4;
  }
  return std::nullopt;
}

// A gzip-compressed capture (.pcap.gz, .pcapng.gz) is decompressed as libpcap reads it:
// zlib's gzread behind a stdio stream (glibc fopencookie), handed to pcap_fopen_offline.
// Nothing is written to disk and memory stays one zlib window. A damaged or cut gzip
// stream is reported as such (libpcap alone would call it a truncated capture), and the
// decompressed size is bounded so that a "gzip bomb" ends with an error, not a full disk
// of work for its reader.
constexpr std::uint64_t kMaxGzipOutputBytes = std::uint64_t{64} << 30U;  // 64 GiB

struct GzipStream {
  gzFile gz = nullptr;
  std::uint64_t out_bytes = 0;
  std::string error;  // set on a zlib error or the size bound; read after EOF
};

ssize_t gz_read(void* cookie, char* buf, size_t size) {
  auto* g = static_cast<GzipStream*>(cookie);
  const unsigned ask = size > (1U << 30U) ? (1U << 30U) : static_cast<unsigned>(size);
  const int n = gzread(g->gz, buf, ask);
  if (n < 0) {
    int code = 0;
    g->error = std::string("gzip: ") + gzerror(g->gz, &code);
    errno = EIO;
    return -1;
  }
  if (n == 0) {
    // gzread returns 0 at the end of the data, and also when the compressed stream was cut
    // (Z_BUF_ERROR "unexpected end of file"): only gzerror tells them apart.
    int code = 0;
    const char* msg = gzerror(g->gz, &code);
    if (code != Z_OK && code != Z_STREAM_END) {
      g->error = std::string("gzip: ") + msg;
    }
  }
  g->out_bytes += static_cast<std::uint64_t>(n);
  if (g->out_bytes > kMaxGzipOutputBytes) {
    g->error = "gzip: decompresses to more than 64 GiB";
    errno = EFBIG;
    return -1;
  }
  return n;
}

int gz_close(void* cookie) {
  auto* g = static_cast<GzipStream*>(cookie);
  const int rc = g->gz != nullptr ? gzclose_r(g->gz) : Z_OK;
  g->gz = nullptr;
  return rc == Z_OK ? 0 : EOF;
}

// True when the file starts with the gzip magic (1f 8b); the name is not trusted.
bool is_gzip(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return false;
  }
  std::array<unsigned char, 2> magic{};
  const bool gz = std::fread(magic.data(), 1, 2, f) == 2 && magic[0] == 0x1FU && magic[1] == 0x8BU;
  (void)std::fclose(f);
  return gz;
}

}  // namespace

struct PcapReader::Impl {
  pcap_t* handle = nullptr;
  int link = 0;
  std::unique_ptr<GzipStream> gzip;  // set for a compressed capture; outlives `handle`
  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  Impl(Impl&&) = delete;
  Impl& operator=(Impl&&) = delete;
  ~Impl() {
    if (handle != nullptr) {
      pcap_close(handle);
    }
  }
};

PcapReader::PcapReader() : impl_(std::make_unique<Impl>()) {}
PcapReader::~PcapReader() = default;

bool PcapReader::open(const std::string& path, std::string* error) {
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  if (is_gzip(path)) {
    return open_gzip(path, error);
  }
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

bool PcapReader::open_gzip(const std::string& path, std::string* error) {
  auto g = std::make_unique<GzipStream>();
  g->gz = gzopen(path.c_str(), "rb");
  if (g->gz == nullptr) {
    *error = "gzip: cannot open " + path + ": " + std::strerror(errno);
    return false;
  }
  std::FILE* f =
      fopencookie(g.get(), "rb", cookie_io_functions_t{gz_read, nullptr, nullptr, gz_close});
  if (f == nullptr) {
    (void)gzclose_r(g->gz);
    *error = "gzip: cannot open a stream for " + path;
    return false;
  }
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  impl_->handle =
      pcap_fopen_offline_with_tstamp_precision(f, PCAP_TSTAMP_PRECISION_NANO, err.data());
  if (impl_->handle == nullptr) {
    *error = std::string("pcap (gzip-compressed): ") +
             (g->error.empty() ? std::string(err.data()) : g->error);
    (void)std::fclose(f);  // not owned by libpcap when the open failed
    return false;
  }
  impl_->gzip = std::move(g);
  impl_->link = pcap_datalink(impl_->handle);
  return true;
}

bool PcapReader::next(UdpDatagram& out) {
  if (impl_->handle == nullptr) {
    return false;
  }
  for (;;) {
    pcap_pkthdr* hdr = nullptr;
    const u_char* data = nullptr;
    const int rc = pcap_next_ex(impl_->handle, &hdr, &data);
    // A damaged or cut gzip stream looks to libpcap like a clean end or a short read:
    // the stream's own error comes first.
    if (rc < 0 && impl_->gzip && !impl_->gzip->error.empty()) {
      error_ = impl_->gzip->error;
      return false;
    }
    if (rc == PCAP_ERROR_BREAK) {
      return false;
    }
    if (rc < 0) {
      error_ = pcap_geterr(impl_->handle);
      return false;
    }
    if (rc == 0) {
      continue;
    }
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

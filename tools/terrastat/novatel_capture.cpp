#include "tools/terrastat/novatel_capture.hpp"

#include <pcap/pcap.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <optional>

namespace terrastat::cli {

namespace {

std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8U) | p[1]);
}
std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24U) | (static_cast<std::uint32_t>(p[1]) << 16U) |
         (static_cast<std::uint32_t>(p[2]) << 8U) | p[3];
}

// Where IPv4 starts in a link-layer frame (Ethernet with one 802.1Q tag, Linux SLL, raw).
std::optional<std::size_t> ipv4_at(int linktype, const std::uint8_t* p, std::size_t n) {
  if (linktype == DLT_RAW) {
    return 0;
  }
  std::size_t off = 0;
  std::uint16_t type = 0;
  if (linktype == DLT_EN10MB && n >= 14) {
    type = be16(p + 12);
    off = 14;
    if (type == 0x8100 && n >= 18) {
      type = be16(p + 16);
      off = 18;
    }
  } else if (linktype == DLT_LINUX_SLL && n >= 16) {
    type = be16(p + 14);
    off = 16;
  }
  return type == 0x0800 ? std::optional(off) : std::nullopt;
}

struct Tcp {
  bool started = false;
  std::uint32_t next = 0;
};

void append(CaptureStream& out, const std::uint8_t* p, std::size_t n) {
  const auto* b = reinterpret_cast<const std::byte*>(p);
  out.bytes.insert(out.bytes.end(), b, b + n);
  ++out.payload_packets;
}

// In-order TCP payload: old bytes (retransmissions) dropped, a jump ahead counted as a gap.
void add_tcp(CaptureStream& out, Tcp& st, const std::uint8_t* tcp, std::size_t n) {
  const std::size_t hl = static_cast<std::size_t>(tcp[12] >> 4U) * 4;
  if (hl < 20 || hl > n) {
    return;
  }
  const std::uint32_t seq = be32(tcp + 4);
  const bool syn = (tcp[13] & 0x02U) != 0;
  const std::size_t len = n - hl;
  if (!st.started) {
    st.started = true;
    st.next = seq + (syn ? 1U : 0U);
  }
  if (len == 0) {
    return;
  }
  const auto ahead = static_cast<std::int32_t>(seq - st.next);
  std::size_t skip = 0;
  if (ahead < 0) {
    skip = static_cast<std::size_t>(-static_cast<std::int64_t>(ahead));
    out.retransmitted_bytes += std::min(skip, len);
    if (skip >= len) {
      return;
    }
  } else if (ahead > 0) {
    ++out.gaps;
  }
  append(out, tcp + hl + skip, len - skip);
  st.next = seq + static_cast<std::uint32_t>(len);
}

void add_record(CaptureStream& out, Tcp& st, int linktype, const std::uint8_t* p, std::size_t n,
                std::uint16_t port) {
  const auto ip = ipv4_at(linktype, p, n);
  if (!ip || n < *ip + 20) {
    return;
  }
  const std::uint8_t* iph = p + *ip;
  const std::size_t ihl = static_cast<std::size_t>(iph[0] & 0x0FU) * 4;
  const std::size_t total = std::min<std::size_t>(be16(iph + 2), n - *ip);
  const bool fragment = (be16(iph + 6) & 0x3FFFU) != 0;
  if (ihl < 20 || total < ihl + 8 || fragment) {
    return;
  }
  const std::uint8_t* l4 = iph + ihl;
  const std::size_t l4n = total - ihl;
  if (iph[9] == 6 && be16(l4) == port) {
    add_tcp(out, st, l4, l4n);
  } else if (iph[9] == 17 && (be16(l4) == port || be16(l4 + 2) == port)) {
    append(out, l4 + 8, l4n - 8);
  }
}

}  // namespace

bool looks_like_pcap(const std::vector<std::byte>& b) {
  if (b.size() < 4) {
    return false;
  }
  const auto m = (static_cast<std::uint32_t>(b[0]) << 24U) |
                 (static_cast<std::uint32_t>(b[1]) << 16U) |
                 (static_cast<std::uint32_t>(b[2]) << 8U) | static_cast<std::uint32_t>(b[3]);
  return m == 0xA1B2C3D4U || m == 0xD4C3B2A1U || m == 0xA1B23C4DU || m == 0x4D3CB2A1U ||
         m == 0x0A0D0D0AU;
}

bool looks_like_gzip(const std::vector<std::byte>& b) {
  return b.size() >= 2 && b[0] == std::byte{0x1F} && b[1] == std::byte{0x8B};
}

std::string gunzip(const std::vector<std::byte>& in, std::uint64_t max_bytes,
                   std::vector<std::byte>& out) {
  z_stream z{};
  // 15 + 32: zlib or gzip header, detected.
  if (inflateInit2(&z, 15 + 32) != Z_OK) {
    return "gzip: cannot initialise zlib";
  }
  const std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&z, &inflateEnd);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(in.data()));  // NOLINT: zlib's API
  z.avail_in = static_cast<uInt>(in.size());
  std::array<std::byte, 65536> chunk{};
  out.clear();
  int rc = Z_OK;
  // Bounded: every pass consumes input or produces output, and output is capped.
  while (true) {
    z.next_out = reinterpret_cast<Bytef*>(chunk.data());
    z.avail_out = static_cast<uInt>(chunk.size());
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END) {
      return std::string("gzip: ") + (z.msg != nullptr ? z.msg : "damaged stream");
    }
    const std::size_t got = chunk.size() - z.avail_out;
    if (out.size() + got > max_bytes) {
      return "gzip: decompresses to more than " + std::to_string(max_bytes) + " bytes";
    }
    out.insert(out.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(got));
    if (rc == Z_STREAM_END) {
      if (z.avail_in == 0) {
        return {};
      }
      if (inflateReset(&z) != Z_OK) {  // another gzip member follows
        return "gzip: cannot continue after a member";
      }
    } else if (z.avail_in == 0 && got == 0) {
      return "gzip: the stream is cut short";
    }
  }
}

std::string capture_payload(std::vector<std::byte> raw, std::uint16_t port, std::uint64_t max_bytes,
                            CaptureStream& out) {
  if (looks_like_gzip(raw)) {
    std::vector<std::byte> plain;
    if (auto err = gunzip(raw, max_bytes, plain); !err.empty()) {
      return err;
    }
    raw = std::move(plain);
  }
  if (!looks_like_pcap(raw)) {
    return "not a packet capture";
  }
  std::unique_ptr<FILE, int (*)(FILE*)> mem(fmemopen(raw.data(), raw.size(), "rb"), &std::fclose);
  if (!mem) {
    return "cannot read the capture from memory";
  }
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  pcap_t* pc = pcap_fopen_offline(mem.get(), err.data());
  if (pc == nullptr) {
    return std::string("pcap: ") + err.data();
  }
  const std::unique_ptr<pcap_t, void (*)(pcap_t*)> pcap(pc, &pcap_close);
  (void)mem.release();  // pcap_close closes it
  Tcp st;
  const int linktype = pcap_datalink(pc);
  pcap_pkthdr* hdr = nullptr;
  const std::uint8_t* data = nullptr;
  int rc = 0;
  while ((rc = pcap_next_ex(pc, &hdr, &data)) == 1) {
    ++out.packets;
    add_record(out, st, linktype, data, hdr->caplen, port);
  }
  if (rc == PCAP_ERROR) {
    return std::string("pcap: ") + pcap_geterr(pc);
  }
  return {};
}

}  // namespace terrastat::cli

#include "test/ins/pcap_stream.hpp"

#include <pcap/pcap.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

namespace terrastat::test {
namespace {

std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8U) | p[1]);
}
std::uint32_t be32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24U) | (static_cast<std::uint32_t>(p[1]) << 16U) |
         (static_cast<std::uint32_t>(p[2]) << 8U) | p[3];
}

// Offset of the IPv4 header inside a link-layer frame, if it carries IPv4.
std::optional<std::size_t> ipv4_offset(int linktype, const std::uint8_t* p, std::size_t n) {
  std::size_t off = 0;
  std::uint16_t ethertype = 0;
  if (linktype == DLT_EN10MB) {
    if (n < 14) {
      return std::nullopt;
    }
    ethertype = be16(p + 12);
    off = 14;
    if (ethertype == 0x8100 && n >= 18) {
      ethertype = be16(p + 16);
      off = 18;
    }
  } else if (linktype == DLT_LINUX_SLL) {
    if (n < 16) {
      return std::nullopt;
    }
    ethertype = be16(p + 14);
    off = 16;
  } else if (linktype == DLT_RAW) {
    return 0;
  } else {
    return std::nullopt;
  }
  return ethertype == 0x0800 ? std::optional<std::size_t>(off) : std::nullopt;
}

struct TcpState {
  bool started = false;
  std::uint32_t next_seq = 0;
};

void append(PcapStream& out, const std::uint8_t* p, std::size_t n) {
  const auto* b = reinterpret_cast<const std::byte*>(p);
  out.bytes.insert(out.bytes.end(), b, b + n);
  ++out.payload_packets;
}

void add_tcp(PcapStream& out, TcpState& st, const std::uint8_t* tcp, std::size_t n) {
  const std::size_t hl = static_cast<std::size_t>(tcp[12] >> 4U) * 4;
  if (hl < 20 || hl > n) {
    return;
  }
  const std::uint32_t seq = be32(tcp + 4);
  const bool syn = (tcp[13] & 0x02U) != 0;
  const std::size_t len = n - hl;
  if (!st.started) {
    st.started = true;
    st.next_seq = seq + (syn ? 1U : 0U);
  }
  if (len == 0) {
    return;
  }
  const auto ahead = static_cast<std::int32_t>(seq - st.next_seq);
  std::size_t skip = 0;
  if (ahead < 0) {  // old data: keep only what extends the stream
    skip = static_cast<std::size_t>(-static_cast<std::int64_t>(ahead));
    out.retransmitted_bytes += std::min(skip, len);
    if (skip >= len) {
      return;
    }
  } else if (ahead > 0) {
    ++out.gaps;
  }
  append(out, tcp + hl + skip, len - skip);
  st.next_seq = seq + static_cast<std::uint32_t>(len);
}

void add_packet(PcapStream& out, TcpState& st, int linktype, const std::uint8_t* p, std::size_t n,
                std::uint16_t port) {
  const auto ip = ipv4_offset(linktype, p, n);
  if (!ip || n < *ip + 20) {
    return;
  }
  const std::uint8_t* iph = p + *ip;
  const std::size_t ihl = static_cast<std::size_t>(iph[0] & 0x0FU) * 4;
  const std::size_t total = std::min<std::size_t>(be16(iph + 2), n - *ip);
  if (ihl < 20 || total < ihl + 8) {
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

// The classic captures ship gzip'ed; decompress with the system gzip rather than add zlib.
std::vector<char> gunzip(const std::filesystem::path& path) {
  const std::string cmd = "gzip -dc '" + path.string() + "'";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) {
    throw std::runtime_error("cannot run gzip for " + path.string());
  }
  std::vector<char> out;
  std::array<char, 65536> chunk{};
  std::size_t n = 0;
  while ((n = std::fread(chunk.data(), 1, chunk.size(), pipe)) > 0) {
    out.insert(out.end(), chunk.data(), chunk.data() + n);
  }
  if (pclose(pipe) != 0 || out.empty()) {
    throw std::runtime_error("gzip failed for " + path.string());
  }
  return out;
}

}  // namespace

PcapStream pcap_payload(const std::filesystem::path& path, std::uint16_t port) {
  std::array<char, PCAP_ERRBUF_SIZE> err{};
  pcap_t* pc = nullptr;
  std::vector<char> unzipped;
  FILE* mem = nullptr;
  if (path.extension() == ".gz") {
    unzipped = gunzip(path);
    mem = fmemopen(unzipped.data(), unzipped.size(), "rb");
    if (mem == nullptr) {
      throw std::runtime_error("fmemopen failed for " + path.string());
    }
    pc = pcap_fopen_offline(mem, err.data());  // pcap_close() closes the FILE*
  } else {
    pc = pcap_open_offline(path.c_str(), err.data());
  }
  if (pc == nullptr) {
    throw std::runtime_error(std::string("pcap: ") + err.data());
  }
  PcapStream out;
  TcpState st;
  const int linktype = pcap_datalink(pc);
  pcap_pkthdr* hdr = nullptr;
  const std::uint8_t* data = nullptr;
  while (pcap_next_ex(pc, &hdr, &data) == 1) {
    ++out.packets;
    add_packet(out, st, linktype, data, hdr->caplen, port);
  }
  pcap_close(pc);
  return out;
}

std::vector<std::byte> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("cannot open " + path.string());
  }
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(chars.size());
  std::memcpy(out.data(), chars.data(), chars.size());
  return out;
}

}  // namespace terrastat::test

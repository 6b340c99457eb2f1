#pragma once
// Reads UDP datagrams out of pcap and pcapng captures through libpcap (replay, tools,
// tests; not a real-time path). A gzip-compressed capture (.pcap.gz, .pcapng.gz; recognised
// by its magic bytes, not its name) is decompressed while it is read (zlib), never to disk;
// a damaged or cut gzip stream is an error naming gzip, decompressed output is bounded
// (64 GiB). Ethernet (with 802.1Q tags), Linux cooked (SLL) and raw
// IPv4 link types; IPv4 fragments and non-UDP frames are skipped and counted.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/common/time.hpp"

namespace terrastat::hal::velodyne {

struct UdpDatagram {
  TimeNs capture_time_ns = 0;  // pcap record time (host clock of the capturing machine)
  std::uint32_t src_ip = 0;    // host byte order
  std::uint32_t dst_ip = 0;
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::span<const std::uint8_t> payload;  // valid until the next call to next()
};

struct PcapCounters {
  std::uint64_t records = 0;
  std::uint64_t udp = 0;
  std::uint64_t not_ipv4_udp = 0;
  std::uint64_t fragments = 0;
  std::uint64_t truncated = 0;
};

class PcapReader {
 public:
  PcapReader();
  ~PcapReader();
  PcapReader(const PcapReader&) = delete;
  PcapReader& operator=(const PcapReader&) = delete;
  PcapReader(PcapReader&&) = delete;
  PcapReader& operator=(PcapReader&&) = delete;

  bool open(const std::string& path, std::string* error);
  // Next UDP datagram; false at end of file (or on a read error, see error()).
  bool next(UdpDatagram& out);
  [[nodiscard]] const PcapCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  bool open_gzip(const std::string& path, std::string* error);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  PcapCounters counters_{};
  std::string error_;
};

}  // namespace terrastat::hal::velodyne

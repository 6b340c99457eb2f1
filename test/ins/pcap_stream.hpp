#pragma once
// Test helpers: the byte stream a serial port would have delivered, rebuilt from a capture
// of NovAtel's TCP (or UDP) output with libpcap, and whole-file reads.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace terrastat::test {

struct PcapStream {
  std::vector<std::byte> bytes;  // payload in sequence order, retransmissions removed
  std::uint64_t packets = 0;
  std::uint64_t payload_packets = 0;
  std::uint64_t retransmitted_bytes = 0;
  std::uint64_t gaps = 0;  // TCP segments that left a hole in the sequence space
};

// Reassembles the payload sent from `source_port` (NovAtel ICOM: 3001 for TCP; for UDP
// the destination port 3001 is accepted too). `.gz` captures are read through `gzip -dc`.
PcapStream pcap_payload(const std::filesystem::path& path, std::uint16_t port = 3001);

std::vector<std::byte> read_file(const std::filesystem::path& path);

}  // namespace terrastat::test

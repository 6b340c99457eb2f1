#pragma once
// The byte stream a NovAtel receiver sent over Ethernet, rebuilt from a packet capture, so
// that `terrastat ins` reads pcap, pcapng and their gzip-compressed forms (.pcap.gz; by the
// magic bytes, not the name) like the serial stream: TCP payload from the receiver's port in
// sequence order with retransmissions removed (holes counted), or UDP payload to or from it.
// Tools only: reads the whole capture into memory, bounded by `max_bytes` (compressed and
// decompressed alike).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace terrastat::cli {

struct CaptureStream {
  std::vector<std::byte> bytes;
  std::uint64_t packets = 0;          // capture records
  std::uint64_t payload_packets = 0;  // records that added payload
  std::uint64_t retransmitted_bytes = 0;
  std::uint64_t gaps = 0;  // TCP segments that left a hole in the sequence space
};

// True when the bytes start like a pcap (either byte order, µs or ns) or pcapng file.
bool looks_like_pcap(const std::vector<std::byte>& head);
// True when they start with the gzip magic (1f 8b).
bool looks_like_gzip(const std::vector<std::byte>& head);

// Empty on success, else the reason. `raw` is the file's content as read (perhaps gzip).
std::string capture_payload(std::vector<std::byte> raw, std::uint16_t port, std::uint64_t max_bytes,
                            CaptureStream& out);

// gzip-decompresses `in` (one or more members), at most max_bytes of output. Empty on
// success, else the reason ("gzip: ...").
std::string gunzip(const std::vector<std::byte>& in, std::uint64_t max_bytes,
                   std::vector<std::byte>& out);

}  // namespace terrastat::cli

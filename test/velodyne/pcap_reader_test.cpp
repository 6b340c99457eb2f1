// PcapReader on hand-written captures: a pcapng file (section header, interface, enhanced
// packet blocks) and a classic pcap, with an 802.1Q-tagged frame, a fragment and a non-UDP
// frame that must be skipped and counted. Both again gzip-compressed (the .pcap.gz path),
// and a cut gzip stream, which must be an error rather than a shorter capture.
#include <zlib.h>
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "hal/velodyne/pcap_reader.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;
using Bytes = std::vector<std::uint8_t>;

void put32(Bytes& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
}
void put16(Bytes& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v));
  b.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put16be(Bytes& b, std::uint16_t v) {
  b.push_back(static_cast<std::uint8_t>(v >> 8));
  b.push_back(static_cast<std::uint8_t>(v));
}

// Ethernet (optionally VLAN-tagged) + IPv4 + UDP around a payload.
Bytes frame(std::uint16_t sport, std::uint16_t dport, const Bytes& payload, bool vlan = false,
            std::uint8_t proto = 17, std::uint16_t frag = 0) {
  Bytes f(12, 0xAA);
  if (vlan) {
    put16be(f, 0x8100);
    put16be(f, 7);
  }
  put16be(f, 0x0800);
  const auto total = static_cast<std::uint16_t>(20 + 8 + payload.size());
  f.push_back(0x45);
  f.push_back(0);
  put16be(f, total);
  put16be(f, 0);
  put16be(f, frag);
  f.push_back(64);
  f.push_back(proto);
  put16be(f, 0);
  const std::array<std::uint8_t, 8> addresses{192, 168, 1, 201, 255, 255, 255, 255};
  f.insert(f.end(), addresses.begin(), addresses.end());
  put16be(f, sport);
  put16be(f, dport);
  put16be(f, static_cast<std::uint16_t>(8 + payload.size()));
  put16be(f, 0);
  f.insert(f.end(), payload.begin(), payload.end());
  return f;
}

std::vector<Bytes> frames() {
  const Bytes data(1206, 0x11);
  const Bytes pos(512, 0x22);
  return {frame(2368, 2368, data), frame(8308, 8308, pos, true), frame(1, 2, data, false, 6),
          frame(2368, 2368, data, false, 17, 0x2000), frame(2368, 2368, data)};
}

void block(Bytes& out, std::uint32_t type, const Bytes& body) {
  const auto len = static_cast<std::uint32_t>(12 + ((body.size() + 3) & ~std::size_t{3}));
  put32(out, type);
  put32(out, len);
  out.insert(out.end(), body.begin(), body.end());
  out.resize(out.size() + ((4 - body.size() % 4) % 4), 0);
  put32(out, len);
}

std::string write(const std::string& name, const Bytes& bytes) {
  auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::string pcapng_file() {
  Bytes out;
  Bytes shb;
  put32(shb, 0x1A2B3C4D);
  put16(shb, 1);
  put16(shb, 0);
  put32(shb, 0xFFFFFFFF);
  put32(shb, 0xFFFFFFFF);
  block(out, 0x0A0D0D0A, shb);
  Bytes idb;
  put16(idb, 1);  // Ethernet
  put16(idb, 0);
  put32(idb, 0);
  block(out, 1, idb);
  std::uint64_t t_us = 1'600'000'000'000'000ULL;
  for (const Bytes& f : frames()) {
    Bytes epb;
    put32(epb, 0);
    put32(epb, static_cast<std::uint32_t>(t_us >> 32));
    put32(epb, static_cast<std::uint32_t>(t_us));
    put32(epb, static_cast<std::uint32_t>(f.size()));
    put32(epb, static_cast<std::uint32_t>(f.size()));
    epb.insert(epb.end(), f.begin(), f.end());
    block(out, 6, epb);
    t_us += 1000;
  }
  return write("terrastat_velodyne_test.pcapng", out);
}

std::string pcap_file() {
  Bytes out;
  put32(out, 0xA1B2C3D4);
  put16(out, 2);
  put16(out, 4);
  put32(out, 0);
  put32(out, 0);
  put32(out, 65535);
  put32(out, 1);
  std::uint32_t sec = 1'600'000'000;
  for (const Bytes& f : frames()) {
    put32(out, sec++);
    put32(out, 250);
    put32(out, static_cast<std::uint32_t>(f.size()));
    put32(out, static_cast<std::uint32_t>(f.size()));
    out.insert(out.end(), f.begin(), f.end());
  }
  return write("terrastat_velodyne_test.pcap", out);
}

void check_reads(const std::string& path, TimeNs first_ns, TimeNs step_ns) {
  PcapReader r;
  std::string error;
  REQUIRE(r.open(path, &error));
  UdpDatagram d;
  REQUIRE(r.next(d));
  CHECK(d.dst_port == 2368);
  CHECK(d.payload.size() == 1206);
  CHECK(d.src_ip == 0xC0A801C9);
  CHECK(d.capture_time_ns == first_ns);
  REQUIRE(r.next(d));  // VLAN-tagged position packet
  CHECK(d.dst_port == 8308);
  CHECK(d.payload.size() == 512);
  CHECK(d.payload[0] == 0x22);
  REQUIRE(r.next(d));  // TCP and fragment skipped
  CHECK(d.capture_time_ns == first_ns + 4 * step_ns);
  CHECK_FALSE(r.next(d));
  CHECK(r.counters().records == 5);
  CHECK(r.counters().udp == 3);
  CHECK(r.counters().not_ipv4_udp == 1);
  CHECK(r.counters().fragments == 1);
  std::remove(path.c_str());
}

// A gzip copy of `path` (zlib's own writer: the independent side of the round trip).
std::string gzip_copy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string gz = path + ".gz";
  gzFile f = gzopen(gz.c_str(), "wb");
  REQUIRE(f != nullptr);
  REQUIRE(gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size())) ==
          static_cast<int>(bytes.size()));
  REQUIRE(gzclose(f) == Z_OK);
  std::remove(path.c_str());
  return gz;
}

}  // namespace

TEST_CASE("gzip-compressed pcap and pcapng captures read as the plain ones", "[velodyne]") {
  check_reads(gzip_copy(pcapng_file()), 1'600'000'000'000'000'000LL, 1'000'000);
  check_reads(gzip_copy(pcap_file()), 1'600'000'000LL * kNsPerS + 250'000, kNsPerS);
}

TEST_CASE("a cut gzip capture is an error naming gzip, not a shorter capture", "[velodyne]") {
  const std::string gz = gzip_copy(pcap_file());
  std::ifstream in(gz, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  // Negative control first: the whole file reads all three datagrams.
  {
    PcapReader whole;
    std::string error;
    REQUIRE(whole.open(gz, &error));
    UdpDatagram d;
    int n = 0;
    while (whole.next(d)) {
      ++n;
    }
    CHECK(n == 3);
    CHECK(whole.error().empty());
  }
  bytes.resize(bytes.size() - 12);  // the gzip trailer (CRC, length) and some data gone
  std::ofstream(gz, std::ios::binary | std::ios::trunc)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  PcapReader r;
  std::string error;
  bool failed = !r.open(gz, &error);
  if (!failed) {
    UdpDatagram d;
    while (r.next(d)) {
    }
    error = r.error();
    failed = !error.empty();
  }
  CHECK(failed);
  CHECK(error.find("gzip") != std::string::npos);
  std::remove(gz.c_str());
}

TEST_CASE("pcapng captures are read through libpcap", "[velodyne]") {
  check_reads(pcapng_file(), 1'600'000'000'000'000'000LL, 1'000'000);
}

TEST_CASE("classic pcap captures are read, microsecond stamps to ns", "[velodyne]") {
  check_reads(pcap_file(), 1'600'000'000LL * kNsPerS + 250'000, kNsPerS);
}

#include "test/firmware/wire_fixture.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "tools/sim/wire_writer.hpp"

namespace terrastat::test {

const WireDrive& wire_drive() {
  static const WireDrive d = [] {
    char tmpl[] = "/tmp/terrastat-fw-XXXXXX";
    const char* dir = mkdtemp(tmpl);
    if (dir == nullptr) {
      throw std::runtime_error("mkdtemp failed");
    }
    WireDrive w{dir, std::string(dir) + "/drive.pcap", std::string(dir) + "/drive.bin"};
    sim::WireConfig c;
    c.drive.length_m = 3.0;
    const auto r = sim::write_wire_drive(sim::Scene::demo(), c, w.pcap, w.ins);
    if (!r.error.empty()) {
      throw std::runtime_error(r.error);
    }
    return w;
  }();
  return d;
}

namespace {

std::vector<char> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream o(path, std::ios::binary);
  o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!o) {
    throw std::runtime_error("writing " + path + " failed");
  }
}

// Calls f(offset, length) for each record of a little-endian pcap (24 B file header; each
// record a 16 B header, its captured length at bytes 8..11, then the frame) until f
// returns false.
template <class F>
void for_each_record(const std::vector<char>& bytes, F&& f) {
  std::size_t off = 24;
  while (off + 16 <= bytes.size()) {
    const auto u = [&](std::size_t k) {
      return static_cast<std::size_t>(static_cast<unsigned char>(bytes[off + k]));
    };
    const std::size_t len = u(8) | (u(9) << 8U) | (u(10) << 16U) | (u(11) << 24U);
    if (!f(off, len)) {
      return;
    }
    off += 16 + len;
  }
}

// A data packet's record: 42 B Ethernet/IPv4/UDP + the 1206 B payload.
constexpr std::size_t kDataRecordFrame = 42 + 1206;

}  // namespace

std::string moved_return_copy(const WireDrive& d) {
  std::vector<char> bytes = read_all(d.pcap);
  // Take the 300th data packet, block 6, channel 0 (laser 0, -15°: a ground return 7 m
  // ahead), and shorten it by 1000 distance units of 2 mm (2 m): one return 0.5 m above the
  // ground about 5 m ahead. (A 1 cm move of a ground return changes no published byte since
  // the fine-step detector became the default: flat ground's P(O) quantises to 0 either way.
  // The map-level 1 cm control is test/sched/determinism_test.)
  int data_seen = 0;
  bool moved = false;
  for_each_record(bytes, [&](std::size_t off, std::size_t len) {
    if (len != kDataRecordFrame || ++data_seen != 300) {
      return true;
    }
    const std::size_t ret = off + 16 + 42 + std::size_t{6} * 100 + 4;  // block 6, return 0
    auto lo = static_cast<unsigned char>(bytes[ret]);
    auto hi = static_cast<unsigned char>(bytes[ret + 1]);
    unsigned raw = static_cast<unsigned>(lo) | (static_cast<unsigned>(hi) << 8U);
    if (raw < 2000) {
      throw std::runtime_error("the chosen return is empty or too short to move");
    }
    raw -= 1000;
    bytes[ret] = static_cast<char>(raw & 0xFFU);
    bytes[ret + 1] = static_cast<char>(raw >> 8U);
    moved = true;
    return false;
  });
  if (!moved) {
    throw std::runtime_error("capture shorter than 300 data packets");
  }
  std::string out = d.dir + "/moved.pcap";
  write_all(out, bytes);
  return out;
}

std::string duplicated_copy(const WireDrive& d, int every, int* repeated) {
  const std::vector<char> bytes = read_all(d.pcap);
  if (bytes.size() < 24) {
    throw std::runtime_error("capture too short");
  }
  std::vector<char> out(bytes.begin(), bytes.begin() + 24);
  int data_seen = 0;
  *repeated = 0;
  for_each_record(bytes, [&](std::size_t off, std::size_t len) {
    const auto record = bytes.begin() + static_cast<std::ptrdiff_t>(off);
    const auto end = record + static_cast<std::ptrdiff_t>(16 + len);
    out.insert(out.end(), record, end);
    if (len == kDataRecordFrame && ++data_seen % every == 0) {
      out.insert(out.end(), record, end);
      ++*repeated;
    }
    return true;
  });
  std::string path = d.dir + "/duplicated.pcap";
  write_all(path, out);
  return path;
}

}  // namespace terrastat::test

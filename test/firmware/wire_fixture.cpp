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

std::string moved_return_copy(const WireDrive& d) {
  std::ifstream in(d.pcap, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // pcap header 24 B; each record: 16 B header + 42 B Ethernet/IPv4/UDP + payload. Data
  // packets are 1206 B: take the 300th data packet, block 6, channel 0 (laser 0, -15°: a
  // ground return 7 m ahead), and shorten it by 1000 distance units of 2 mm (2 m): one return
  // 0.5 m above the ground about 5 m ahead. (A 1 cm move of a ground return changes no
  // published byte since the fine-step detector became the default: flat ground's P(O)
  // quantises to 0 either way. The map-level 1 cm control is test/sched/determinism_test.)
  std::size_t off = 24;
  int data_seen = 0;
  while (off + 16 <= bytes.size()) {
    const auto u = [&](std::size_t k) {
      return static_cast<std::size_t>(static_cast<unsigned char>(bytes[off + k]));
    };
    const std::size_t len = u(8) | (u(9) << 8U) | (u(10) << 16U) | (u(11) << 24U);
    const std::size_t payload = off + 16 + 42;
    if (len == 42 + 1206 && ++data_seen == 300) {
      const std::size_t ret = payload + 6 * 100 + 4;  // block 6, first return
      auto lo = static_cast<unsigned char>(bytes[ret]);
      auto hi = static_cast<unsigned char>(bytes[ret + 1]);
      unsigned raw = static_cast<unsigned>(lo) | (static_cast<unsigned>(hi) << 8U);
      if (raw < 2000) {
        throw std::runtime_error("the chosen return is empty or too short to move");
      }
      raw -= 1000;
      bytes[ret] = static_cast<char>(raw & 0xFFU);
      bytes[ret + 1] = static_cast<char>(raw >> 8U);
      const std::string out = d.dir + "/moved.pcap";
      std::ofstream o(out, std::ios::binary);
      o.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      if (!o) {
        throw std::runtime_error("writing " + out + " failed");
      }
      return out;
    }
    off += 16 + len;
  }
  throw std::runtime_error("capture shorter than 300 data packets");
}

std::string duplicated_copy(const WireDrive& d, int every, int* repeated) {
  std::ifstream in(d.pcap, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 24) {
    throw std::runtime_error("capture too short");
  }
  std::vector<char> out(bytes.begin(), bytes.begin() + 24);
  std::size_t off = 24;
  int data_seen = 0;
  *repeated = 0;
  while (off + 16 <= bytes.size()) {
    const auto u = [&](std::size_t k) {
      return static_cast<std::size_t>(static_cast<unsigned char>(bytes[off + k]));
    };
    const std::size_t len = u(8) | (u(9) << 8U) | (u(10) << 16U) | (u(11) << 24U);
    const auto record = bytes.begin() + static_cast<std::ptrdiff_t>(off);
    const auto end = record + static_cast<std::ptrdiff_t>(16 + len);
    out.insert(out.end(), record, end);
    if (len == 42 + 1206 && ++data_seen % every == 0) {
      out.insert(out.end(), record, end);
      ++*repeated;
    }
    off += 16 + len;
  }
  const std::string path = d.dir + "/duplicated.pcap";
  std::ofstream o(path, std::ios::binary);
  o.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!o) {
    throw std::runtime_error("writing " + path + " failed");
  }
  return path;
}

}  // namespace terrastat::test

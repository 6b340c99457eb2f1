// The simulator's HDL-64E dual-return capture (tools/sim/wire_writer through the HAL
// encoder) read back through libpcap and the project's decoder: the packets at the sensor's
// dual-return rate (172.8 us apart), every block flag in its place, and exactly the returns
// the simulator cast: one point per firing with a return plus one per second echo; the
// single echoes' repeats dropped as duplicates; the empty firings empty in both blocks.
// Negative control: the same capture read as single return (the mode a reader must be told,
// as the HDL-64E's status bytes are not parsed) keeps the repeats and so miscounts.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>

#include "hal/velodyne/decoder.hpp"
#include "hal/velodyne/encoder.hpp"
#include "hal/velodyne/pcap_reader.hpp"
#include "tools/sim/wire_writer.hpp"

namespace {

namespace hv = terrastat::hal::velodyne;
using terrastat::TimeNs;

struct Read {
  std::uint64_t data_packets = 0;
  std::uint64_t points = 0;
  std::uint64_t kind_last = 0;
  TimeNs min_gap_ns = 0;
  TimeNs max_gap_ns = 0;
  hv::DecodeCounters counters;
};

Read read_capture(const std::string& path, hv::ReturnMode mode) {
  hv::PcapReader reader;
  std::string err;
  REQUIRE(reader.open(path, &err));
  hv::DecoderConfig cfg;
  cfg.model = hv::Model::kHdl64e;
  cfg.hdl64e_return_mode = mode;
  hv::PacketDecoder dec;
  REQUIRE(dec.init(cfg, hv::simulated_hdl64e_calibration()));
  std::array<terrastat::LidarPoint, hv::kMaxPointsPerPacket> out{};
  hv::UdpDatagram d;
  Read r;
  TimeNs last = -1;
  while (reader.next(d)) {
    if (d.payload.size() != hv::kDataPacketSize) {
      continue;
    }
    CHECK(hv::detect_model(d.payload) == hv::Model::kHdl64e);
    if (last >= 0) {
      const TimeNs gap = d.capture_time_ns - last;
      r.min_gap_ns = r.data_packets == 1 ? gap : std::min(r.min_gap_ns, gap);
      r.max_gap_ns = std::max(r.max_gap_ns, gap);
    }
    last = d.capture_time_ns;
    ++r.data_packets;
    const auto res = dec.decode(d.payload, 0, out);
    r.points += res.count;
    for (std::size_t i = 0; i < res.count; ++i) {
      r.kind_last += out[i].kind == terrastat::ReturnKind::kLast ? 1U : 0U;
    }
  }
  r.counters = dec.counters();
  return r;
}

}  // namespace

TEST_CASE("the simulator's HDL-64E dual capture decodes to the returns it cast", "[sim]") {
  const auto dir = std::filesystem::temp_directory_path() / "terrastat_wire_hdl64e_test";
  std::filesystem::create_directories(dir);
  const std::string pcap = (dir / "d.pcap").string();
  const std::string ins = (dir / "d.bin").string();
  terrastat::sim::WireConfig w;
  w.drive.length_m = 0.4;  // 0.2 s at 2 m/s: 1158 packets, ~2 s of ray casting
  w.lidar_model = hv::Model::kHdl64e;
  w.lidar_return = hv::ReturnMode::kDual;
  const auto res = terrastat::sim::write_wire_drive(terrastat::sim::Scene::demo(), w, pcap, ins);
  REQUIRE(res.error.empty());
  REQUIRE(res.second_echoes > 0);  // the demo scene has edges and far ground
  const Read r = read_capture(pcap, hv::ReturnMode::kDual);
  CHECK(r.data_packets == res.data_packets);
  // Dual return: 3 columns of 57.6 us per packet (protocols.md: 5787.03 packets/s); the
  // pcap stores microseconds, so consecutive records differ by 172 or 173 us.
  CHECK(r.min_gap_ns >= 172'000);
  CHECK(r.max_gap_ns <= 173'000);
  CHECK(res.data_packets == static_cast<std::uint64_t>(std::ceil(0.2 / 172.8e-6)));
  CHECK(r.counters.bad_block_flag == 0);
  CHECK(r.counters.azimuth_rate_invalid == 0);
  CHECK(r.counters.out_of_range == 0);
  const std::uint64_t firings = res.data_packets * 192;  // 3 columns x 64 lasers
  CHECK(r.points == res.returns + res.second_echoes);
  CHECK(r.kind_last == res.second_echoes);
  CHECK(r.counters.dual_duplicate == res.returns - res.second_echoes);
  CHECK(r.counters.no_return == 2 * (firings - res.returns));
  // Control: read as single return, the repeats are not recognised.
  const Read wrong = read_capture(pcap, hv::ReturnMode::kStrongest);
  CHECK(wrong.counters.dual_duplicate == 0);
  CHECK(wrong.points == 2 * res.returns);
  CHECK(wrong.points != r.points);
  std::filesystem::remove_all(dir);
}

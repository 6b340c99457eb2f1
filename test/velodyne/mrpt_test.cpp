// MRPT's two captures: its unit test expects 4 VLP-16 scans (with GPS) and 3 HDL-32E scans,
// a scan being emitted each time the azimuth wraps. Position packets must carry the
// documented fixes, and the data packets' ToH stamps, resolved against the GPRMC time,
// must land within 2 s of it: the sentence arrives once a second and the sensor relays the
// last one it has, so the reference lags the data by up to a period plus the relay delay.
// (A wrong hour resolution would be off by 3600 s.)
#include <catch2/catch.hpp>

#include <cmath>

#include "core/common/top_of_hour.hpp"
#include "hal/velodyne/position_packet.hpp"
#include "hal/velodyne/scan_assembler.hpp"
#include "test/support/shared_data.hpp"
#include "test/velodyne/capture_support.hpp"
#include "test/velodyne/test_sink.hpp"

namespace {

using namespace terrastat;
using namespace terrastat::hal::velodyne;

struct Counted {
  std::size_t scans = 0;
  std::size_t gps_fixes = 0;
  double lat = 0.0, lon = 0.0;
  TimeNs first_fix_ns = 0;
  TimeNs worst_stamp_gap_ns = 0;
};

Counted run(const char* pcap, Model model) {
  const auto packets = test::load_capture(test::shared_data(pcap).string());
  DecoderConfig cfg;
  cfg.model = model;
  PacketDecoder dec;
  REQUIRE(dec.init(cfg, *default_calibration(model)));
  test::VectorSink sink(64);
  ScanAssembler asm_;
  REQUIRE(asm_.init(&dec, &sink, 4, 80'000));
  Counted c;
  TimeNs reference = 0;
  for (const auto& p : packets) {
    if (p.dst_port == kPositionPort) {
      PositionError pe{};
      const auto pos = parse_position_packet(p.payload, &pe);
      REQUIRE(pos);
      NmeaError ne{};
      if (const auto rmc = parse_gprmc(pos->sentence(), &ne); rmc && rmc->valid) {
        ++c.gps_fixes;
        c.lat = rmc->latitude_deg;
        c.lon = rmc->longitude_deg;
        reference = rmc->utc_ns;
        c.first_fix_ns = c.first_fix_ns == 0 ? rmc->utc_ns : c.first_fix_ns;
      }
      continue;
    }
    const TimeNs t = reference != 0
                         ? resolve_top_of_hour(data_packet_toh_us(p.payload), reference, 0).value()
                         : TimeNs{data_packet_toh_us(p.payload)} * kNsPerUs;
    if (reference != 0) {
      c.worst_stamp_gap_ns = std::max(c.worst_stamp_gap_ns, std::abs(t - reference));
    }
    asm_.push(p.payload, t);
    for (std::uint32_t s : sink.slots) {
      asm_.release(s);
    }
    c.scans += sink.slots.size();
    sink.slots.clear();
  }
  CHECK(asm_.counters().no_free_slot == 0);
  CHECK(asm_.counters().points_lost == 0);
  return c;
}

}  // namespace

TEST_CASE("MRPT VLP-16 capture: 4 scans and GPS fixes near Almeria", "[velodyne][data]") {
  const Counted c = run("velodyne/sample_velodyne_vlp16_gps.pcap", Model::kVlp16);
  CHECK(c.scans == 4);
  CHECK(c.gps_fixes > 0);
  CHECK(c.lat == Approx(36.0 + 49.75 / 60.0).margin(0.01));
  CHECK(c.lon == Approx(-(2.0 + 24.45 / 60.0)).margin(0.01));
  // 2016-01-21 (16821 days after the epoch).
  CHECK(c.first_fix_ns / (86400 * kNsPerS) == 16821);
  CHECK(c.worst_stamp_gap_ns < 2 * kNsPerS);
}

TEST_CASE("MRPT HDL-32E capture: 3 scans", "[velodyne][data]") {
  CHECK(run("velodyne/sample_velodyne_hdl32.pcap", Model::kHdl32e).scans == 3);
}

TEST_CASE("VeloView monterey capture carries GPRMC fixes near Morgan Hill", "[velodyne][data]") {
  const Counted c = run("velodyne/monterey-first-100-packets.pcap", Model::kHdl32e);
  CHECK(c.scans == 18);
  CHECK(c.gps_fixes > 0);
  CHECK(c.lat == Approx(37.0 + 7.83 / 60.0).margin(0.01));
  CHECK(c.lon == Approx(-(121.0 + 39.29 / 60.0)).margin(0.01));
  CHECK(c.worst_stamp_gap_ns < 2 * kNsPerS);
}

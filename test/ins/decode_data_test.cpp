// Decoded values of the shipped logs against the values other decoders' tests and
// NOVATEL_CRC.txt state for them.
#include <catch2/catch.hpp>

#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "hal/ins/novatel_protocol.hpp"
#include "hal/ins/time_base.hpp"
#include "test/ins/census.hpp"
#include "test/ins/pcap_stream.hpp"
#include "test/support/shared_data.hpp"

namespace nv = terrastat::hal::novatel;
using terrastat::test::pcap_payload;
using terrastat::test::read_file;
using terrastat::test::run_census;
using terrastat::test::shared_data;

namespace {

std::vector<nv::Message> messages_of(std::span<const std::byte> stream) {
  std::vector<nv::Message> out;
  run_census(stream, [&](const nv::Message& m) { out.push_back(m); });
  return out;
}

template <typename T>
std::vector<std::pair<nv::Header, T>> bodies(const std::vector<nv::Message>& all,
                                             nv::MessageId id) {
  std::vector<std::pair<nv::Header, T>> out;
  for (const auto& m : all) {
    if (m.header.message_id == static_cast<std::uint16_t>(id)) {
      out.emplace_back(m.header, std::get<T>(m.body));
    }
  }
  return out;
}

// The hex dump of the first INSPVAX in NOVATEL_CRC.txt (the line after "Binary INSPVAX").
std::vector<std::byte> reference_inspvax_bytes() {
  std::ifstream in(shared_data("novatel/NOVATEL_CRC.txt"));
  std::string line;
  bool next = false;
  while (std::getline(in, line)) {
    if (next) {
      const auto start = line.find_first_not_of(' ');
      std::vector<std::byte> out;
      for (std::size_t i = start; i + 1 < line.size(); i += 2) {
        out.push_back(static_cast<std::byte>(std::stoul(line.substr(i, 2), nullptr, 16)));
      }
      return out;
    }
    next = line.find("Binary INSPVAX") != std::string::npos;
  }
  return {};
}

}  // namespace

TEST_CASE("first INSPVAX of corrimudata.pcap decodes to the NOVATEL_CRC.txt values",
          "[ins][data]") {
  const auto stream = pcap_payload(shared_data("novatel/corrimudata.pcap"));
  const auto all = messages_of(stream.bytes);
  const auto pvax = bodies<nv::InsPva>(all, nv::MessageId::kInsPvaX);
  REQUIRE(pvax.size() == 28);
  const auto& [h, p] = pvax.front();
  CHECK(h.week == 1820);
  CHECK(h.ms_of_week == 160205900U);
  CHECK(p.ins_status == 3);
  CHECK(p.position_type == 74);
  CHECK(p.latitude_deg == Approx(43.404089457666146).epsilon(1e-15));
  CHECK(p.longitude_deg == Approx(-80.47024696703758).epsilon(1e-15));
  CHECK(p.height_m == Approx(326.212).margin(5e-4));
  CHECK(p.undulation_m == Approx(-36.5F));
  CHECK(p.roll_deg == Approx(1.0470).margin(5e-5));
  CHECK(p.pitch_deg == Approx(0.3137).margin(5e-5));
  CHECK(p.azimuth_deg == Approx(94.2036).margin(5e-5));

  // The framed bytes are the ones NOVATEL_CRC.txt lists (158 B, CRC 0xEBBAA439).
  const auto ref = reference_inspvax_bytes();
  REQUIRE(ref.size() == 158);
  nv::Framer framer;
  nv::Frame frame;
  std::span<const std::byte> rest(stream.bytes);
  bool found = false;
  while (!found && !rest.empty()) {
    rest = rest.subspan(framer.write(rest));
    while (framer.next(frame)) {
      if (frame.message_id == 1465) {
        found = true;
        CHECK(std::equal(frame.bytes.begin(), frame.bytes.end(), ref.begin(), ref.end()));
        break;
      }
    }
  }
  CHECK(found);
}

TEST_CASE("swri novatel_gps_tests expectations", "[ins][data]") {
  const auto corr = messages_of(pcap_payload(shared_data("novatel/corrimudata.pcap")).bytes);
  const auto imu = bodies<nv::CorrImu>(corr, nv::MessageId::kCorrImuData);
  REQUIRE(imu.size() == 29);
  const nv::CorrImu& c = imu.front().second;
  CHECK(c.week == 1820);
  CHECK(c.seconds == Approx(160205.899999999994).epsilon(1e-15));
  CHECK(c.pitch_rate == Approx(0.0000039572689929003956).epsilon(1e-14));
  CHECK(c.roll_rate == Approx(0.0000028926313702935847).epsilon(1e-14));
  CHECK(c.yaw_rate == Approx(0.0000027924848999730557).epsilon(1e-14));
  CHECK(c.lateral_acc == Approx(-0.00062560456243879322).epsilon(1e-14));
  CHECK(c.longitudinal_acc == Approx(0.00034037959880710289).epsilon(1e-14));
  CHECK(c.vertical_acc == Approx(-0.0000051257464089797534).epsilon(1e-14));

  const auto fix =
      messages_of(pcap_payload(shared_data("novatel/bestpos-bestvel-psrdop2-sync.pcap")).bytes);
  const auto pos = bodies<nv::BestPos>(fix, nv::MessageId::kBestPos);
  REQUIRE(pos.size() == 33);
  CHECK(pos[0].first.ms_of_week == 412623400U);  // the driver's first fix, time 412623.4
  CHECK(pos[1].second.latitude_deg == Approx(29.443917634921949).epsilon(1e-15));
  CHECK(pos[1].second.longitude_deg == Approx(-98.614755510637181).epsilon(1e-15));
}

TEST_CASE("swri parser_tests ASCII expectations", "[ins][data]") {
  const auto all = messages_of(read_file(shared_data("novatel/parser_test_vectors_ascii.txt")));
  const auto pva = bodies<nv::InsPva>(all, nv::MessageId::kInsPva);
  REQUIRE(pva.size() == 1);
  const nv::InsPva& p = pva[0].second;
  CHECK(p.week == 1264);
  CHECK(p.seconds == 144088.002284950);
  CHECK(p.latitude_deg == 51.116827527);
  CHECK(p.longitude_deg == -114.037738908);
  CHECK(p.height_m == 401.191547167);
  CHECK(p.north_mps == 354.846489850);
  CHECK(p.east_mps == 108.429407241);
  CHECK(p.up_mps == -10.837482850);
  CHECK(p.roll_deg == 1.116219952);
  CHECK(p.pitch_deg == -3.476059035);
  CHECK(p.azimuth_deg == 7.372686190);
  CHECK(p.ins_status == 7);  // INS_ALIGNMENT_COMPLETE
  CHECK(pva[0].first.time_status == 180);

  const auto sd = bodies<nv::InsStdev>(all, nv::MessageId::kInsStdev);
  REQUIRE(sd.size() == 1);
  const std::array<float, 9> want{0.4372F, 0.3139F, 0.7547F, 0.0015F, 0.0015F,
                                  0.0014F, 3.7503F, 3.7534F, 5.1857F};
  CHECK(sd[0].second.sigma == want);
  CHECK(sd[0].second.extended_status == 0x26000005U);  // printed in hex

  const auto cov = bodies<nv::InsCov>(all, nv::MessageId::kInsCov);
  REQUIRE(cov.size() == 1);
  CHECK(cov[0].second.week == 1959);
  CHECK(cov[0].second.seconds == 336623.0);
  CHECK(cov[0].second.position[0] == 0.0211295047125775);
  CHECK(cov[0].second.velocity[8] == 0.0000009343218169);

  const auto imu = bodies<nv::CorrImu>(all, nv::MessageId::kCorrImuData);
  REQUIRE(imu.size() == 1);
  CHECK(imu[0].second.week == 1769);
  CHECK(imu[0].second.seconds == 237601.0);
  CHECK(imu[0].second.pitch_rate == -0.000003356);
  CHECK(imu[0].second.vertical_acc == -0.00007882);

  const auto pos = bodies<nv::BestPos>(all, nv::MessageId::kBestPos);
  REQUIRE(pos.size() == 3);
  CHECK(pos[0].first.receiver_status == 0x800U);
  CHECK(pos[0].second.solution_status == 0);  // SOL_COMPUTED
  CHECK(pos[0].second.latitude_deg == 29.44391220792);
  CHECK(pos[0].second.longitude_deg == -98.61476921244);
  CHECK(pos[2].second.position_type == 50);  // NARROW_INT
}

TEST_CASE("TIME logs: header GPS time and UTC fields agree through the leap seconds",
          "[ins][data]") {
  const auto all = messages_of(pcap_payload(shared_data("novatel/corrimudata.pcap")).bytes);
  const auto times = bodies<nv::TimeLog>(all, nv::MessageId::kTime);
  REQUIRE(times.size() == 2);
  for (const auto& [h, t] : times) {
    CHECK(t.utc_offset_s == -16.0);  // GPS - UTC was 16 s in November 2014
    CHECK(t.utc_year == 2014);
    const std::uint32_t ms_of_day = (t.utc_hour * 3600U + t.utc_minute * 60U) * 1000U + t.utc_ms;
    const auto gps =
        terrastat::hal::ins::gps_from_utc(static_cast<int>(t.utc_year), t.utc_month, t.utc_day,
                                          ms_of_day, static_cast<int>(-t.utc_offset_s));
    REQUIRE(gps);
    CHECK(gps == terrastat::hal::ins::gps_time_from_ms(h.week, h.ms_of_week));
  }
}

// Field values of the short-header binary logs in ins1.gps (CORRIMUS, INSPVAS, INSSTDEV) and
// the long-header INSCOV of the ppp stream
// against an independent decode: the frames' bytes unpacked by hand with Python's struct
// module following the public OEM7 message definitions (novatel_oem7_msgs: CORRIMU is
// count, six doubles, two reserved words; INSPVAS week, seconds, ten doubles, status;
// INSSTDEV nine floats, extended status, u16 time since update, u16 reserved). The expected
// numbers are those Python printed (repr of each double), so equality holds to the last bit
// except where a float is widened (noted).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "hal/ins/novatel_protocol.hpp"
#include "test/ins/census.hpp"
#include "test/ins/pcap_stream.hpp"
#include "test/support/shared_data.hpp"

namespace nv = terrastat::hal::novatel;
using terrastat::test::read_file;
using terrastat::test::run_census;
using terrastat::test::shared_data;

namespace {

std::vector<nv::Message> of_id(nv::MessageId id) {
  std::vector<nv::Message> out;
  run_census(read_file(shared_data("novatel/ins1.gps")), [&](const nv::Message& m) {
    if (m.header.message_id == static_cast<std::uint16_t>(id)) {
      out.push_back(m);
    }
  });
  return out;
}

}  // namespace

TEST_CASE("CORRIMUS has no seconds field: count, six increments, two reserved words",
          "[ins][data]") {
  const auto all = of_id(nv::MessageId::kCorrImuS);
  REQUIRE(all.size() == 10);
  const auto& first = std::get<nv::CorrImu>(all[0].body);
  CHECK(all[0].header.short_header);
  CHECK(first.imu_data_count == 22);
  CHECK(first.week == 2101);
  CHECK(first.seconds == 148522.0);  // the short header's 148522000 ms
  CHECK(first.pitch_rate == 3.4939907160137616e-05);
  CHECK(first.roll_rate == -6.098134287121363e-06);
  CHECK(first.yaw_rate == -9.086539718643025e-05);
  CHECK(first.lateral_acc == -0.0009300725539622898);
  CHECK(first.longitudinal_acc == -0.0004878704206702805);
  CHECK(first.vertical_acc == -1.3915947306804795e-05);
  // The second log: a full second of the 125 Hz IMU.
  const auto& second = std::get<nv::CorrImu>(all[1].body);
  CHECK(second.imu_data_count == 125);
  CHECK(second.seconds == 148523.0);
  CHECK(second.pitch_rate == -3.85303078665541e-05);
  CHECK(second.vertical_acc == 0.0008810227327633436);
  // Negative control: the old layout (a seconds double after the count) read the pitch
  // rate's bytes as seconds; every decoded value must now be a small increment.
  for (const auto& m : all) {
    const auto& c = std::get<nv::CorrImu>(m.body);
    CHECK(std::abs(c.pitch_rate) < 0.01);
    CHECK(std::abs(c.vertical_acc) < 0.1);
  }
}

TEST_CASE("INSPVAS and INSSTDEV of ins1.gps decode to the hand-unpacked values", "[ins][data]") {
  const auto pva = of_id(nv::MessageId::kInsPvaS);
  REQUIRE_FALSE(pva.empty());
  const auto& p = std::get<nv::InsPva>(pva[0].body);
  CHECK(p.week == 2101);
  CHECK(p.seconds == 148472.9);
  CHECK(p.latitude_deg == 51.15043818738801);
  CHECK(p.longitude_deg == -114.03067390113745);
  CHECK(p.height_m == 1079.8759314194322);
  CHECK(p.north_mps == 0.0006731112905959353);
  CHECK(p.east_mps == 0.0005040844415039028);
  CHECK(p.up_mps == -0.0017462896063526777);
  CHECK(p.roll_deg == -0.8719019553105114);
  CHECK(p.pitch_deg == -0.6501802912853099);
  CHECK(p.azimuth_deg == 338.1282791284771);
  CHECK(p.ins_status == 7);

  const auto sd = of_id(nv::MessageId::kInsStdev);
  REQUIRE_FALSE(sd.empty());
  const auto& s = std::get<nv::InsStdev>(sd[0].body);
  // Python printed the floats widened to double; comparing as float is exact.
  CHECK(s.sigma[0] == static_cast<float>(2.299515724182129));
  CHECK(s.sigma[2] == static_cast<float>(2.270308017730713));
  CHECK(s.sigma[3] == static_cast<float>(0.034503307193517685));
  CHECK(s.sigma[6] == static_cast<float>(0.07065436989068985));
  CHECK(s.sigma[8] == static_cast<float>(14.40955924987793));
  CHECK(s.extended_status == 318767109U);
  CHECK(s.time_since_update_s == 0);
}

TEST_CASE("binary INSCOV of the ppp stream decodes to the hand-unpacked values", "[ins][data]") {
  // Long header; body week u32, seconds f64, three row-major 3x3 f64 covariances (position,
  // attitude, velocity), unpacked with struct('<Id9d9d9d').
  std::vector<nv::InsCov> all;
  run_census(read_file(shared_data("novatel/propak6-ins-ppp_stream.bin")),
             [&](const nv::Message& m) {
               if (const auto* c = std::get_if<nv::InsCov>(&m.body)) {
                 all.push_back(*c);
               }
             });
  REQUIRE(all.size() == 115);
  const nv::InsCov& c = all.front();
  CHECK(c.week == 1820);
  CHECK(c.seconds == 160206.0);
  CHECK(c.position[0] == 0.0005174033643440713);
  CHECK(c.position[1] == -5.4867118740617045e-05);
  CHECK(c.position[8] == 0.0014234462012442104);
  CHECK(c.attitude[0] == 0.00044560282763936505);
  CHECK(c.attitude[8] == 0.07879669994035689);
  CHECK(c.velocity[4] == 4.6617948039609344e-07);
  CHECK(c.velocity[8] == 5.09708703441895e-07);
  // Covariances are symmetric: an independent check on the element order.
  for (const auto* m : {&c.position, &c.attitude, &c.velocity}) {
    CHECK((*m)[1] == (*m)[3]);
    CHECK((*m)[2] == (*m)[6]);
    CHECK((*m)[5] == (*m)[7]);
  }
}

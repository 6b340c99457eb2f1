// ASCII logs: the examples printed in NovAtel's OEM7 documentation (INSPVAX, INSSTDEV pages)
// and a short-header %INSPVASA line.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "core/common/crc.hpp"
#include "test/ins/census.hpp"

namespace nv = terrastat::hal::novatel;

namespace {

std::vector<nv::Message> decode_text(const std::string& text,
                                     terrastat::test::Census* c = nullptr) {
  std::vector<nv::Message> out;
  const auto census =
      terrastat::test::run_census(std::as_bytes(std::span(text.data(), text.size())),
                                  [&](const nv::Message& m) { out.push_back(m); });
  if (c != nullptr) {
    *c = census;
  }
  return out;
}

}  // namespace

TEST_CASE("NovAtel docs INSPVAXA example", "[ins]") {
  const std::string line =
      "#INSPVAXA,USB1,0,65.5,FINESTEERING,2209,490782.000,02000020,46eb,16809;"
      "INS_SOLUTION_GOOD,INS_PPP,51.15043710672,-114.03067871892,1097.3598,-17.0001,-0.0016,"
      "0.0002,0.0029,-0.308665944,0.297893298,157.960833016,0.1816,0.1816,0.1808,0.0018,0.0018,"
      "0.0016,0.0292,0.0292,0.0582,13000045,0*a74644a2\r\n";
  const auto m = decode_text(line);
  REQUIRE(m.size() == 1);
  CHECK(m[0].header.week == 2209);
  CHECK(m[0].header.ms_of_week == 490782000U);
  CHECK(m[0].header.time_status == 180);
  CHECK(m[0].header.receiver_status == 0x02000020U);
  const auto& p = std::get<nv::InsPva>(m[0].body);
  CHECK(p.ins_status == 3);
  CHECK(p.position_type == 74);
  CHECK(p.latitude_deg == 51.15043710672);
  CHECK(p.longitude_deg == -114.03067871892);
  CHECK(p.height_m == 1097.3598);
  CHECK(p.undulation_m == -17.0001F);
  CHECK(p.roll_deg == -0.308665944);
  CHECK(p.azimuth_deg == 157.960833016);
  CHECK(p.sigma[8] == 0.0582F);
  CHECK(p.extended_status == 0x13000045U);
  CHECK(p.has_sigma);
}

TEST_CASE("NovAtel docs INSSTDEVA example", "[ins]") {
  const std::string line =
      "#INSSTDEVA,USB1,0,66.0,FINESTEERING,2209,491004.000,02000020,2396,16809;0.1813,0.1813,"
      "0.1806,0.0018,0.0018,0.0017,0.0292,0.0291,0.0577,13000045,0,0,7fd1bf,0*b490ddee\r\n";
  const auto m = decode_text(line);
  REQUIRE(m.size() == 1);
  const auto& s = std::get<nv::InsStdev>(m[0].body);
  CHECK(s.sigma[0] == 0.1813F);
  CHECK(s.sigma[7] == 0.0291F);
  CHECK(s.sigma[8] == 0.0577F);
  CHECK(s.extended_status == 0x13000045U);
}

TEST_CASE("an edited ASCII line fails its CRC", "[ins]") {
  // The same INSPVAXA with one digit changed (roll -0.308665944 -> -0.308665945).
  const std::string line =
      "#INSPVAXA,USB1,0,65.5,FINESTEERING,2209,490782.000,02000020,46eb,16809;"
      "INS_SOLUTION_GOOD,INS_PPP,51.15043710672,-114.03067871892,1097.3598,-17.0001,-0.0016,"
      "0.0002,0.0029,-0.308665945,0.297893298,157.960833016,0.1816,0.1816,0.1808,0.0018,0.0018,"
      "0.0016,0.0292,0.0292,0.0582,13000045,0*a74644a2\r\n";
  terrastat::test::Census c;
  CHECK(decode_text(line, &c).empty());
  CHECK(c.framer.crc_errors == 1);
}

TEST_CASE("short ASCII %INSPVASA", "[ins]") {
  const std::string body =
      "INSPVASA,1264,144088.000;1264,144088.002284950,51.116827527,-114.037738908,401.191547167,"
      "354.846489850,108.429407241,-10.837482850,1.116219952,-3.476059035,7.372686190,"
      "INS_SOLUTION_GOOD";
  char crc[9];
  std::snprintf(crc, sizeof crc, "%08x",
                terrastat::crc32_novatel(std::as_bytes(std::span(body.data(), body.size()))));
  const auto m = decode_text("%" + body + "*" + crc + "\r\n");
  REQUIRE(m.size() == 1);
  CHECK(m[0].header.short_header);
  CHECK(m[0].header.message_id == 508);
  CHECK(m[0].header.ms_of_week == 144088000U);
  const auto& p = std::get<nv::InsPva>(m[0].body);
  CHECK(p.seconds == 144088.002284950);
  CHECK(p.azimuth_deg == 7.372686190);
  CHECK(p.ins_status == 3);
  CHECK_FALSE(p.has_sigma);
}

TEST_CASE("ASCII with an unknown enumeration or missing fields is a bad field", "[ins]") {
  for (const std::string& body :
       {std::string("INSPVAA,COM1,0,31.0,FINESTEERING,1264,144088.000,02040000,5615,1541;1264,"
                    "144088.0,51.1,-114.0,401.1,0,0,0,1,2,3,INS_NO_SUCH_STATUS"),
        std::string("INSSTDEVA,COM1,0,78.0,FINESTEERING,1907,233990.000,02000020,3e6d,32768;"
                    "0.4372,0.3139"),
        std::string("INSPVAA,COM1,0,31.0,BADTIME,1264,144088.000,02040000,5615,1541;1")}) {
    char crc[9];
    std::snprintf(crc, sizeof crc, "%08x",
                  terrastat::crc32_novatel(std::as_bytes(std::span(body.data(), body.size()))));
    terrastat::test::Census c;
    CHECK(decode_text("#" + body + "*" + crc + "\r\n", &c).empty());
    CHECK(c.framer.frames_ascii == 1);
    CHECK(c.decode.bad_field == 1);
  }
}

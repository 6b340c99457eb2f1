// Real NovAtel logs through a pseudo-terminal into hal/serial and the framer: what a UART
// would deliver arrives intact and frames exactly as the file does.
#include <catch2/catch.hpp>

#include "test/ins/pcap_stream.hpp"
#include "test/ins/serial_feed.hpp"
#include "test/support/shared_data.hpp"

namespace sr = terrastat::hal::serial;

TEST_CASE("real logs through a pty frame as the files do", "[ins][serial][data]") {
  for (const char* name : {"ins1.gps", "ins2.gps", "bestpos.gps", "corrimudata_stream.bin",
                           "propak6-ins-ppp_stream.bin"}) {
    INFO(name);
    const auto bytes =
        terrastat::test::read_file(terrastat::test::shared_data(std::string("novatel/") + name));
    terrastat::test::PtyPair pty;
    REQUIRE(pty.ok());
    sr::SerialPort port;
    REQUIRE(port.open({.device = pty.slave_path(), .baud = 460800}) == sr::SerialError::kNone);
    const auto r = terrastat::test::feed_through_pty(pty, port, bytes);
    CHECK(r.all_delivered);
    const auto direct = terrastat::test::run_census(bytes);
    CHECK(r.census.by_name == direct.by_name);
    CHECK(r.census.framer.crc_errors == 0);
    CHECK(r.census.framer.garbage_bytes == 0);
    CHECK(r.serial.read_errors == 0);
  }
}

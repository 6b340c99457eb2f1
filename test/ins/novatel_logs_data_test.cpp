// Every shipped NovAtel capture frames completely with valid CRCs, and the per-log counts
// match what the SOURCE-*.txt files of ../shared/data/novatel state.
#include <catch2/catch.hpp>

#include <map>
#include <string>

#include "hal/ins/novatel_framer.hpp"
#include "test/ins/census.hpp"
#include "test/ins/pcap_stream.hpp"
#include "test/support/shared_data.hpp"

namespace {

using terrastat::test::Census;
using terrastat::test::pcap_payload;
using terrastat::test::read_file;
using terrastat::test::run_census;
using terrastat::test::shared_data;
using Counts = std::map<std::string, int>;

void require_clean(const Census& c) {
  CHECK(c.framer.crc_errors == 0);
  CHECK(c.framer.length_errors == 0);
  CHECK(c.framer.ascii_format_errors == 0);
  CHECK(c.framer.truncated_bytes == 0);
  CHECK(c.framer.short_writes == 0);  // run_census offers at most 4096 bytes at a time
  CHECK(c.decode.bad_length == 0);
  CHECK(c.decode.bad_field == 0);
}

Census census_of_file(const std::string& name) {
  const auto bytes = read_file(shared_data("novatel/" + name));
  return run_census(bytes);
}

Census census_of_pcap(const std::string& name) {
  const auto stream = pcap_payload(shared_data("novatel/" + name));
  REQUIRE(stream.gaps == 0);
  return run_census(stream.bytes);
}

}  // namespace

TEST_CASE("NovAtel OEM7 terminal captures frame completely", "[ins][data]") {
  struct Expect {
    std::string file;
    Counts counts;
  };
  // SOURCE-novatel_oem7_driver.txt; 1362 IMURATECORRIMUS, 1945 INSCONFIG, 99 BESTVEL,
  // 1163 PSRDOP2, 726 BESTUTM, 1335 HEADING2, 93 RXSTATUS.
  const std::vector<Expect> expects{
      {"ins1.gps", {{"508", 243}, {"2264", 10}, {"2051", 29}, {"1945", 2}}},
      {"ins2.gps", {{"508", 62}, {"1362", 766}, {"1465", 6}, {"1945", 1}}},
      {"bestpos.gps", {{"42", 5}, {"99", 5}, {"1163", 2}, {"1465", 2}, {"726", 2}, {"508", 10}}},
      {"align.gps", {{"1335", 12}}},
      {"time.gps", {{"101", 6}}},
      {"rxstatus.gps", {{"93", 3}}},
  };
  for (const auto& e : expects) {
    INFO(e.file);
    const Census c = census_of_file(e.file);
    require_clean(c);
    CHECK(c.by_name == e.counts);
    CHECK(c.framer.garbage_bytes == 0);
  }
}

TEST_CASE("swri captures: pcap reassembly against the derived streams", "[ins][data]") {
  const auto corr_pcap = pcap_payload(shared_data("novatel/corrimudata.pcap"));  // pcapng
  const auto corr_bin = read_file(shared_data("novatel/corrimudata_stream.bin"));
  CHECK(corr_pcap.gaps == 0);
  CHECK(corr_pcap.retransmitted_bytes == 0);
  CHECK((corr_pcap.bytes == corr_bin));
  const Census corr = run_census(corr_pcap.bytes);
  require_clean(corr);
  CHECK(corr.framer.garbage_bytes == 0);
  CHECK(corr.by_name == Counts{{"812", 29}, {"1465", 28}, {"42", 28}, {"101", 2}, {"264", 2}});

  // The derived stream concatenates TCP payloads in capture order. Ten segments of this
  // capture start 60 bytes before the previous one ended and repeat those bytes exactly (a
  // PSRDOP2 log): TCP retransmissions. So the derived stream holds 43 PSRDOP2, as the SOURCE
  // file counts, and the reassembled TCP stream the 33 the receiver actually sent.
  const auto fix_pcap = pcap_payload(shared_data("novatel/bestpos-bestvel-psrdop2-sync.pcap"));
  const auto fix_bin = read_file(shared_data("novatel/bestpos-bestvel-psrdop2-sync_stream.bin"));
  CHECK(fix_pcap.gaps == 0);
  CHECK(fix_pcap.retransmitted_bytes == 600);
  CHECK(fix_pcap.bytes.size() + 600 == fix_bin.size());
  const Census fix_tcp = run_census(fix_pcap.bytes);
  require_clean(fix_tcp);
  CHECK(fix_tcp.by_name == Counts{{"42", 33}, {"99", 33}, {"1163", 33}});
  const Census fix_naive = run_census(fix_bin);
  require_clean(fix_naive);
  CHECK(fix_naive.framer.garbage_bytes == 0);
  CHECK(fix_naive.by_name == Counts{{"42", 33}, {"99", 33}, {"1163", 43}});
  // BESTVEL and PSRDOP2 are not decoded here: skipped and counted, BESTPOS decoded.
  CHECK(fix_naive.decode.unknown_message == 33 + 43);
  CHECK(fix_naive.decode.ok == 33);
}

TEST_CASE("ProPak6 SPAN captures frame completely", "[ins][data]") {
  const auto ppp_stream = read_file(shared_data("novatel/propak6-ins-ppp_stream.bin"));
  const Census ppp = run_census(ppp_stream);
  require_clean(ppp);
  CHECK(ppp.framer.garbage_bytes == 0);
  for (const auto& [name, n] :
       Counts{{"1465", 2289}, {"812", 2289}, {"42", 2288}, {"264", 115}, {"101", 115}}) {
    INFO(name);
    CHECK(ppp.by_name.at(name) == n);
  }
  CHECK(ppp.decode.unknown_message == 0);
  CHECK(ppp.framer.bytes_in == ppp_stream.size());

  // Offered whole, as `terrastat ins` does: write() takes what fits and the rest is offered
  // again, so every byte is counted once (864,872) and nothing is reported lost. The old
  // counter added each refused remainder and read 10,993,372 here.
  {
    terrastat::hal::novatel::Framer framer;
    terrastat::hal::novatel::Frame frame;
    std::span<const std::byte> rest(ppp_stream);
    std::uint64_t frames = 0;
    while (!rest.empty()) {
      rest = rest.subspan(framer.write(rest));
      while (framer.next(frame)) {
        ++frames;
      }
    }
    framer.finish();
    CHECK(ppp_stream.size() == 864872);
    CHECK(framer.stats().bytes_in == ppp_stream.size());
    CHECK(framer.stats().short_writes > 0);  // the 32 KiB buffer filled: back-pressure seen
    CHECK(framer.stats().truncated_bytes == 0);
    CHECK(frames == 2289U + 2289U + 2288U + 115U + 115U);
  }
  CHECK(ppp.decode.ok == 2289 + 2289 + 2288 + 115 + 115);
  const auto ppp_pcap = pcap_payload(shared_data("novatel/propak6-ins-ppp.pcap.gz"));
  CHECK((ppp_pcap.bytes == ppp_stream));

  const Census span = census_of_pcap("propak6-span-fix.pcap.gz");
  require_clean(span);
  CHECK(span.by_name.at("1465") == 1064);
  CHECK(span.by_name.at("812") == 5322);
  CHECK(span.by_name.at("264") == 1064);

  const Census basic = census_of_pcap("propak6-basic-fix.pcap.gz");
  require_clean(basic);
  CHECK(basic.by_name.at("42") == 2187);
  CHECK(basic.by_name.at("241") == 1988);  // BESTXYZ
}

TEST_CASE("swri ASCII test vectors frame with valid CRCs", "[ins][data]") {
  const auto text = read_file(shared_data("novatel/parser_test_vectors_ascii.txt"));
  const Census c = run_census(text);
  require_clean(c);
  CHECK(c.by_name == Counts{{"BESTPOSA", 3},
                            {"CORRIMUDATAA", 1},
                            {"INSCOVA", 1},
                            {"INSPVAA", 1},
                            {"INSSTDEVA", 1},
                            {"BESTXYZA", 1},
                            {"HEADING2A", 2},
                            {"DUALANTENNAHEADINGA", 2}});
  // The NMEA sentences in the file ($GPGGA, $GPGSV, $GPHDT) are text, not NovAtel frames.
  CHECK(c.framer.garbage_bytes == 0);
  CHECK(c.framer.text_bytes > 0);
}

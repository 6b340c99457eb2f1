// terrastat ins on NovAtel packet captures (label data): the stream rebuilt from a pcapng of
// TCP output equals the shipped byte stream the capture was derived from, byte count and log
// counts alike; the same capture gzip-compressed gives the same; a capture with TCP
// retransmissions yields the stream the receiver sent (33 logs of each kind: the analysis in
// test/ins/novatel_logs_data_test.cpp), not the naive concatenation; a cut gzip is an error.
#include <zlib.h>

#include <catch2/catch.hpp>
#include <string>

#include "test/cli/cli_fixture.hpp"
#include "test/support/shared_data.hpp"

namespace {

using terrastat::test::CliFixture;
using terrastat::test::read_text;
using terrastat::test::run_terrastat;
using terrastat::test::shared_data;

std::string data(const char* rel) { return shared_data(rel).string(); }

// The value of "key": up to the next top-level ',' or '}' (objects kept whole).
std::string json_value(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  REQUIRE(at != std::string::npos);
  std::size_t i = at + key.size() + 3;
  const std::size_t from = i;
  int depth = 0;
  for (; i < json.size(); ++i) {
    depth += json[i] == '{' ? 1 : (json[i] == '}' ? -1 : 0);
    if (depth < 0 || (depth == 0 && json[i] == ',')) {
      break;
    }
    if (depth == 0 && json[i] == '}') {
      ++i;
      break;
    }
  }
  return json.substr(from, i - from);
}

void gzip_to(const std::string& bytes, const std::string& path) {
  gzFile f = gzopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  REQUIRE(gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size())) ==
          static_cast<int>(bytes.size()));
  REQUIRE(gzclose(f) == Z_OK);
}

}  // namespace

TEST_CASE("ins reads NovAtel captures: pcapng, gzip, TCP retransmissions", "[cli][data]") {
  CliFixture fx;
  const auto stream = run_terrastat({"ins", data("novatel/corrimudata_stream.bin"), "--json"});
  const auto capture = run_terrastat({"ins", data("novatel/corrimudata.pcap"), "--json"});
  REQUIRE(stream.exit_code == 0);
  REQUIRE(capture.exit_code == 0);
  CHECK(json_value(capture.out, "bytes") == json_value(stream.out, "bytes"));
  CHECK(json_value(capture.out, "messages") == json_value(stream.out, "messages"));
  CHECK(json_value(capture.out, "capture_gaps") == "0");

  gzip_to(read_text(data("novatel/corrimudata.pcap")), fx.at("c.pcap.gz"));
  const auto gz = run_terrastat({"ins", fx.at("c.pcap.gz"), "--json"});
  REQUIRE(gz.exit_code == 0);
  CHECK(json_value(gz.out, "messages") == json_value(stream.out, "messages"));
  // Negative control: the compressed file cut short is an error naming gzip, exit 1.
  const std::string whole = read_text(fx.at("c.pcap.gz"));
  terrastat::test::write_bytes(fx.dir / "cut.pcap.gz", whole.substr(0, whole.size() / 2));
  const auto cut = run_terrastat({"ins", fx.at("cut.pcap.gz")});
  CHECK(cut.exit_code == 1);
  CHECK(cut.err.find("gzip") != std::string::npos);

  // Ten segments repeat 60 bytes each: the reassembled stream is 600 bytes shorter than the
  // shipped concatenation and holds 33 PSRDOP2 (id 1163), not 43.
  const auto fix =
      run_terrastat({"ins", data("novatel/bestpos-bestvel-psrdop2-sync.pcap"), "--json"});
  const auto naive =
      run_terrastat({"ins", data("novatel/bestpos-bestvel-psrdop2-sync_stream.bin"), "--json"});
  REQUIRE(fix.exit_code == 0);
  CHECK(std::stol(json_value(fix.out, "bytes")) + 600 == std::stol(json_value(naive.out, "bytes")));
  CHECK(json_value(fix.out, "messages") == "{\"BESTPOS\":33,\"id 1163\":33,\"id 99\":33}");
}

// The command-line rule on the real captures (../shared/data, label data): captures of the
// wrong kind, truncated and bit-flipped captures, model mismatches, a mostly corrupted
// NovAtel stream, and outputs to full or unwritable destinations next to existing files.
#include <catch2/catch.hpp>

#include "test/cli/cli_fixture.hpp"
#include "test/support/shared_data.hpp"

namespace {

using terrastat::test::CliCase;
using terrastat::test::CliFixture;
using terrastat::test::read_text;
using terrastat::test::run_terrastat;
using terrastat::test::shared_data;
using terrastat::test::write_bytes;

std::string data(const char* rel) { return shared_data(rel).string(); }

}  // namespace

TEST_CASE("decode and map on real captures: wrong kinds, damage, mismatches", "[cli][data]") {
  CliFixture fx;
  const std::string vlp16 = data("velodyne/vlp-16-test-90deg-1-50-frames.pcap");
  const std::string hdl32 = data("velodyne/sample_velodyne_hdl32.pcap");
  const std::string novatel_pcap = data("novatel/bestpos-bestvel-psrdop2-sync.pcap");
  const std::string capture = read_text(hdl32);
  std::string flipped = capture;
  flipped[0] = static_cast<char>(flipped[0] ^ 0x40);
  write_bytes(fx.dir / "hdl32-header-flip.pcap", flipped);
  write_bytes(fx.dir / "hdl32-header-only.pcap", capture.substr(0, 24));
  terrastat::test::check_cases(
      fx,
      {
          {"decode: factory byte HDL-32E, VLP-16 timing",
           {"decode", vlp16},
           1,
           "do not fit HDL-32E (factory byte)"},
          {"decode: --model VLP-32C on VLP-16 data",
           {"decode", vlp16, "--model", "VLP-32C"},
           1,
           "do not fit VLP-32C (--model)"},
          {"decode: NovAtel TCP capture",
           {"decode", novatel_pcap},
           1,
           "no Velodyne points decoded"},
          {"decode: pcap header only",
           {"decode", "{W}/hdl32-header-only.pcap"},
           1,
           "no Velodyne points decoded"},
          {"decode: magic bit flipped", {"decode", "{W}/hdl32-header-flip.pcap"}, 1, "decode: "},
          {"decode: calibration of an unsupported model",
           {"decode", hdl32, "--calibration", data("velodyne/calibration/VLS128.yaml")},
           1,
           "unsupported model"},
          {"decode: CSV to a full disk, existing kept",
           {"decode", hdl32, "--csv", "{W}/out/old.csv"},
           1,
           "File too large",
           {.stdout_path = "", .fsize_limit = 100000, .as_limit = -1, .timeout_s = 60}},
          {"decode: binary to /dev/full",
           {"decode", hdl32, "--bin", "/dev/full"},
           1,
           "No space left"},
          {"decode: CSV into a folder under a file",
           {"decode", hdl32, "--csv", "{W}/afile/x.csv"},
           1,
           "--csv"},
          {"map: capture without Velodyne traffic",
           {"map", novatel_pcap, "--out", "{W}/out"},
           1,
           "nothing to map"},
          {"map: output folder under a file", {"map", hdl32, "--out", "{W}/afile/m"}, 1, "--out"},
          {"map: configuration is a folder",
           {"map", hdl32, "--out", "{W}/out", "--config", "{W}/adir"},
           1,
           "is a directory"},
          {"map: empty configuration",
           {"map", hdl32, "--out", "{W}/out", "--config", "{W}/empty"},
           1,
           "empty configuration"},
      });
  // The right model decodes; a CSV export replaces the existing file whole.
  const auto ok =
      run_terrastat(fx.expand({"decode", vlp16, "--model", "VLP-16", "--csv", "{W}/out/old.csv"}));
  CHECK(ok.exit_code == 0);
  CHECK(read_text(fx.dir / "out/old.csv").rfind("scan,t_ns,x,y,z", 0) == 0);
}

TEST_CASE("ins on real streams: pcaps, corrupted frames, full outputs", "[cli][data]") {
  CliFixture fx;
  const std::string stream = read_text(data("novatel/propak6-ins-ppp_stream.bin"));
  // Flip one byte in (almost) every frame: the CRC fails for each.
  std::string damaged = stream;
  for (std::size_t i = 40; i < damaged.size(); i += 97) {
    damaged[i] = static_cast<char>(damaged[i] ^ 0x5A);
  }
  write_bytes(fx.dir / "ppp-damaged.bin", damaged);
  write_bytes(fx.dir / "ppp-truncated.bin", stream.substr(0, stream.size() / 3 + 5));
  terrastat::test::check_cases(
      fx, {
              {"a NovAtel capture from another port",
               {"ins", data("novatel/corrimudata.pcap"), "--port", "3002"},
               1,
               "no TCP or UDP payload to or from port 3002"},
              {"most frames fail their CRC",
               {"ins", "{W}/ppp-damaged.bin"},
               1,
               "failed their CRC or length check"},
              {"a Velodyne capture",
               {"ins", data("velodyne/sample_velodyne_hdl32.pcap")},
               1,
               "no TCP or UDP payload to or from port 3001"},
              {"CSV to a full disk, existing kept",
               {"ins", data("novatel/propak6-ins-ppp_stream.bin"), "--csv", "{W}/out/old.csv"},
               1,
               "File too large",
               {.stdout_path = "", .fsize_limit = 20000, .as_limit = -1, .timeout_s = 60}},
              {"CSV to /dev/full",
               {"ins", data("novatel/propak6-ins-ppp_stream.bin"), "--csv", "/dev/full"},
               1,
               "No space left"},
          });
  // A stream cut in the middle of a frame is still a stream: the tail is counted as
  // truncated, the command succeeds.
  const auto cut = run_terrastat(fx.expand({"ins", "{W}/ppp-truncated.bin", "--json"}));
  CHECK(cut.exit_code == 0);
  CHECK(cut.out.find("\"truncated_bytes\":0,") == std::string::npos);
  const auto ok = run_terrastat(
      fx.expand({"ins", data("novatel/propak6-ins-ppp_stream.bin"), "--csv", "{W}/out/old.csv"}));
  CHECK(ok.exit_code == 0);
  CHECK(read_text(fx.dir / "out/old.csv").rfind("t_gps_ns,", 0) == 0);
}

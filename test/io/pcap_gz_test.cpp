// `replay --pcap` and `decode` read a gzip-compressed capture to the same maps and points
// as the plain capture; a cut .gz is an error naming gzip, not a shorter capture.
#include <zlib.h>
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "test/cli/cli_driver.hpp"
#include "test/io/ingest_drive.hpp"

namespace fs = std::filesystem;
using namespace terrastat;
using namespace terrastat::test;

namespace {

void gzip_file(const fs::path& from, const fs::path& to) {
  std::ifstream in(from, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  gzFile f = gzopen(to.c_str(), "wb");
  REQUIRE(f != nullptr);
  REQUIRE(gzwrite(f, bytes.data(), static_cast<unsigned>(bytes.size())) ==
          static_cast<int>(bytes.size()));
  REQUIRE(gzclose(f) == Z_OK);
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("replay --pcap of a .pcap.gz builds the plain capture's maps", "[io][pcap]") {
  Drive& d = drive();
  const fs::path pcap = d.dir / "wire.pcap";
  const fs::path ins = d.dir / "wire-ins.bin";
  REQUIRE(run_terrastat({"simulate", "--pcap", pcap.string(), "--ins", ins.string(), "--length",
                         "2", "--quiet"})
              .exit_code == 0);
  gzip_file(pcap, d.dir / "wire.pcap.gz");
  CHECK(fs::file_size(d.dir / "wire.pcap.gz") < fs::file_size(pcap));  // really compressed
  const auto plain = run_terrastat({"replay", "--pcap", pcap.string(), "--ins", ins.string(),
                                    "--out", (d.dir / "wire-plain").string()});
  const auto gz = run_terrastat({"replay", "--pcap", (d.dir / "wire.pcap.gz").string(), "--ins",
                                 ins.string(), "--out", (d.dir / "wire-gz").string()});
  REQUIRE(plain.exit_code == 0);
  REQUIRE(gz.exit_code == 0);
  for (const char* f : {"terrain.tstat", "traversability.tstat"}) {
    const std::string a = file_bytes(d.dir / "wire-plain" / f);
    CHECK(a.size() > 1000);
    CHECK(a == file_bytes(d.dir / "wire-gz" / f));
  }
  // decode reports the same points from both.
  const auto da = run_terrastat({"decode", pcap.string(), "--json"});
  const auto db = run_terrastat({"decode", (d.dir / "wire.pcap.gz").string(), "--json"});
  REQUIRE(da.exit_code == 0);
  const auto without_file = [](std::string s) {  // the summaries differ only in "file"
    const auto at = s.find("\"file\":");
    return at == std::string::npos ? s : s.erase(at, s.find(',', at) - at);
  };
  CHECK(without_file(da.out).find("\"points\":") != std::string::npos);
  CHECK(without_file(da.out) == without_file(db.out));
  // A cut .gz is an error naming gzip, not a shorter capture.
  const std::string z = file_bytes(d.dir / "wire.pcap.gz");
  std::ofstream(d.dir / "cut.pcap.gz", std::ios::binary) << z.substr(0, z.size() / 2);
  const auto cut = run_terrastat({"decode", (d.dir / "cut.pcap.gz").string()});
  CHECK(cut.exit_code == 1);
  CHECK(cut.err.find("gzip") != std::string::npos);
}

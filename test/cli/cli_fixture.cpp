#include "test/cli/cli_fixture.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <random>

namespace terrastat::test {

namespace fs = std::filesystem;

CliFixture::CliFixture() : dir(fs::temp_directory_path() / ("cli-" + std::to_string(::getpid()))) {
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  fs::create_directories(dir / "adir");
  REQUIRE(
      run_terrastat({"simulate", "--length", "0.3", "--out", at("seq.tsq"), "--quiet"}).exit_code ==
      0);
  REQUIRE(
      run_terrastat({"replay", at("seq.tsq"), "--extent", "10", "--out", at("rep")}).exit_code ==
      0);
  fs::rename(dir / "rep" / "terrain.tstat", dir / "terrain.tstat");
  fs::rename(dir / "rep" / "traversability.tstat", dir / "traversability.tstat");
  fs::remove_all(dir / "rep");
  const std::string seq = read_text(dir / "seq.tsq");
  const std::string map = read_text(dir / "terrain.tstat");
  write_bytes(dir / "empty", "");
  std::mt19937 rng(17);  // fixed seed: the same "random" file every run
  std::string random(20000, '\0');
  for (char& c : random) {
    c = static_cast<char>(rng() & 0xFFU);
  }
  write_bytes(dir / "random.bin", random);
  write_bytes(dir / "seq-truncated.tsq", seq.substr(0, 1000));
  write_bytes(dir / "seq-cut.tsq", seq.substr(0, seq.size() - 12));  // without the end record
  std::string flipped = seq;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x10);  // a bit of the mount's z
  write_bytes(dir / "seq-header-flip.tsq", flipped);
  flipped = seq;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x01);
  write_bytes(dir / "seq-batch-flip.tsq", flipped);
  write_bytes(dir / "map-truncated.tstat", map.substr(0, map.size() / 2));
  std::string map_flip = map;
  map_flip[map.size() / 2] = static_cast<char>(map_flip[map.size() / 2] ^ 0x01);
  write_bytes(dir / "map-flip.tstat", map_flip);
  write_bytes(dir / "afile", "a regular file where a folder is expected\n");
  write_bytes(dir / "big.toml",
              "[global_tiles]\nterrain_pool_tiles = 2048\nterrain_memory_budget_mib = 4200\n");
  // Outputs that exist before the runs: no failed run may touch them.
  for (const char* name :
       {"old.csv", "old.bin", "old.tsq", "old-elevation.png", "old-sigma.png", "old-cost.png"}) {
    write_bytes(dir / "out" / name, std::string("OLD ") + name + "\n");
  }
}

CliFixture::~CliFixture() { fs::remove_all(dir); }

std::vector<std::string> CliFixture::expand(const std::vector<std::string>& args) const {
  std::vector<std::string> out;
  for (std::string a : args) {
    for (auto p = a.find("{W}"); p != std::string::npos; p = a.find("{W}")) {
      a.replace(p, 3, dir.string());
    }
    out.push_back(a);
  }
  return out;
}

void check_cases(const CliFixture& fx, const std::vector<CliCase>& cases) {
  for (const CliCase& c : cases) {
    const Snapshot before = snapshot(fx.dir);
    const RunResult r = run_terrastat(fx.expand(c.args), c.options);
    INFO(c.what << "\n  stderr: " << r.err << "  stdout: " << r.out.substr(0, 300));
    CHECK_FALSE(r.timed_out);
    CHECK(r.signal == 0);  // no crash, no abort
    CHECK(r.exit_code == c.rc);
    CHECK(r.err.find(c.err) != std::string::npos);
    if (c.rc != 0) {
      CHECK(snapshot(fx.dir) == before);  // nothing changed, nothing left behind
    }
    if (c.rc == 2) {
      CHECK(r.out.empty());  // usage errors go to stderr only
    }
  }
}

}  // namespace terrastat::test

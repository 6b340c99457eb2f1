#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "tools/sim/drive.hpp"
#include "tools/sim/sequence_file.hpp"

namespace fs = std::filesystem;

TEST_CASE("a sequence file reads back exactly and refuses damage", "[sequence]") {
  terrastat::sim::DriveConfig cfg;
  cfg.length_m = 1.0;
  const auto seq = terrastat::sim::simulate_drive(terrastat::sim::Scene::demo(),
                                                  terrastat::sim::LidarModel::vlp16(), cfg);
  REQUIRE(seq.batches.size() == 25);
  const std::string path =
      (fs::temp_directory_path() / ("seq-" + std::to_string(::getpid()) + ".tsq")).string();
  REQUIRE(terrastat::sim::write_sequence(seq, path).empty());
  terrastat::sim::Sequence back;
  REQUIRE(terrastat::sim::read_sequence(path, back).empty());
  REQUIRE(back.batches.size() == seq.batches.size());
  CHECK(back.mount.z == seq.mount.z);
  for (std::size_t i = 0; i < seq.batches.size(); ++i) {
    const auto& a = seq.batches[i];
    const auto& b = back.batches[i];
    REQUIRE(a.points.size() == b.points.size());
    CHECK(std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(a.points[0])) ==
          0);
    CHECK(a.reported.roll == b.reported.roll);
    CHECK(a.truth.z == b.truth.z);
  }
  // Flip one byte in the middle: the batch holding it fails its checksum.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(path) / 2));
    f.put('\x5a');
  }
  terrastat::sim::Sequence bad;
  CHECK(terrastat::sim::read_sequence(path, bad).find("checksum") != std::string::npos);
  fs::resize_file(path, 100);
  terrastat::sim::Sequence cut;
  CHECK_FALSE(terrastat::sim::read_sequence(path, cut).empty());
  fs::remove(path);
}

TEST_CASE("a sequence cut at a batch boundary or with a damaged header is refused", "[sequence]") {
  terrastat::sim::DriveConfig cfg;
  cfg.length_m = 0.3;
  auto seq = terrastat::sim::simulate_drive(terrastat::sim::Scene::demo(),
                                            terrastat::sim::LidarModel::vlp16(), cfg);
  const std::string path =
      (fs::temp_directory_path() / ("seq2-" + std::to_string(::getpid()) + ".tsq")).string();
  REQUIRE(terrastat::sim::write_sequence(seq, path).empty());
  const auto size = fs::file_size(path);
  auto read_error = [&] {
    terrastat::sim::Sequence s;
    return terrastat::sim::read_sequence(path, s);
  };
  // Without the 12-byte end record the file ends exactly after the last batch: once that
  // was read as a shorter drive; now it is reported as truncated.
  fs::resize_file(path, size - 12);
  CHECK(read_error().find("without its end record") != std::string::npos);
  REQUIRE(terrastat::sim::write_sequence(seq, path).empty());
  auto poke = [&](std::streamoff at, char v) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(at);
    f.put(v);
  };
  poke(16 + 2 * 8 + 3, '\x7f');  // inside the mount's z: the header checksum catches it
  CHECK(read_error().find("header checksum") != std::string::npos);
  REQUIRE(terrastat::sim::write_sequence(seq, path).empty());
  poke(8, '\x01');  // version 1: no header checksum, no end record
  CHECK(read_error().find("version 1") != std::string::npos);
  // A NaN mount written by a buggy producer is refused on read (it gave "0 mapped").
  seq.mount.z = std::nan("");
  REQUIRE(terrastat::sim::write_sequence(seq, path).empty());
  CHECK(read_error().find("implausible lidar mount") != std::string::npos);
  // Writing never replaces a device node or a folder.
  CHECK_FALSE(terrastat::sim::write_sequence(seq, "/dev/null").empty());
  CHECK_FALSE(terrastat::sim::write_sequence(seq, fs::temp_directory_path().string()).empty());
  fs::remove(path);
}

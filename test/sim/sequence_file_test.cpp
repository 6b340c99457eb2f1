#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <span>
#include <vector>

#include "core/common/byte_io.hpp"
#include "core/common/le_bytes.hpp"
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

namespace {

// Serves bytes from memory and records the largest read() request, i.e. the largest buffer
// the reader had to hold before knowing whether the data is there.
class MeasuringSource final : public terrastat::ByteSource {
 public:
  explicit MeasuringSource(std::span<const std::byte> data) : data_(data) {}
  std::size_t read(std::span<std::byte> out) noexcept override {
    largest = std::max(largest, out.size());
    const std::size_t n = std::min(out.size(), data_.size() - at_);
    std::memcpy(out.data(), data_.data() + at_, n);
    at_ += n;
    return n;
  }
  std::size_t largest = 0;

 private:
  std::span<const std::byte> data_;
  std::size_t at_ = 0;
};

class VectorSink final : public terrastat::ByteSink {
 public:
  bool write(std::span<const std::byte> data) noexcept override {
    bytes.insert(bytes.end(), data.begin(), data.end());
    return true;
  }
  std::vector<std::byte> bytes;
};

}  // namespace

TEST_CASE("a corrupt point count costs the file's size, not the count's", "[sequence]") {
  terrastat::sim::DriveConfig cfg;
  cfg.length_m = 0.1;
  const auto seq = terrastat::sim::simulate_drive(terrastat::sim::Scene::demo(),
                                                  terrastat::sim::LidarModel::vlp16(), cfg);
  VectorSink file;
  REQUIRE(terrastat::sim::encode_sequence(seq, file));
  // The first batch's point count sits after the 68-byte header and the 4-byte batch tag;
  // the largest count the format allows (2^22 points) asks for 128 MiB of body.
  constexpr std::size_t kCountAt = 64 + 4 + 4;
  const auto count = static_cast<std::uint32_t>(terrastat::sim::kMaxPointsPerBatch);
  REQUIRE(file.bytes.size() < (std::size_t{1} << 20));
  terrastat::le::put<std::uint32_t>(file.bytes, kCountAt, count);
  MeasuringSource src(file.bytes);
  terrastat::sim::Sequence out;
  CHECK(terrastat::sim::decode_sequence(src, out) == "batch 0: truncated batch");
  // The body is read in 1 MiB steps; before, one read asked for the whole 128 MiB (the
  // negative control: with kMaxPointsPerBatch points the request was 2^22 × 32 bytes).
  CHECK(src.largest <= std::size_t{1} << 20);
}

// Atomic map files on a real file system: commit replaces the whole file, an abandoned
// write leaves the old file and no temporary behind, and load refuses a damaged file;
// writes are buffered; a full disk or a kill mid-save never harms the destination.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <string>

#include "core/terrain/map_file.hpp"
#include "hal/storage/atomic_file.hpp"
#include "hal/storage/file_source.hpp"
#include "test/storage/faulty_file_ops.hpp"

namespace fs = std::filesystem;

namespace {

fs::path scratch() {
  fs::path p = fs::temp_directory_path() / ("terrastat-storage-" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) {
    ++n;
  }
  return n;
}

terrastat::GlobalTerrainMap small_map(double z) {
  terrastat::GlobalMapConfig c;
  c.extent_x_m = 4.0;
  c.extent_y_m = 4.0;
  c.resolution_m = 1.0;
  terrastat::GlobalTerrainMap m(c);
  m.mutable_cells()[5].add(z, 2.0);
  return m;
}

}  // namespace

TEST_CASE("a committed map file replaces the old one whole", "[storage]") {
  const fs::path dir = scratch();
  const std::string path = (dir / "map.tstat").string();
  for (const double z : {1.0, 2.0}) {
    terrastat::hal::AtomicFileSink sink(path);
    REQUIRE(sink.is_open());
    REQUIRE(terrastat::save_terrain_map(small_map(z), sink));
    REQUIRE(sink.commit());
  }
  CHECK(entries(dir) == 1);
  terrastat::hal::FileSource src(path);
  const auto loaded = terrastat::load_terrain_map(src);
  REQUIRE(loaded.map != nullptr);
  CHECK(loaded.map->cells()[5].mean() == 2.0);
  fs::remove_all(dir);
}

TEST_CASE("an abandoned write leaves the old file and no temporary", "[storage]") {
  const fs::path dir = scratch();
  const std::string path = (dir / "map.tstat").string();
  {
    terrastat::hal::AtomicFileSink sink(path);
    REQUIRE(terrastat::save_terrain_map(small_map(1.0), sink));
    REQUIRE(sink.commit());
  }
  {
    terrastat::hal::AtomicFileSink sink(path);
    REQUIRE(terrastat::save_terrain_map(small_map(7.0), sink));
    // destroyed without commit: as if the process died mid-save
  }
  CHECK(entries(dir) == 1);
  terrastat::hal::FileSource src(path);
  const auto loaded = terrastat::load_terrain_map(src);
  REQUIRE(loaded.map != nullptr);
  CHECK(loaded.map->cells()[5].mean() == 1.0);
  fs::remove_all(dir);
}

TEST_CASE("a truncated file on disk is refused with a clear message", "[storage]") {
  const fs::path dir = scratch();
  const std::string path = (dir / "map.tstat").string();
  {
    terrastat::hal::AtomicFileSink sink(path);
    REQUIRE(terrastat::save_terrain_map(small_map(1.0), sink));
    REQUIRE(sink.commit());
  }
  fs::resize_file(path, fs::file_size(path) - 10);
  terrastat::hal::FileSource src(path);
  const auto loaded = terrastat::load_terrain_map(src);
  CHECK(loaded.map == nullptr);
  CHECK(loaded.error.find("truncated") != std::string::npos);
  terrastat::hal::FileSource missing((dir / "nope").string());
  CHECK_FALSE(missing.is_open());
  CHECK(terrastat::load_terrain_map(missing).map == nullptr);
  fs::remove_all(dir);
}

TEST_CASE("a sink in a folder that does not exist reports it", "[storage]") {
  terrastat::hal::AtomicFileSink sink("/nonexistent-terrastat-dir/map.tstat");
  CHECK_FALSE(sink.is_open());
  CHECK_FALSE(sink.commit());
  CHECK(sink.error().find("cannot create") != std::string::npos);
}

TEST_CASE("the sink writes in buffer-sized calls, not one per record", "[storage]") {
  const fs::path dir = scratch();
  const std::string path = (dir / "big.tstat").string();
  terrastat::GlobalMapConfig c;
  c.extent_x_m = c.extent_y_m = 100.0;
  c.resolution_m = 0.25;  // 400 × 400 cells: 5.1 MB of records
  const terrastat::GlobalTerrainMap m(c);
  terrastat::hal::AtomicFileSink sink(path);
  REQUIRE(terrastat::save_terrain_map(m, sink));
  REQUIRE(sink.commit());
  const auto bytes = fs::file_size(path);
  CHECK(bytes == terrastat::kMapHeaderBytes + std::uintmax_t{32} * 160000 + 4);
  // One call per MiB (rounded up); the unbuffered writer made one per record (160 002).
  CHECK(sink.write_calls() == (bytes + (1U << 20U) - 1) >> 20U);
  fs::remove_all(dir);
}

TEST_CASE("a full disk fails the save, keeps the old file and leaves no temporary", "[storage]") {
  const fs::path dir = scratch();
  const std::string path = (dir / "map.tstat").string();
  {
    terrastat::hal::AtomicFileSink sink(path);
    REQUIRE(terrastat::save_terrain_map(small_map(1.0), sink));
    REQUIRE(sink.commit());
  }
  terrastat::test::FaultyFileOps ops;
  ops.write_errno = ENOSPC;
  {
    terrastat::hal::AtomicFileSink sink(path, ops, 64);  // small buffer: fails mid-save
    CHECK_FALSE(terrastat::save_terrain_map(small_map(7.0), sink));
    CHECK_FALSE(sink.commit());
    CHECK(sink.error().find("No space left") != std::string::npos);
  }
  CHECK(entries(dir) == 1);
  terrastat::hal::FileSource src(path);
  const auto loaded = terrastat::load_terrain_map(src);
  REQUIRE(loaded.map != nullptr);
  CHECK(loaded.map->cells()[5].mean() == 1.0);
  fs::remove_all(dir);
}

TEST_CASE("a kill at any call of a save leaves the old file or the new one, whole", "[storage]") {
  const fs::path dir = scratch();
  const std::string path = (dir / "map.tstat").string();
  bool saw_new = false;
  for (std::uint64_t n = 0; n < 40 && !saw_new; ++n) {
    {
      terrastat::hal::AtomicFileSink sink(path);
      REQUIRE(terrastat::save_terrain_map(small_map(1.0), sink));
      REQUIRE(sink.commit());
    }
    terrastat::test::FaultyFileOps ops;
    ops.die_after = n;
    {
      terrastat::hal::AtomicFileSink sink(path, ops, 128);
      (void)terrastat::save_terrain_map(small_map(7.0), sink);
      (void)sink.commit();
    }
    // A killed run may leave its temporary (the next FileTileStore::open removes it); the
    // destination is never partial.
    terrastat::hal::FileSource src(path);
    const auto loaded = terrastat::load_terrain_map(src);
    INFO("killed after call " << n);
    REQUIRE(loaded.map != nullptr);
    const double mean = loaded.map->cells()[5].mean();
    REQUIRE((mean == 1.0 || mean == 7.0));
    saw_new = mean == 7.0;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path() != fs::path(path)) {
        fs::remove(e.path());
      }
    }
  }
  CHECK(saw_new);
  fs::remove_all(dir);
}

namespace {

// A file source that counts its read() calls.
class CountingSource final : public terrastat::ByteSource {
 public:
  explicit CountingSource(const std::string& path) : file_(path) {}
  std::size_t read(std::span<std::byte> out) noexcept override {
    ++reads;
    return file_.read(out);
  }
  [[nodiscard]] std::optional<std::uint64_t> remaining() const noexcept override {
    return file_.remaining();
  }
  int reads = 0;

 private:
  terrastat::hal::FileSource file_;
};

}  // namespace

TEST_CASE("a header claiming more cells than the file holds is refused before allocating",
          "[storage]") {
  const fs::path dir = scratch();
  const std::string path = (dir / "claims.tstat").string();
  {
    terrastat::hal::AtomicFileSink sink(path);
    REQUIRE(terrastat::save_terrain_map(small_map(1.0), sink));
    REQUIRE(sink.commit());
  }
  // The largest grid a header may claim (2^24 cells, 512 MiB of 32-byte terrain records),
  // with a payload size that agrees with it, in a file of a few hundred bytes.
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    const std::uint32_t side = 4096;
    const std::uint64_t payload = std::uint64_t{side} * side * 32U;
    f.seekp(32);
    f.write(reinterpret_cast<const char*>(&side), 4);  // nx (little-endian host)
    f.write(reinterpret_cast<const char*>(&side), 4);  // ny
    f.seekp(48);
    f.write(reinterpret_cast<const char*>(&payload), 8);
  }
  REQUIRE(fs::file_size(path) < 1024);
  CountingSource src(path);
  REQUIRE(src.remaining() == fs::file_size(path));
  const auto loaded = terrastat::load_terrain_map(src);
  CHECK(loaded.map == nullptr);
  CHECK(loaded.error.find("shorter than its header's grid") != std::string::npos);
  // Refused from the header alone: no record was read, so the grid (allocated before the
  // first record) never was. Before the check the loader allocated 512 MiB, then read
  // the first record and failed on it (the negative control: reads > 2).
  CHECK(src.reads <= 2);
  fs::remove_all(dir);
}

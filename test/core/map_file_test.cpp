// Map file: round trip, and refusal of every truncation and of single-bit corruption.
#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <vector>

#include "core/terrain/map_file.hpp"

namespace {

struct MemorySink final : terrastat::ByteSink {
  std::vector<std::byte> bytes;
  bool write(std::span<const std::byte> d) noexcept override {
    bytes.insert(bytes.end(), d.begin(), d.end());
    return true;
  }
};

struct MemorySource final : terrastat::ByteSource {
  std::span<const std::byte> bytes;
  std::size_t pos = 0;
  explicit MemorySource(std::span<const std::byte> b) : bytes(b) {}
  std::size_t read(std::span<std::byte> out) noexcept override {
    const std::size_t n = std::min(out.size(), bytes.size() - pos);
    std::memcpy(out.data(), bytes.data() + pos, n);
    pos += n;
    return n;
  }
};

terrastat::GlobalTerrainMap sample_map() {
  terrastat::GlobalMapConfig c;
  c.extent_x_m = 6.0;
  c.extent_y_m = 4.0;
  c.resolution_m = 0.5;
  c.center_x_m = -100.0;
  terrastat::GlobalTerrainMap m(c);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> z(812.0, 0.05);
  for (auto& cell : m.mutable_cells()) {
    const int n = static_cast<int>(rng() % 4);
    for (int i = 0; i < n; ++i) {
      cell.add(z(rng), 0.5 + static_cast<double>(rng() % 10));
    }
  }
  return m;
}

std::vector<std::byte> saved(const terrastat::GlobalTerrainMap& m) {
  MemorySink s;
  REQUIRE(terrastat::save_terrain_map(m, s));
  return s.bytes;
}

}  // namespace

TEST_CASE("a saved terrain map loads back bit for bit", "[mapfile]") {
  const auto m = sample_map();
  const auto bytes = saved(m);
  CHECK(bytes.size() == terrastat::kMapHeaderBytes + 32 * m.cells().size() + 4);
  MemorySource src(bytes);
  const auto loaded = terrastat::load_terrain_map(src);
  REQUIRE(loaded.map != nullptr);
  CHECK(loaded.error.empty());
  CHECK(loaded.map->origin() == m.origin());
  CHECK(loaded.map->nx() == m.nx());
  CHECK(loaded.map->resolution() == m.resolution());
  REQUIRE(loaded.map->cells().size() == m.cells().size());
  CHECK(std::memcmp(loaded.map->cells().data(), m.cells().data(), m.cells().size_bytes()) == 0);
}

TEST_CASE("every truncation of a map file is refused", "[mapfile]") {
  const auto bytes = saved(sample_map());
  for (std::size_t len = 0; len < bytes.size(); ++len) {
    MemorySource src(std::span<const std::byte>(bytes).first(len));
    const auto r = terrastat::load_terrain_map(src);
    INFO("length " << len);
    REQUIRE(r.map == nullptr);
    REQUIRE_FALSE(r.error.empty());
  }
}

TEST_CASE("a single flipped bit anywhere is refused", "[mapfile]") {
  const auto good = saved(sample_map());
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 400; ++trial) {
    auto bytes = good;
    const std::size_t at = rng() % bytes.size();
    bytes[at] ^= std::byte{static_cast<unsigned char>(1U << (rng() % 8))};
    MemorySource src(bytes);
    const auto r = terrastat::load_terrain_map(src);
    INFO("byte " << at);
    REQUIRE(r.map == nullptr);
  }
}

TEST_CASE("trailing bytes, wrong kind and absurd headers are refused with reasons", "[mapfile]") {
  auto bytes = saved(sample_map());
  bytes.push_back(std::byte{0});
  MemorySource trailing(bytes);
  CHECK(terrastat::load_terrain_map(trailing).error.find("after its checksum") !=
        std::string::npos);

  // A header claiming a huge grid must be refused before anything is allocated.
  auto huge = saved(sample_map());
  const std::uint32_t big = 1U << 20;
  std::memcpy(huge.data() + 32, &big, 4);
  std::memcpy(huge.data() + 36, &big, 4);
  MemorySource hs(huge);
  CHECK(terrastat::load_terrain_map(hs).error.find("impossible grid") != std::string::npos);

  auto other = saved(sample_map());
  other[16] = std::byte{2};  // kTraversability
  MemorySource os(other);
  CHECK(terrastat::load_terrain_map(os).error.find("another kind") != std::string::npos);

  std::vector<std::byte> junk(100, std::byte{0x41});
  MemorySource js(junk);
  CHECK(terrastat::load_terrain_map(js).error.find("bad magic") != std::string::npos);
}

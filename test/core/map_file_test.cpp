// Map file: round trip, and refusal of every truncation and of single-bit corruption.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "core/common/crc.hpp"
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

namespace {

const terrastat::MapGeodeticOrigin kOttawa{
    .set = true, .latitude_deg = 45.35, .longitude_deg = -75.92, .height_m = 78.25};

std::vector<std::byte> saved_with(const terrastat::GlobalTerrainMap& m,
                                  const terrastat::MapGeodeticOrigin& g) {
  MemorySink s;
  REQUIRE(terrastat::save_terrain_map(m, s, g));
  return s.bytes;
}

// Rewrites the header's bytes [at, at + 8) as a double and the trailer's CRC to match, so the
// reader's field checks (not its checksum) see the value.
std::vector<std::byte> with_field(std::vector<std::byte> b, std::size_t at, double v) {
  std::memcpy(b.data() + at, &v, 8);
  const std::uint32_t crc = terrastat::crc32_iso(std::span<const std::byte>(b).first(b.size() - 4));
  std::memcpy(b.data() + b.size() - 4, &crc, 4);
  return b;
}

// A version 1 file as the format was before the geodetic origin (the 64-byte header of
// map_file.hpp's version 1: the version 2 header's first 56 bytes, zeros to 64), built here
// byte by byte from a version 2 file of the same map: version 1, header size 64, the
// geodetic block cut out, the CRC over the rest.
std::vector<std::byte> as_version_1(const std::vector<std::byte>& v2) {
  std::vector<std::byte> b(v2.begin(), v2.begin() + 56);
  b.resize(64, std::byte{0});
  const std::uint32_t version = 1;
  const std::uint32_t header = 64;
  std::memcpy(b.data() + 8, &version, 4);
  std::memcpy(b.data() + 12, &header, 4);
  b.insert(b.end(), v2.begin() + 96, v2.end() - 4);
  const std::uint32_t crc = terrastat::crc32_iso(b);
  b.resize(b.size() + 4);
  std::memcpy(b.data() + b.size() - 4, &crc, 4);
  return b;
}

}  // namespace

TEST_CASE("the map frame's geodetic origin round-trips through the file", "[mapfile]") {
  const auto m = sample_map();
  const auto bytes = saved_with(m, kOttawa);
  CHECK(bytes.size() == 96 + 32 * m.cells().size() + 4);
  // The layout of map_file.hpp: flags at 56, latitude, longitude, height at 64, 72, 80.
  double lat = 0.0;
  std::memcpy(&lat, bytes.data() + 64, 8);
  CHECK(lat == 45.35);
  CHECK(static_cast<int>(bytes[56]) == 1);
  MemorySource src(bytes);
  const auto loaded = terrastat::load_terrain_map(src);
  REQUIRE(loaded.map != nullptr);
  CHECK(loaded.version == 2);
  CHECK(loaded.geodetic == kOttawa);
  CHECK(std::memcmp(loaded.map->cells().data(), m.cells().data(), m.cells().size_bytes()) == 0);
  // Without one: not set, all zero.
  const auto plain_bytes = saved(m);
  MemorySource plain(plain_bytes);
  const auto local = terrastat::load_terrain_map(plain);
  REQUIRE(local.map != nullptr);
  CHECK_FALSE(local.geodetic.set);
  CHECK(local.geodetic == terrastat::MapGeodeticOrigin{});
}

TEST_CASE("a version 1 map file (no geodetic origin) still loads", "[mapfile]") {
  const auto m = sample_map();
  const auto v1 = as_version_1(saved_with(m, kOttawa));
  CHECK(v1.size() == 64 + 32 * m.cells().size() + 4);
  MemorySource src(v1);
  const auto loaded = terrastat::load_terrain_map(src);
  INFO(loaded.error);
  REQUIRE(loaded.map != nullptr);
  CHECK(loaded.version == 1);
  CHECK_FALSE(loaded.geodetic.set);
  CHECK(loaded.map->origin() == m.origin());
  CHECK(std::memcmp(loaded.map->cells().data(), m.cells().data(), m.cells().size_bytes()) == 0);
  // Negative control: version 1 with a version 2 header size is refused.
  auto mixed = v1;
  mixed[12] = std::byte{96};
  MemorySource ms(mixed);
  CHECK(terrastat::load_terrain_map(ms).error.find("format version") != std::string::npos);
  // Every truncation of the old file is refused too.
  for (std::size_t len = 0; len < v1.size(); len += 7) {
    MemorySource cut(std::span<const std::byte>(v1).first(len));
    REQUIRE(terrastat::load_terrain_map(cut).map == nullptr);
  }
}

TEST_CASE("impossible geodetic origins are refused by the writer and the reader", "[mapfile]") {
  const auto m = sample_map();
  MemorySink sink;
  auto bad = kOttawa;
  bad.latitude_deg = 91.0;
  CHECK_FALSE(terrastat::save_terrain_map(m, sink, bad));
  bad = kOttawa;
  bad.height_m = std::nan("");
  MemorySink sink2;
  CHECK_FALSE(terrastat::save_terrain_map(m, sink2, bad));
  auto unset_nonzero = terrastat::MapGeodeticOrigin{};
  unset_nonzero.latitude_deg = 1.0;
  MemorySink sink3;
  CHECK_FALSE(terrastat::save_terrain_map(m, sink3, unset_nonzero));

  const auto good = saved_with(m, kOttawa);
  for (const auto& [at, value] : std::vector<std::pair<std::size_t, double>>{
           {64, 90.5}, {64, std::nan("")}, {72, -180.5}, {80, 2e5}, {80, INFINITY}}) {
    const auto b = with_field(good, at, value);
    MemorySource src(b);
    const auto r = terrastat::load_terrain_map(src);
    INFO("offset " << at << " value " << value << ": " << r.error);
    CHECK(r.map == nullptr);
    CHECK(r.error.find("impossible geodetic origin") != std::string::npos);
  }
  // An unknown flag bit, and a set origin's values with the flag cleared.
  auto flags = good;
  flags[56] = std::byte{3};
  const auto flags_b = with_field(flags, 88, 0.0);
  MemorySource fs(flags_b);
  CHECK(terrastat::load_terrain_map(fs).error.find("unknown flags") != std::string::npos);
  auto cleared = good;
  cleared[56] = std::byte{0};
  const auto cleared_b = with_field(cleared, 88, 0.0);
  MemorySource cs(cleared_b);
  CHECK(terrastat::load_terrain_map(cs).error.find("impossible geodetic origin") !=
        std::string::npos);
  // The limits themselves load (the poles, the antimeridian).
  for (const auto& [at, value] :
       std::vector<std::pair<std::size_t, double>>{{64, 90.0}, {64, -90.0}, {72, 180.0}}) {
    const auto b = with_field(good, at, value);
    MemorySource src(b);
    CHECK(terrastat::load_terrain_map(src).map != nullptr);
  }
}

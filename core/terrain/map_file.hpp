#pragma once
// The map file family: one versioned format for every persisted grid (global terrain map,
// global traversability map, ...). Layout, all little-endian:
//   header (64 bytes): magic "TSTATMAP", format version, header size, kind, record size,
//                      origin x/y (cells), nx, ny, resolution (m), payload bytes, reserved
//   payload: nx * ny fixed-size records, row-major from the origin
//   trailer: CRC-32 (ISO-HDLC) of header and payload
// Readers validate the header before trusting any size in it, and verify the CRC before
// handing out a map, so a truncated or corrupted file is refused whole.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "core/common/byte_io.hpp"
#include "core/terrain/global_terrain_map.hpp"

namespace terrastat {

inline constexpr std::uint32_t kMapFormatVersion = 1;
inline constexpr std::size_t kMapHeaderBytes = 64;

// Kinds 1 and 2 are grids (a whole dense map, or one tile of a tiled map: the same file);
// 3 and 4 are the manifests of tiled checkpoints (core/terrain/tile_directory.hpp).
enum class MapKind : std::uint32_t {
  kTerrain = 1,
  kTraversability = 2,
  kTerrainManifest = 3,
  kTraversabilityManifest = 4,
};

struct MapFileHeader {
  MapKind kind = MapKind::kTerrain;
  std::uint32_t record_bytes = 0;
  GridSpec grid;
};

// Streams one map file out: header, then exactly nx*ny records, then finish().
class MapFileWriter {
 public:
  MapFileWriter(ByteSink& sink, const MapFileHeader& header) noexcept;
  bool put_record(std::span<const std::byte> record) noexcept;
  // Writes the CRC. False if any write failed or the record count is not nx*ny.
  bool finish() noexcept;

 private:
  bool emit(std::span<const std::byte> bytes) noexcept;
  ByteSink& sink_;
  MapFileHeader header_;
  std::uint64_t records_ = 0;
  std::uint32_t crc_ = 0xFFFFFFFFU;
  bool ok_ = true;
};

// Streams one map file in. error() says why a step failed, in words for the operator.
class MapFileReader {
 public:
  MapFileReader(ByteSource& source, MapKind expected_kind, std::uint32_t expected_record_bytes);
  // Reads and validates the header.
  bool open() noexcept;
  [[nodiscard]] const MapFileHeader& header() const noexcept { return header_; }
  bool get_record(std::span<std::byte> out) noexcept;
  // Reads the trailer; true only if the CRC matches and no byte follows.
  bool finish() noexcept;
  [[nodiscard]] const std::string& error() const noexcept { return error_; }

 private:
  bool fail(const char* why) noexcept;
  bool take(std::span<std::byte> out) noexcept;
  ByteSource& source_;
  MapKind kind_;
  std::uint32_t record_bytes_;
  MapFileHeader header_;
  std::uint32_t crc_ = 0xFFFFFFFFU;
  std::string error_;
};

// Every cell of a grid as one fixed-size record: `encode(cell)` returns a
// std::array<std::byte, RecordBytes>.
template <std::size_t RecordBytes, class Cells, class Encode>
bool save_grid(ByteSink& sink, MapKind kind, const GridSpec& grid, const Cells& cells,
               Encode encode) noexcept {
  MapFileWriter w(sink, MapFileHeader{kind, static_cast<std::uint32_t>(RecordBytes), grid});
  for (const auto& c : cells) {
    if (!w.put_record(encode(c))) {
      return false;
    }
  }
  return w.finish();
}

template <class Map>
struct GridLoad {
  std::unique_ptr<Map> map;  // null on failure
  std::string error;
};

// Reads a grid file into a new Map(GridSpec); `decode(record, cell)` refuses a record that
// would put an invalid value into the map. Nothing is returned unless every record decoded
// and the CRC matched.
template <class Map, std::size_t RecordBytes, class Decode>
GridLoad<Map> load_grid(ByteSource& source, MapKind kind, Decode decode) {
  GridLoad<Map> out;
  MapFileReader r(source, kind, static_cast<std::uint32_t>(RecordBytes));
  if (!r.open()) {
    out.error = r.error();
    return out;
  }
  auto map = std::make_unique<Map>(r.header().grid);
  std::array<std::byte, RecordBytes> rec{};
  for (auto& c : map->mutable_cells()) {
    if (!r.get_record(rec)) {
      out.error = r.error();
      return out;
    }
    if (!decode(std::span<const std::byte>(rec), c)) {
      out.error = "map file holds an invalid cell record";
      return out;
    }
  }
  if (!r.finish()) {
    out.error = r.error();
    return out;
  }
  out.map = std::move(map);
  return out;
}

// One terrain cell as a kTerrain record (32 bytes: sw, swd, swd2 f64; zref f32; n u32), and
// back. decode refuses a record that would put NaN or a negative weight into a map.
inline constexpr std::size_t kTerrainRecordBytes = 32;
std::array<std::byte, kTerrainRecordBytes> encode_terrain_record(const CellStats& c) noexcept;
bool decode_terrain_record(std::span<const std::byte> r, CellStats& c) noexcept;

// Global terrain map as a kTerrain file (32-byte records as above).
bool save_terrain_map(const GlobalTerrainMap& map, ByteSink& sink) noexcept;

using TerrainMapLoad = GridLoad<GlobalTerrainMap>;
TerrainMapLoad load_terrain_map(ByteSource& source);

}  // namespace terrastat

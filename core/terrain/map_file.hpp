#pragma once
// The map file family: one versioned format for every persisted grid (global terrain map,
// global traversability map, ...). Layout, all little-endian:
//   header (96 bytes, version 2):
//      0  magic "TSTATMAP"          8  format version u32      12  header size u32
//     16  kind u32                 20  record size u32         24  origin x, y (cells) i32
//     32  nx, ny u32               40  resolution (m) f64      48  payload bytes u64
//     56  flags u32 (bit 0: the geodetic origin below is set; other bits 0)   60  0 u32
//     64  geodetic origin of the map frame, WGS-84: latitude (deg) f64, longitude (deg) f64,
//         height above the ellipsoid (m) f64          88  0 u64
//   payload: nx * ny fixed-size records, row-major from the origin
//   trailer: CRC-32 (ISO-HDLC) of header and payload
// Version 1 (64-byte header: bytes 0..55 as above, 56..63 zero; no geodetic origin) still
// loads, as a map without one. Writers write version 2.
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

inline constexpr std::uint32_t kMapFormatVersion = 2;
inline constexpr std::size_t kMapHeaderBytes = 96;    // the version written
inline constexpr std::size_t kMapHeaderBytesV1 = 64;  // version 1, still read

// Where the map frame (local ENU, docs/frames.md) sits on the Earth: the WGS-84 position
// of its origin, when the maps were built from an INS's geodetic poses (the first position
// its gate accepted). Not set for maps built from poses already in a local frame (a .tsq,
// a trajectory file). A set origin has latitude in [-90, 90], longitude in [-180, 180]
// and a finite height within ±100 km of the ellipsoid.
struct MapGeodeticOrigin {
  bool set = false;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;
  friend bool operator==(const MapGeodeticOrigin&, const MapGeodeticOrigin&) = default;
};
// True when `g` is unset with zero fields, or set within the ranges above.
bool valid_geodetic_origin(const MapGeodeticOrigin& g) noexcept;

// Kinds 1 and 2 are grids (a whole dense map, or one tile of a tiled map: the same file);
// 3 and 4 are the manifests of tiled checkpoints (core/terrain/tile_directory.hpp).
enum class MapKind : std::uint32_t {
  kTerrain = 1,
  kTraversability = 2,
  kTerrainManifest = 3,
  kTraversabilityManifest = 4,
};

struct MapFileHeader {
  MapFileHeader() = default;
  MapFileHeader(MapKind k, std::uint32_t record, const GridSpec& g,
                const MapGeodeticOrigin& geo = {}) noexcept
      : kind(k), record_bytes(record), grid(g), geodetic(geo) {}

  MapKind kind = MapKind::kTerrain;
  std::uint32_t record_bytes = 0;
  GridSpec grid;
  MapGeodeticOrigin geodetic;  // written as given (the writer refuses an invalid one)
  std::uint32_t version = kMapFormatVersion;  // reader: the file's version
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
               Encode encode, const MapGeodeticOrigin& geodetic = {}) noexcept {
  MapFileWriter w(sink,
                  MapFileHeader(kind, static_cast<std::uint32_t>(RecordBytes), grid, geodetic));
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
  MapGeodeticOrigin geodetic;  // the map frame's origin on the Earth, when the file has one
  std::uint32_t version = 0;   // the file's format version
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
  out.geodetic = r.header().geodetic;
  out.version = r.header().version;
  return out;
}

// One terrain cell as a kTerrain record (32 bytes: sw, swd, swd2 f64; zref f32; n u32), and
// back. decode refuses a record that would put NaN or a negative weight into a map.
inline constexpr std::size_t kTerrainRecordBytes = 32;
std::array<std::byte, kTerrainRecordBytes> encode_terrain_record(const CellStats& c) noexcept;
bool decode_terrain_record(std::span<const std::byte> r, CellStats& c) noexcept;

// Global terrain map as a kTerrain file (32-byte records as above), with the map frame's
// geodetic origin when it is known.
bool save_terrain_map(const GlobalTerrainMap& map, ByteSink& sink,
                      const MapGeodeticOrigin& geodetic = {}) noexcept;

using TerrainMapLoad = GridLoad<GlobalTerrainMap>;
TerrainMapLoad load_terrain_map(ByteSource& source);

}  // namespace terrastat

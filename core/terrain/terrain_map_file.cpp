// Global terrain map <-> kTerrain map file (format in map_file.hpp).
#include <cmath>

#include "core/common/le_bytes.hpp"
#include "core/terrain/map_file.hpp"

namespace terrastat {

std::array<std::byte, kTerrainRecordBytes> encode_terrain_record(const CellStats& c) noexcept {
  std::array<std::byte, kTerrainRecordBytes> r{};
  le::put<double>(r, 0, c.sw);
  le::put<double>(r, 8, c.swd);
  le::put<double>(r, 16, c.swd2);
  le::put<float>(r, 24, c.zref);
  le::put<std::uint32_t>(r, 28, c.n);
  return r;
}

// A record that passed the CRC can still be nonsense if it was written by a broken
// producer; refuse cells that would put NaN or a negative weight into a map.
bool decode_terrain_record(std::span<const std::byte> r, CellStats& c) noexcept {
  c.sw = le::get<double>(r, 0);
  c.swd = le::get<double>(r, 8);
  c.swd2 = le::get<double>(r, 16);
  c.zref = le::get<float>(r, 24);
  c.n = le::get<std::uint32_t>(r, 28);
  if (c.n == 0) {
    return c.sw == 0.0 && c.swd == 0.0 && c.swd2 == 0.0;
  }
  return std::isfinite(c.sw) && c.sw > 0.0 && std::isfinite(c.swd) && std::isfinite(c.swd2) &&
         c.swd2 >= 0.0 && std::isfinite(c.zref);
}

bool save_terrain_map(const GlobalTerrainMap& map, ByteSink& sink,
                      const MapGeodeticOrigin& geodetic) noexcept {
  return save_grid<kTerrainRecordBytes>(sink, MapKind::kTerrain, map.grid(), map.cells(),
                                        encode_terrain_record, geodetic);
}

TerrainMapLoad load_terrain_map(ByteSource& source) {
  return load_grid<GlobalTerrainMap, kTerrainRecordBytes>(source, MapKind::kTerrain,
                                                          decode_terrain_record);
}

}  // namespace terrastat

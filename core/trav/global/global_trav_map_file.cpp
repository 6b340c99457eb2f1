// Global traversability map <-> kTraversability map file (format in map_file.hpp).
#include <array>
#include <cmath>

#include "core/common/le_bytes.hpp"
#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"

namespace terrastat {

std::array<std::byte, kTravRecordBytes> encode_trav_record(const GlobalTravCell& c) noexcept {
  std::array<std::byte, kTravRecordBytes> r{};
  le::put<double>(r, 0, c.tau);
  le::put<double>(r, 8, c.variance);
  le::put<std::uint32_t>(r, 16, c.visits);
  le::put<std::uint32_t>(r, 20, 0U);
  return r;
}

// A record that passed the CRC is still refused if it would put NaN or an impossible
// probability into the map.
bool decode_trav_record(std::span<const std::byte> r, GlobalTravCell& c) noexcept {
  c.tau = le::get<double>(r, 0);
  c.variance = le::get<double>(r, 8);
  c.visits = le::get<std::uint32_t>(r, 16);
  c.reserved = 0;
  if (c.visits == 0) {
    return c.tau == 0.0 && c.variance == 0.0;
  }
  return c.tau >= 0.0 && c.tau <= 1.0 && std::isfinite(c.variance) && c.variance > 0.0;
}

bool save_trav_map(const GlobalTravMap& map, ByteSink& sink,
                   const MapGeodeticOrigin& geodetic) noexcept {
  return save_grid<kTravRecordBytes>(sink, MapKind::kTraversability, map.grid(), map.cells(),
                                     encode_trav_record, geodetic);
}

TravMapLoad load_trav_map(ByteSource& source) {
  return load_grid<GlobalTravMap, kTravRecordBytes>(source, MapKind::kTraversability,
                                                    decode_trav_record);
}

}  // namespace terrastat

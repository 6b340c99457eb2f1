#include "core/terrain/tile_grid.hpp"

#include <bit>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace terrastat {
namespace {

constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;

std::uint64_t mib_up(std::uint64_t bytes) noexcept { return (bytes + kMiB - 1) / kMiB; }

const char* check_shape(const TiledMapConfig& c) noexcept {
  if (!(c.resolution_m > 0.0) || !std::isfinite(c.resolution_m)) {
    return "resolution_m must be a positive number of metres";
  }
  if (c.tile_cells < 8 || c.tile_cells > 4096 ||
      !std::has_single_bit(static_cast<std::uint32_t>(c.tile_cells))) {
    return "tile_cells must be a power of two in 8..4096";
  }
  if (c.pool_tiles < 1 || c.pool_tiles > 65536) {
    return "pool_tiles must be 1..65536";
  }
  if (c.max_tiles < c.pool_tiles || c.max_tiles > (1U << 22U)) {
    return "max_tiles must be pool_tiles..4194304";
  }
  if (c.memory_budget_mib < 1 || c.memory_budget_mib > (std::uint64_t{1} << 30U)) {
    return "memory_budget_mib must be 1..2^30";
  }
  return nullptr;
}

}  // namespace

const char* to_string(TileDrop d) noexcept {
  switch (d) {
    case TileDrop::kPoolExhausted:
      return "pool exhausted (no store)";
    case TileDrop::kStoreWriteFailed:
      return "store write failed";
    case TileDrop::kStoreReadFailed:
      return "stored tile unreadable";
    case TileDrop::kDirectoryFull:
      return "max_tiles reached";
    case TileDrop::kInvalid:
      return "invalid value";
  }
  return "?";
}

const char* to_string(TileIo r) noexcept {
  switch (r) {
    case TileIo::kOk:
      return "ok";
    case TileIo::kAbsent:
      return "absent";
    case TileIo::kTooLarge:
      return "too large";
    case TileIo::kFailed:
      return "I/O error";
  }
  return "?";
}

TileMemory tile_memory(const TiledMapConfig& c, std::size_t cell_bytes,
                       std::size_t record_bytes) noexcept {
  const std::uint64_t area = std::uint64_t(c.tile_cells) * std::uint64_t(c.tile_cells);
  TileMemory m;
  m.pool = std::uint64_t{c.pool_tiles} * (area * cell_bytes + 24 /* slot, free list */);
  m.directory = TileDirectory::bytes_for(c.max_tiles);
  m.buffers = (kMapHeaderBytes + area * record_bytes + 4) + manifest_bytes(c.max_tiles);
  return m;
}

std::string check_tiled_config(const TiledMapConfig& c, const char* name, std::size_t cell_bytes,
                               std::size_t record_bytes) {
  std::ostringstream os;
  if (const char* why = check_shape(c)) {
    os << name << ": " << why;
    return os.str();
  }
  const TileMemory m = tile_memory(c, cell_bytes, record_bytes);
  if (m.total() > c.memory_budget_mib * kMiB) {
    os << name << ": needs " << mib_up(m.total()) << " MiB (pool " << mib_up(m.pool)
       << ", directory " << mib_up(m.directory) << ", buffers " << mib_up(m.buffers)
       << "), memory_budget_mib is " << c.memory_budget_mib;
    return os.str();
  }
  return {};
}

TiledMapConfig checked_tiled_config(const TiledMapConfig& c, const char* name,
                                    std::size_t cell_bytes, std::size_t record_bytes) {
  if (std::string why = check_tiled_config(c, name, cell_bytes, record_bytes); !why.empty()) {
    throw std::invalid_argument(why);
  }
  return c;
}

}  // namespace terrastat

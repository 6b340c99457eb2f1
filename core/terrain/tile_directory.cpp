#include "core/terrain/tile_directory.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <sstream>

#include "core/common/le_bytes.hpp"
#include "core/terrain/map_file_buffers.hpp"

namespace terrastat {
namespace {

constexpr std::size_t kManifestRecordBytes = 32;
constexpr char kManifestMagic[8] = {'T', 'I', 'L', 'E', 'M', 'N', 'F', 'T'};

std::size_t table_size(std::uint32_t capacity) noexcept {
  return std::bit_ceil(std::size_t{2} * std::max<std::size_t>(capacity, 1));
}

std::array<std::byte, kManifestRecordBytes> info_record(const ManifestInfo& info,
                                                        std::uint64_t tiles) noexcept {
  std::array<std::byte, kManifestRecordBytes> r{};
  std::memcpy(r.data(), kManifestMagic, sizeof kManifestMagic);
  le::put<std::uint32_t>(r, 8, static_cast<std::uint32_t>(info.tile_cells));
  le::put<std::uint32_t>(r, 12, static_cast<std::uint32_t>(info.tile_kind));
  le::put<std::uint64_t>(r, 16, info.sequence);
  le::put<std::uint64_t>(r, 24, tiles);
  return r;
}

std::array<std::byte, kManifestRecordBytes> entry_record(const TileEntry& e) noexcept {
  std::array<std::byte, kManifestRecordBytes> r{};
  le::put<std::int32_t>(r, 0, e.key.tx);
  le::put<std::int32_t>(r, 4, e.key.ty);
  le::put<std::uint64_t>(r, 8, e.live_gen);
  le::put<std::uint64_t>(r, 16, e.live_bytes);
  le::put<std::uint32_t>(r, 24, e.live_crc);
  return r;
}

std::string check_info(std::span<const std::byte> r, const ManifestInfo& expect,
                       std::uint64_t tiles_in_header, ManifestLoad& out) {
  if (std::memcmp(r.data(), kManifestMagic, sizeof kManifestMagic) != 0 ||
      le::get<std::uint32_t>(r, 12) != static_cast<std::uint32_t>(expect.tile_kind)) {
    return "manifest: first record is not a tile manifest of this kind";
  }
  const auto cells = le::get<std::uint32_t>(r, 8);
  if (cells != static_cast<std::uint32_t>(expect.tile_cells)) {
    std::ostringstream os;
    os << "manifest: the checkpoint has tiles of " << cells << " cells, the configuration "
       << expect.tile_cells;
    return os.str();
  }
  if (le::get<std::uint64_t>(r, 24) != tiles_in_header) {
    return "manifest: tile count disagrees with its header";
  }
  out.sequence = le::get<std::uint64_t>(r, 16);
  return {};
}

}  // namespace

TileDirectory::TileDirectory(std::uint32_t capacity)
    : entries_(capacity), table_(table_size(capacity), -1) {}

std::uint64_t TileDirectory::bytes_for(std::uint32_t capacity) noexcept {
  return std::uint64_t{capacity} * sizeof(TileEntry) +
         std::uint64_t{table_size(capacity)} * sizeof(std::int32_t);
}

std::size_t TileDirectory::probe_start(TileKey key) const noexcept {
  const std::uint64_t packed = (std::uint64_t{static_cast<std::uint32_t>(key.tx)} << 32U) |
                               static_cast<std::uint32_t>(key.ty);
  // Fibonacci hashing: neighbouring tiles spread over the table.
  return static_cast<std::size_t>((packed * 0x9E3779B97F4A7C15ULL) >> 20U) & (table_.size() - 1);
}

std::int32_t TileDirectory::index_of(TileKey key) const noexcept {
  // The table is at most half full, so a probe ends at an empty slot within a few steps.
  for (std::size_t i = probe_start(key);; i = (i + 1) & (table_.size() - 1)) {
    const std::int32_t e = table_[i];
    if (e < 0 || entries_[static_cast<std::size_t>(e)].key == key) {
      return e;
    }
  }
}

const TileEntry* TileDirectory::find(TileKey key) const noexcept {
  const std::int32_t e = index_of(key);
  return e < 0 ? nullptr : &entries_[static_cast<std::size_t>(e)];
}

TileEntry* TileDirectory::find(TileKey key) noexcept {
  const std::int32_t e = index_of(key);
  return e < 0 ? nullptr : &entries_[static_cast<std::size_t>(e)];
}

void TileDirectory::clear() noexcept {
  std::fill(table_.begin(), table_.end(), -1);
  count_ = 0;
}

TileEntry* TileDirectory::insert(TileKey key) noexcept {
  if (full()) {
    return nullptr;
  }
  std::size_t i = probe_start(key);
  while (table_[i] >= 0) {
    i = (i + 1) & (table_.size() - 1);
  }
  table_[i] = static_cast<std::int32_t>(count_);
  TileEntry& e = entries_[count_++];
  e = TileEntry{};
  e.key = key;
  return &e;
}

MapKind manifest_kind(MapKind tile_kind) noexcept {
  return tile_kind == MapKind::kTraversability ? MapKind::kTraversabilityManifest
                                               : MapKind::kTerrainManifest;
}

std::size_t encode_manifest(const ManifestInfo& info, std::span<const TileEntry> entries,
                            std::span<std::byte> out) noexcept {
  std::uint64_t tiles = 0;
  for (const TileEntry& e : entries) {
    tiles += e.live_gen != 0 ? 1U : 0U;
  }
  if (out.size() < manifest_bytes(tiles)) {
    return 0;
  }
  SpanSink sink(out);
  const GridSpec grid{CellIndex{0, 0}, static_cast<std::int32_t>(tiles + 1), 1, info.resolution_m};
  MapFileWriter w(sink, MapFileHeader{manifest_kind(info.tile_kind),
                                      static_cast<std::uint32_t>(kManifestRecordBytes), grid});
  w.put_record(info_record(info, tiles));
  for (const TileEntry& e : entries) {
    if (e.live_gen != 0) {
      w.put_record(entry_record(e));
    }
  }
  return w.finish() ? sink.written().size() : 0;
}

namespace {

ManifestLoad decode_into(std::span<const std::byte> bytes, const ManifestInfo& expect,
                         TileDirectory& dir) {
  ManifestLoad out;
  SpanSource src(bytes);
  MapFileReader r(src, manifest_kind(expect.tile_kind),
                  static_cast<std::uint32_t>(kManifestRecordBytes));
  if (!r.open()) {
    out.error = "manifest: " + r.error();
    return out;
  }
  const GridSpec& g = r.header().grid;
  if (g.ny != 1 || g.resolution_m != expect.resolution_m) {
    out.error = "manifest: the checkpoint's resolution differs from the configuration";
    return out;
  }
  const auto tiles = static_cast<std::uint64_t>(g.nx) - 1;
  std::array<std::byte, kManifestRecordBytes> rec{};
  if (!r.get_record(rec)) {
    out.error = "manifest: " + r.error();
    return out;
  }
  if (out.error = check_info(rec, expect, tiles, out); !out.error.empty()) {
    return out;
  }
  for (std::uint64_t i = 0; i < tiles; ++i) {
    if (!r.get_record(rec)) {
      out.error = "manifest: " + r.error();
      return out;
    }
    const TileKey key{le::get<std::int32_t>(rec, 0), le::get<std::int32_t>(rec, 4)};
    const auto gen = le::get<std::uint64_t>(rec, 8);
    if (gen == 0 || dir.find(key) != nullptr) {
      out.error = "manifest: a tile is listed twice or without a file";
      return out;
    }
    TileEntry* e = dir.insert(key);
    if (e == nullptr) {
      std::ostringstream os;
      os << "manifest: the checkpoint holds " << tiles
         << " tiles, more than the configured max_tiles";
      out.error = os.str();
      return out;
    }
    e->live_gen = e->checkpoint_gen = gen;
    e->live_bytes = le::get<std::uint64_t>(rec, 16);
    e->live_crc = le::get<std::uint32_t>(rec, 24);
    out.max_generation = std::max(out.max_generation, gen);
  }
  if (!r.finish()) {
    out.error = "manifest: " + r.error();
  }
  return out;
}

}  // namespace

ManifestLoad decode_manifest(std::span<const std::byte> bytes, const ManifestInfo& expect,
                             TileDirectory& dir) {
  ManifestLoad out = decode_into(bytes, expect, dir);
  if (!out.error.empty()) {
    dir.clear();
  }
  return out;
}

}  // namespace terrastat

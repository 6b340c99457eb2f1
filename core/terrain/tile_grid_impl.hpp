#pragma once
// Definitions of TileGrid (tile_grid.hpp); included only by the files that instantiate it
// (global_terrain_map_tiled.cpp, core/trav/global/global_trav_map_tiled.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/le_bytes.hpp"
#include "core/terrain/map_file_buffers.hpp"
#include "core/terrain/tile_grid.hpp"

namespace terrastat {
namespace tile_detail {

// The tile file's trailer CRC (its last four bytes).
inline std::uint32_t trailer_crc(std::span<const std::byte> file) noexcept {
  return le::get<std::uint32_t>(file, file.size() - 4);
}

// Keeps the files the directory names: each tile's live file and its checkpointed file.
class ReferencedFiles final : public TileFileFilter {
 public:
  explicit ReferencedFiles(const TileDirectory& dir) noexcept : dir_(dir) {}
  [[nodiscard]] bool keep(TileKey key, std::uint64_t gen) const noexcept override {
    const TileEntry* e = dir_.find(key);
    return e != nullptr && (gen == e->live_gen || gen == e->checkpoint_gen);
  }

 private:
  const TileDirectory& dir_;
};

}  // namespace tile_detail

template <class Traits>
TileGrid<Traits>::TileGrid(const TiledMapConfig& config, TileStore* store, const char* name)
    : config_(checked_tiled_config(config, name, sizeof(Cell), Traits::kRecordBytes)),
      store_(store),
      area_(static_cast<std::size_t>(config.tile_cells) *
            static_cast<std::size_t>(config.tile_cells)),
      dir_(config_.max_tiles) {
  cells_.resize(area_ * config.pool_tiles);
  slots_.resize(config.pool_tiles);
  free_.resize(config.pool_tiles);
  for (std::size_t i = 0; i < free_.size(); ++i) {
    free_[i] = static_cast<std::int32_t>(free_.size() - 1 - i);  // slot 0 is used first
  }
  free_count_ = free_.size();
  io_.resize(kMapHeaderBytes + area_ * Traits::kRecordBytes + 4);
  manifest_.resize(manifest_bytes(config.max_tiles));
}

template <class Traits>
TileKey TileGrid<Traits>::tile_of(CellIndex g) const noexcept {
  return TileKey{floor_div(g.x, config_.tile_cells), floor_div(g.y, config_.tile_cells)};
}

template <class Traits>
std::size_t TileGrid<Traits>::local_index(CellIndex g, TileKey k) const noexcept {
  // tile_cells is a power of two, so k·n never overflows int32 (floor_div rounds down to a
  // multiple of it that is ≥ INT32_MIN); the offsets are in 0..n-1.
  const std::int64_t n = config_.tile_cells;
  const std::int64_t lx = std::int64_t{g.x} - std::int64_t{k.tx} * n;
  const std::int64_t ly = std::int64_t{g.y} - std::int64_t{k.ty} * n;
  return static_cast<std::size_t>(ly * n + lx);
}

template <class Traits>
GridSpec TileGrid<Traits>::tile_grid(TileKey k) const noexcept {
  const std::int32_t n = config_.tile_cells;
  return GridSpec{CellIndex{k.tx * n, k.ty * n}, n, n, config_.resolution_m};
}

template <class Traits>
typename TileGrid<Traits>::Cell* TileGrid<Traits>::cell_for_update(CellIndex g) noexcept {
  const TileKey key = tile_of(g);
  const std::int32_t s = (last_slot_ >= 0 && key == last_key_) ? last_slot_ : acquire(key, true);
  if (s < 0) {
    return nullptr;
  }
  slots_[static_cast<std::size_t>(s)].dirty = true;
  return &cells_[slot_offset(s) + local_index(g, key)];
}

template <class Traits>
const typename TileGrid<Traits>::Cell* TileGrid<Traits>::find(CellIndex g) noexcept {
  const TileKey key = tile_of(g);
  const std::int32_t s = (last_slot_ >= 0 && key == last_key_) ? last_slot_ : acquire(key, false);
  return s < 0 ? nullptr : &cells_[slot_offset(s) + local_index(g, key)];
}

template <class Traits>
const typename TileGrid<Traits>::Cell* TileGrid<Traits>::find_resident(CellIndex g) const noexcept {
  const TileKey key = tile_of(g);
  const TileEntry* e = dir_.find(key);
  return e == nullptr || e->slot < 0 ? nullptr
                                     : &cells_[slot_offset(e->slot) + local_index(g, key)];
}

template <class Traits>
std::int32_t TileGrid<Traits>::acquire(TileKey key, bool update) noexcept {
  TileEntry* e = dir_.find(key);
  if (e != nullptr && e->slot >= 0) {
    slots_[static_cast<std::size_t>(e->slot)].stamp = ++clock_;
    last_key_ = key;
    last_slot_ = e->slot;
    return e->slot;
  }
  if (e == nullptr && !update) {
    return -1;  // never written: a lookup finds nothing, which is not a failure
  }
  if (e != nullptr && e->unreadable) {
    if (update) {
      count_drop(TileDrop::kStoreReadFailed);
    }
    return -1;
  }
  if (e == nullptr && dir_.full()) {
    count_drop(TileDrop::kDirectoryFull);
    return -1;
  }
  return bring_in(e, key, update);
}

// A slot for a tile that is not resident: created empty (e == nullptr) or read back.
template <class Traits>
std::int32_t TileGrid<Traits>::bring_in(TileEntry* e, TileKey key, bool update) noexcept {
  TileDrop why = TileDrop::kPoolExhausted;
  const std::int32_t s = free_slot(why);
  if (s < 0) {
    if (update) {
      count_drop(why);
    } else {
      ++counters_.lookup_failures;
    }
    return -1;
  }
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  if (e == nullptr) {
    e = dir_.insert(key);  // cannot fail: checked not full
    std::fill_n(cells_.begin() + static_cast<std::ptrdiff_t>(slot_offset(s)), area_, Cell{});
    slot.dirty = true;
    ++counters_.tiles_created;
  } else if (!read_slot(*e, s)) {
    e->unreadable = true;
    free_[free_count_++] = s;
    if (update) {
      count_drop(TileDrop::kStoreReadFailed);
    } else {
      ++counters_.lookup_failures;
    }
    return -1;
  } else {
    slot.dirty = false;
  }
  attach(*e, s);
  return s;
}

template <class Traits>
void TileGrid<Traits>::attach(TileEntry& e, std::int32_t s) noexcept {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  slot.entry = static_cast<std::int32_t>(&e - dir_.entries().data());
  slot.stamp = ++clock_;
  e.slot = s;
  last_key_ = e.key;
  last_slot_ = s;
}

template <class Traits>
void TileGrid<Traits>::detach(std::int32_t s) noexcept {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  dir_.entries()[static_cast<std::size_t>(slot.entry)].slot = -1;
  slot = Slot{};
  if (last_slot_ == s) {
    last_slot_ = -1;
  }
}

template <class Traits>
std::int32_t TileGrid<Traits>::lru_slot(bool clean_only) const noexcept {
  std::int32_t best = -1;
  std::uint64_t oldest = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const Slot& s = slots_[i];
    if (s.entry >= 0 && s.stamp < oldest && (!clean_only || !s.dirty)) {
      oldest = s.stamp;
      best = static_cast<std::int32_t>(i);
    }
  }
  return best;
}

template <class Traits>
std::int32_t TileGrid<Traits>::free_slot(TileDrop& why) noexcept {
  if (free_count_ > 0) {
    return free_[--free_count_];
  }
  if (store_ == nullptr) {
    why = TileDrop::kPoolExhausted;
    return -1;
  }
  std::int32_t victim = lru_slot(false);
  if (slots_[static_cast<std::size_t>(victim)].dirty && !write_slot(victim)) {
    // The store refuses writes: a tile that is already stored can still make room.
    victim = lru_slot(true);
    if (victim < 0) {
      why = TileDrop::kStoreWriteFailed;
      return -1;
    }
  }
  detach(victim);
  ++counters_.evictions;
  return victim;
}

template <class Traits>
std::size_t TileGrid<Traits>::encode_tile(std::int32_t s, TileKey key) noexcept {
  SpanSink sink(io_);
  MapFileWriter w(sink,
                  MapFileHeader{Traits::kKind, static_cast<std::uint32_t>(Traits::kRecordBytes),
                                tile_grid(key)});
  const Cell* c = cells_.data() + slot_offset(s);
  for (std::size_t i = 0; i < area_; ++i) {
    w.put_record(Traits::encode(c[i]));
  }
  return w.finish() ? sink.written().size() : 0;
}

template <class Traits>
bool TileGrid<Traits>::decode_tile(std::int32_t s, TileKey key, std::size_t bytes) noexcept {
  SpanSource src(std::span<const std::byte>(io_).first(bytes));
  MapFileReader r(src, Traits::kKind, static_cast<std::uint32_t>(Traits::kRecordBytes));
  if (!r.open()) {
    return false;
  }
  const GridSpec& h = r.header().grid;
  const GridSpec want = tile_grid(key);
  if (!(h.origin == want.origin) || h.nx != want.nx || h.ny != want.ny ||
      h.resolution_m != want.resolution_m) {
    return false;  // a valid map file, but not this tile of this map
  }
  Cell* c = cells_.data() + slot_offset(s);
  std::array<std::byte, Traits::kRecordBytes> rec{};
  for (std::size_t i = 0; i < area_; ++i) {
    if (!r.get_record(rec) || !Traits::decode(rec, c[i])) {
      return false;
    }
  }
  return r.finish();
}

template <class Traits>
bool TileGrid<Traits>::write_slot(std::int32_t s) noexcept {
  Slot& slot = slots_[static_cast<std::size_t>(s)];
  TileEntry& e = dir_.entries()[static_cast<std::size_t>(slot.entry)];
  const std::uint64_t gen = next_gen_++;  // never reused, even after a failure
  const std::size_t n = encode_tile(s, e.key);
  if (n == 0 || store_->write_tile(Traits::kKind, e.key, gen,
                                   std::span<const std::byte>(io_).first(n)) != TileIo::kOk) {
    ++counters_.write_failures;
    return false;
  }
  ++counters_.tile_writes;
  counters_.bytes_written += n;
  const std::uint64_t old = e.live_gen;
  e.live_gen = gen;
  e.live_bytes = n;
  e.live_crc = tile_detail::trailer_crc(std::span<const std::byte>(io_).first(n));
  slot.dirty = false;
  // The superseded file goes unless a manifest may name it.
  if (old != 0 && old != e.checkpoint_gen && !uncertain_) {
    remove_file(e.key, old);
  }
  return true;
}

template <class Traits>
bool TileGrid<Traits>::read_slot(const TileEntry& e, std::int32_t s) noexcept {
  std::size_t n = 0;
  if (store_ == nullptr ||
      store_->read_tile(Traits::kKind, e.key, e.live_gen, io_, n) != TileIo::kOk) {
    ++counters_.read_failures;
    return false;
  }
  // The directory names one exact file version: its length and trailer CRC must match.
  if (n != e.live_bytes || n < kMapHeaderBytes + 4 || !decode_tile(s, e.key, n) ||
      tile_detail::trailer_crc(std::span<const std::byte>(io_).first(n)) != e.live_crc) {
    ++counters_.read_failures;
    return false;
  }
  ++counters_.tile_reads;
  counters_.bytes_read += n;
  return true;
}

template <class Traits>
void TileGrid<Traits>::remove_file(TileKey key, std::uint64_t gen) noexcept {
  if (store_->remove_tile(Traits::kKind, key, gen) != TileIo::kOk) {
    ++counters_.remove_failures;
  }
}

template <class Traits>
PruneResult TileGrid<Traits>::prune() noexcept {
  const tile_detail::ReferencedFiles keep(dir_);
  PruneResult p = store_->prune_tiles(Traits::kKind, keep);
  counters_.remove_failures += p.failed;
  next_gen_ = std::max(next_gen_, p.max_generation + 1);
  return p;
}

template <class Traits>
CheckpointResult TileGrid<Traits>::checkpoint() noexcept {
  CheckpointResult out;
  if (store_ == nullptr) {
    out.failed_step = "no tile store";
    ++counters_.checkpoint_failures;
    return out;
  }
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].entry >= 0 && slots_[i].dirty) {
      if (!write_slot(static_cast<std::int32_t>(i))) {
        out.failed_step = "writing a tile";
        ++counters_.checkpoint_failures;
        return out;
      }
      ++out.tiles_written;
    }
  }
  if (store_->sync() != TileIo::kOk) {
    out.failed_step = "syncing the map folder";
    ++counters_.checkpoint_failures;
    return out;
  }
  if (!commit_manifest(out)) {
    ++counters_.checkpoint_failures;
    return out;
  }
  ++counters_.checkpoints;
  out.ok = true;
  return out;
}

template <class Traits>
bool TileGrid<Traits>::commit_manifest(CheckpointResult& out) noexcept {
  const ManifestInfo info{Traits::kKind, config_.tile_cells, config_.resolution_m, sequence_ + 1};
  const std::size_t n = encode_manifest(info, dir_.entries(), manifest_);
  if (n == 0) {
    out.failed_step = "encoding the manifest";
    return false;
  }
  if (store_->write_manifest(Traits::kKind, std::span<const std::byte>(manifest_).first(n)) !=
      TileIo::kOk) {
    // The rename may have happened before the failure: from now on no file that either
    // manifest could name is removed, until a manifest is committed for certain.
    uncertain_ = true;
    out.failed_step = "writing the manifest";
    return false;
  }
  sequence_ = info.sequence;
  const bool was_uncertain = uncertain_;
  uncertain_ = false;
  for (TileEntry& e : dir_.entries()) {
    if (e.checkpoint_gen != 0 && e.checkpoint_gen != e.live_gen) {
      remove_file(e.key, e.checkpoint_gen);
    }
    e.checkpoint_gen = e.live_gen;
    ++out.tiles;
  }
  if (was_uncertain) {
    prune();
  }
  out.sequence = sequence_;
  return true;
}

template <class Traits>
std::string TileGrid<Traits>::open_fresh() {
  if (store_ == nullptr) {
    return {};
  }
  std::size_t n = 0;
  const TileIo r = store_->read_manifest(Traits::kKind, manifest_, n);
  if (r == TileIo::kOk || r == TileIo::kTooLarge) {
    return "the map folder already holds a checkpoint of this map: resume it or start in an "
           "empty folder";
  }
  if (r != TileIo::kAbsent) {
    return "cannot read the map folder's manifest";
  }
  if (!prune().ok) {
    return "cannot list the map folder";
  }
  return {};
}

template <class Traits>
std::string TileGrid<Traits>::resume_or_fresh(bool* resumed) {
  *resumed = false;
  if (store_ == nullptr) {
    return {};
  }
  std::size_t n = 0;
  const TileIo r = store_->read_manifest(Traits::kKind, manifest_, n);
  if (r == TileIo::kAbsent) {
    return open_fresh();
  }
  std::string err = resume();
  *resumed = err.empty();
  return err;
}

template <class Traits>
std::string TileGrid<Traits>::resume() {
  if (store_ == nullptr || dir_.size() != 0) {
    return "resume needs a tile store and an empty map";
  }
  std::size_t n = 0;
  const TileIo r = store_->read_manifest(Traits::kKind, manifest_, n);
  if (r == TileIo::kAbsent) {
    return "the map folder holds no checkpoint of this map";
  }
  if (r == TileIo::kTooLarge) {
    return "manifest: larger than max_tiles allows";
  }
  if (r != TileIo::kOk) {
    return "cannot read the map folder's manifest";
  }
  const ManifestInfo expect{Traits::kKind, config_.tile_cells, config_.resolution_m, 0};
  const ManifestLoad l =
      decode_manifest(std::span<const std::byte>(manifest_).first(n), expect, dir_);
  if (!l.error.empty()) {
    return l.error;
  }
  sequence_ = l.sequence;
  next_gen_ = l.max_generation + 1;
  prune();  // files a killed run wrote after its last checkpoint
  return {};
}

template <class Traits>
std::optional<GridSpec> TileGrid<Traits>::known_bounds() const noexcept {
  if (dir_.size() == 0) {
    return std::nullopt;
  }
  std::int64_t x0 = std::numeric_limits<std::int32_t>::max();
  std::int64_t y0 = x0;
  std::int64_t x1 = std::numeric_limits<std::int32_t>::min();
  std::int64_t y1 = x1;
  for (const TileEntry& e : dir_.entries()) {
    x0 = std::min<std::int64_t>(x0, e.key.tx), x1 = std::max<std::int64_t>(x1, e.key.tx);
    y0 = std::min<std::int64_t>(y0, e.key.ty), y1 = std::max<std::int64_t>(y1, e.key.ty);
  }
  const std::int64_t n = config_.tile_cells;
  const std::int64_t nx = (x1 - x0 + 1) * n;
  const std::int64_t ny = (y1 - y0 + 1) * n;
  const std::int64_t lim = std::numeric_limits<std::int32_t>::max();
  return GridSpec{CellIndex{static_cast<std::int32_t>(x0 * n), static_cast<std::int32_t>(y0 * n)},
                  static_cast<std::int32_t>(std::min(nx, lim)),
                  static_cast<std::int32_t>(std::min(ny, lim)), config_.resolution_m};
}

}  // namespace terrastat

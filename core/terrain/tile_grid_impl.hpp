#pragma once
// Definitions of TileGrid (tile_grid.hpp); included only by the files that instantiate it
// (global_terrain_map_tiled.cpp, core/trav/global/global_trav_map_tiled.cpp). This file: the
// pool side (construction, lookups, the tile directory's slots, LRU eviction, the known
// bounds); tile_grid_store_impl.hpp: the store side (tile files, checkpoints, resume).
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/terrain/tile_grid.hpp"
#include "core/terrain/tile_grid_store_impl.hpp"

namespace terrastat {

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

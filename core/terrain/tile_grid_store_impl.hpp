#pragma once
// Definitions of TileGrid's store side (tile_grid.hpp): a pool slot encoded to and decoded from
// its tile file (map_file.hpp format, CRC-checked), written and read through the TileStore,
// stale files pruned, the checkpoint (every dirty tile written, then the manifest committed),
// and a fresh start or a resume from the last checkpoint. Included only through
// tile_grid_impl.hpp (the pool side), by the files that instantiate TileGrid. Thread role,
// blocking (file I/O through the store) and allocation as tile_grid.hpp states them.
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

}  // namespace terrastat

#pragma once
// The tile store of a map folder (core/terrain/tile_store.hpp over files). One folder holds
// both tiled global maps:
//   terrain_tile_<tx>_<ty>_g<generation>.tstat   one terrain tile (a complete map file)
//   trav_tile_<tx>_<ty>_g<generation>.tstat      one traversability tile
//   terrain_manifest.tstat, trav_manifest.tstat  the last committed checkpoint of each
//   .terrastat.lock                              held (flock) while a store is open
// Tiles and manifests are written to "<name>.tmp.<pid>", fsynced, closed and renamed; the
// manifest rename is followed by an fsync of the folder, and sync() fsyncs the folder before
// a manifest is written, so a manifest only ever names durable files.
//
// Stale temporaries: open() takes an exclusive lock on the folder (a second process on the
// same folder is refused), so every "terrain*.tmp.<digits>" or "trav*.tmp.<digits>" in it
// was left by a killed run and is removed. Nothing else is touched: other names, other
// folders, sub-folders. Tile files no manifest names are removed by the maps (resume,
// open_fresh), through prune_tiles.
//
// Thread role: the global-map worker only; every call blocks on the file system. No
// allocation per call except prune_tiles (opendir). Paths are limited to 4000 bytes.
#include <cstdint>
#include <memory>
#include <string>

#include "core/terrain/tile_store.hpp"
#include "hal/storage/file_ops.hpp"

namespace terrastat::hal {

// Room for a folder of up to 4000 bytes and any file name in it.
inline constexpr std::size_t kPathBytes = 4352;

class FileTileStore final : public TileStore {
 public:
  // Opens (creating it if absent, one level) and locks the map folder and removes stale
  // temporaries. nullptr with the reason in `error` on failure. `ops` must outlive the store.
  static std::unique_ptr<FileTileStore> open(const std::string& folder, std::string& error,
                                             FileOps& ops = posix_file_ops());
  ~FileTileStore() override;
  FileTileStore(const FileTileStore&) = delete;
  FileTileStore& operator=(const FileTileStore&) = delete;
  FileTileStore(FileTileStore&&) = delete;
  FileTileStore& operator=(FileTileStore&&) = delete;

  TileIo write_tile(MapKind kind, TileKey key, std::uint64_t generation,
                    std::span<const std::byte> bytes) noexcept override;
  TileIo read_tile(MapKind kind, TileKey key, std::uint64_t generation, std::span<std::byte> out,
                   std::size_t& size) noexcept override;
  TileIo remove_tile(MapKind kind, TileKey key, std::uint64_t generation) noexcept override;
  TileIo sync() noexcept override;
  TileIo write_manifest(MapKind kind, std::span<const std::byte> bytes) noexcept override;
  TileIo read_manifest(MapKind kind, std::span<std::byte> out, std::size_t& size) noexcept override;
  PruneResult prune_tiles(MapKind kind, const TileFileFilter& filter) noexcept override;

  // Temporaries of killed runs removed by open().
  [[nodiscard]] std::uint64_t stale_removed() const noexcept { return stale_removed_; }
  [[nodiscard]] std::uint64_t errors() const noexcept { return errors_; }
  // The last failure: which call, which file, strerror.
  [[nodiscard]] const char* last_error() const noexcept { return last_error_; }
  [[nodiscard]] const std::string& folder() const noexcept { return folder_; }

 private:
  FileTileStore(std::string folder, FileOps& ops, int dir_fd, int lock_fd) noexcept;
  bool tile_path(char (&out)[kPathBytes], MapKind kind, TileKey key,
                 std::uint64_t gen) const noexcept;
  bool manifest_path(char (&out)[kPathBytes], MapKind kind) const noexcept;
  TileIo read_file(const char* path, std::span<std::byte> out, std::size_t& size) noexcept;
  TileIo fail(const char* call, const char* path, int err) noexcept;
  void remove_stale_temporaries() noexcept;

  std::string folder_;
  FileOps& ops_;
  int dir_fd_;
  int lock_fd_;
  std::uint64_t stale_removed_ = 0;
  std::uint64_t errors_ = 0;
  char last_error_[kPathBytes + 128] = {};
};

// Parses a tile file name of this store ("terrain_tile_-3_12_g17.tstat"); false otherwise.
bool parse_tile_name(const char* name, MapKind& kind, TileKey& key,
                     std::uint64_t& generation) noexcept;
// True for a temporary of ours: "terrain…" or "trav…" ending in ".tmp.<digits>".
bool is_stale_temporary_name(const char* name) noexcept;

}  // namespace terrastat::hal

#include "hal/storage/file_tile_store.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace terrastat::hal {
namespace {

const char* prefix_of(MapKind kind) noexcept {
  return kind == MapKind::kTraversability ? "trav" : "terrain";
}

// Parses a signed decimal up to `stop`; advances `p` past it.
bool parse_int(const char*& p, char stop, std::int64_t lo, std::int64_t hi,
               std::int64_t& out) noexcept {
  const bool neg = *p == '-';
  p += neg ? 1 : 0;
  if (*p < '0' || *p > '9') {
    return false;
  }
  std::int64_t v = 0;
  for (; *p >= '0' && *p <= '9'; ++p) {
    if (v > (INT64_MAX - 9) / 10) {
      return false;  // more digits than any value in range
    }
    v = v * 10 + (*p - '0');
  }
  v = neg ? -v : v;
  if (*p != stop || v < lo || v > hi) {
    return false;
  }
  ++p;
  out = v;
  return true;
}

bool starts_with(const char* s, const char* prefix) noexcept {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

}  // namespace

bool parse_tile_name(const char* name, MapKind& kind, TileKey& key,
                     std::uint64_t& generation) noexcept {
  const char* p = name;
  if (starts_with(p, "terrain_tile_")) {
    kind = MapKind::kTerrain;
    p += std::strlen("terrain_tile_");
  } else if (starts_with(p, "trav_tile_")) {
    kind = MapKind::kTraversability;
    p += std::strlen("trav_tile_");
  } else {
    return false;
  }
  std::int64_t tx = 0, ty = 0, gen = 0;
  constexpr std::int64_t kMin = INT32_MIN, kMax = INT32_MAX;
  if (!parse_int(p, '_', kMin, kMax, tx) || !parse_int(p, '_', kMin, kMax, ty) || *p++ != 'g' ||
      *p == '-' || !parse_int(p, '.', 1, INT64_MAX - 1, gen) || std::strcmp(p, "tstat") != 0) {
    return false;
  }
  key = TileKey{static_cast<std::int32_t>(tx), static_cast<std::int32_t>(ty)};
  generation = static_cast<std::uint64_t>(gen);
  return true;
}

bool is_stale_temporary_name(const char* name) noexcept {
  if (!starts_with(name, "terrain") && !starts_with(name, "trav")) {
    return false;
  }
  const char* t = std::strstr(name, ".tmp.");
  if (t == nullptr) {
    return false;
  }
  const char* d = t + 5;
  if (*d == '\0') {
    return false;
  }
  for (; *d != '\0'; ++d) {
    if (*d < '0' || *d > '9') {
      return false;
    }
  }
  return true;
}

std::unique_ptr<FileTileStore> FileTileStore::open(const std::string& folder, std::string& error,
                                                   FileOps& ops) {
  if (folder.empty() || folder.size() > 4000) {
    error = "map folder: the path must be 1..4000 bytes";
    return nullptr;
  }
  if (::mkdir(folder.c_str(), 0755) != 0 && errno != EEXIST) {
    error = "map folder " + folder + ": cannot create: " + std::strerror(errno);
    return nullptr;
  }
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) {
    error = "map folder " + folder + ": " + std::strerror(errno);
    return nullptr;
  }
  const int lock = ::openat(dir, ".terrastat.lock", O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX | LOCK_NB) != 0) {
    error = "map folder " + folder + ": " +
            (lock >= 0 && errno == EWOULDBLOCK ? std::string("in use by another process")
                                               : std::string(std::strerror(errno)));
    if (lock >= 0) {
      ::close(lock);
    }
    ::close(dir);
    return nullptr;
  }
  std::unique_ptr<FileTileStore> s(new FileTileStore(folder, ops, dir, lock));
  s->remove_stale_temporaries();
  return s;
}

FileTileStore::FileTileStore(std::string folder, FileOps& ops, int dir_fd, int lock_fd) noexcept
    : folder_(std::move(folder)), ops_(ops), dir_fd_(dir_fd), lock_fd_(lock_fd) {}

FileTileStore::~FileTileStore() {
  ::close(lock_fd_);  // releases the lock
  ::close(dir_fd_);
}

TileIo FileTileStore::fail(const char* call, const char* path, int err) noexcept {
  ++errors_;
  std::snprintf(last_error_, sizeof last_error_, "%s %s: %s", call, path, std::strerror(err));
  return TileIo::kFailed;
}

bool FileTileStore::tile_path(char (&out)[kPathBytes], MapKind kind, TileKey key,
                              std::uint64_t gen) const noexcept {
  const int n =
      std::snprintf(out, sizeof out, "%s/%s_tile_%d_%d_g%llu.tstat", folder_.c_str(),
                    prefix_of(kind), key.tx, key.ty, static_cast<unsigned long long>(gen));
  return n > 0 && static_cast<std::size_t>(n) < sizeof out;
}

bool FileTileStore::manifest_path(char (&out)[kPathBytes], MapKind kind) const noexcept {
  const int n =
      std::snprintf(out, sizeof out, "%s/%s_manifest.tstat", folder_.c_str(), prefix_of(kind));
  return n > 0 && static_cast<std::size_t>(n) < sizeof out;
}

TileIo FileTileStore::write_tile(MapKind kind, TileKey key, std::uint64_t generation,
                                 std::span<const std::byte> bytes) noexcept {
  char path[kPathBytes];
  if (!tile_path(path, kind, key, generation)) {
    return fail("path", folder_.c_str(), ENAMETOOLONG);
  }
  const char* call = nullptr;
  const int err = atomic_write(ops_, path, bytes.data(), bytes.size(), -1, call);
  return err == 0 ? TileIo::kOk : fail(call, path, err);
}

TileIo FileTileStore::read_file(const char* path, std::span<std::byte> out,
                                std::size_t& size) noexcept {
  size = 0;
  const int fd = ops_.open(path, O_RDONLY, 0);
  if (fd < 0) {
    return errno == ENOENT ? TileIo::kAbsent : fail("open", path, errno);
  }
  TileIo result = TileIo::kOk;
  for (;;) {
    if (size == out.size()) {
      std::byte probe{};
      const ssize_t extra = ops_.read(fd, &probe, 1);
      result = extra == 0 ? TileIo::kOk : extra > 0 ? TileIo::kTooLarge : fail("read", path, errno);
      break;
    }
    const ssize_t r = ops_.read(fd, out.data() + size, out.size() - size);
    if (r < 0 && errno == EINTR) {
      continue;
    }
    if (r < 0) {
      result = fail("read", path, errno);
      break;
    }
    if (r == 0) {
      break;
    }
    size += static_cast<std::size_t>(r);
  }
  ops_.close(fd);
  return result;
}

TileIo FileTileStore::read_tile(MapKind kind, TileKey key, std::uint64_t generation,
                                std::span<std::byte> out, std::size_t& size) noexcept {
  char path[kPathBytes];
  if (!tile_path(path, kind, key, generation)) {
    return fail("path", folder_.c_str(), ENAMETOOLONG);
  }
  return read_file(path, out, size);
}

TileIo FileTileStore::remove_tile(MapKind kind, TileKey key, std::uint64_t generation) noexcept {
  char path[kPathBytes];
  if (!tile_path(path, kind, key, generation)) {
    return fail("path", folder_.c_str(), ENAMETOOLONG);
  }
  if (ops_.unlink(path) != 0 && errno != ENOENT) {
    return fail("unlink", path, errno);
  }
  return TileIo::kOk;
}

TileIo FileTileStore::sync() noexcept {
  return ops_.fsync(dir_fd_) == 0 ? TileIo::kOk : fail("fsync", folder_.c_str(), errno);
}

TileIo FileTileStore::write_manifest(MapKind kind, std::span<const std::byte> bytes) noexcept {
  char path[kPathBytes];
  if (!manifest_path(path, kind)) {
    return fail("path", folder_.c_str(), ENAMETOOLONG);
  }
  const char* call = nullptr;
  const int err = atomic_write(ops_, path, bytes.data(), bytes.size(), dir_fd_, call);
  return err == 0 ? TileIo::kOk : fail(call, path, err);
}

TileIo FileTileStore::read_manifest(MapKind kind, std::span<std::byte> out,
                                    std::size_t& size) noexcept {
  char path[kPathBytes];
  if (!manifest_path(path, kind)) {
    return fail("path", folder_.c_str(), ENAMETOOLONG);
  }
  return read_file(path, out, size);
}

PruneResult FileTileStore::prune_tiles(MapKind kind, const TileFileFilter& filter) noexcept {
  PruneResult out;
  DIR* d = ::fdopendir(::dup(dir_fd_));
  if (d == nullptr) {
    fail("opendir", folder_.c_str(), errno);
    out.ok = false;
    return out;
  }
  ::rewinddir(d);  // the duplicated descriptor shares its offset with earlier listings
  char path[kPathBytes];
  while (const dirent* e = ::readdir(d)) {
    MapKind k{};
    TileKey key;
    std::uint64_t gen = 0;
    if (!parse_tile_name(e->d_name, k, key, gen) || k != kind) {
      continue;
    }
    out.max_generation = std::max(out.max_generation, gen);
    if (filter.keep(key, gen)) {
      continue;
    }
    const int n = std::snprintf(path, sizeof path, "%s/%s", folder_.c_str(), e->d_name);
    if (n > 0 && static_cast<std::size_t>(n) < sizeof path &&
        (ops_.unlink(path) == 0 || errno == ENOENT)) {
      ++out.removed;
    } else {
      fail("unlink", path, errno);
      ++out.failed;
    }
  }
  ::closedir(d);
  return out;
}

void FileTileStore::remove_stale_temporaries() noexcept {
  DIR* d = ::fdopendir(::dup(dir_fd_));
  if (d == nullptr) {
    fail("opendir", folder_.c_str(), errno);
    return;
  }
  ::rewinddir(d);
  char path[kPathBytes];
  while (const dirent* e = ::readdir(d)) {
    if (!is_stale_temporary_name(e->d_name)) {
      continue;
    }
    const int n = std::snprintf(path, sizeof path, "%s/%s", folder_.c_str(), e->d_name);
    if (n <= 0 || static_cast<std::size_t>(n) >= sizeof path) {
      continue;
    }
    if (ops_.unlink(path) == 0) {
      ++stale_removed_;
    } else if (errno != ENOENT) {
      fail("unlink", path, errno);
    }
  }
  ::closedir(d);
}

}  // namespace terrastat::hal

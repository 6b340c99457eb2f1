// Storage benchmark: what a checkpoint costs the global-map worker. Prints `name: value
// unit` lines. CPU is thread CPU time (CLOCK_THREAD_CPUTIME_ID: what the worker's core
// spends, including the kernel's share of write/fsync); wall time includes waiting for the
// disk and is printed for context. Files go to $TMPDIR (default /tmp), a real file system.
//   dense save      today's 400 m GlobalTerrainMap (2000 × 2000 cells, 122 MiB) through
//                   AtomicFileSink
//   unbuffered      the previous writer, one write(2) per 32-byte record, 1 M cells
//   checkpoint      a TiledTerrainMap of 64 full 256² tiles (128 MiB), every tile changed
//   evict + reload  one 2 MiB tile written out and another read back, per tile
// Target (issue 10): at most 1 s CPU per 128 MiB checkpointed.
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>

#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/global_terrain_map_tiled.hpp"
#include "core/terrain/map_file.hpp"
#include "hal/storage/atomic_file.hpp"
#include "hal/storage/file_tile_store.hpp"

namespace {

double now(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Timer {
  double cpu0 = now(CLOCK_THREAD_CPUTIME_ID);
  double wall0 = now(CLOCK_MONOTONIC);
  [[nodiscard]] double cpu() const { return now(CLOCK_THREAD_CPUTIME_ID) - cpu0; }
  [[nodiscard]] double wall() const { return now(CLOCK_MONOTONIC) - wall0; }
};

// The writer before this change: every record its own write(2).
class UnbufferedSink final : public terrastat::ByteSink {
 public:
  explicit UnbufferedSink(const std::string& path)
      : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)) {}
  ~UnbufferedSink() override {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  UnbufferedSink(const UnbufferedSink&) = delete;
  UnbufferedSink& operator=(const UnbufferedSink&) = delete;
  UnbufferedSink(UnbufferedSink&&) = delete;
  UnbufferedSink& operator=(UnbufferedSink&&) = delete;
  bool write(std::span<const std::byte> d) noexcept override {
    return fd_ >= 0 && ::write(fd_, d.data(), d.size()) == static_cast<ssize_t>(d.size());
  }

 private:
  int fd_;
};

void fill(std::span<terrastat::CellStats> cells, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(250.0, 0.2);
  for (auto& c : cells) {
    c.add(z(rng), 1.0 + static_cast<double>(rng() % 7));
  }
}

int dense(const std::filesystem::path& dir) {
  terrastat::GlobalTerrainMap m(
      terrastat::GridSpec{terrastat::CellIndex{-1000, -1000}, 2000, 2000, 0.2});
  fill(m.mutable_cells(), 1);
  const std::string path = (dir / "terrain.tstat").string();
  const Timer t;
  terrastat::hal::AtomicFileSink sink(path);
  if (!terrastat::save_terrain_map(m, sink) || !sink.commit()) {
    std::fprintf(stderr, "bench_storage: %s\n", sink.error().c_str());
    return 1;
  }
  // 4 M cells of 32 bytes = 122 MiB; scaled to the target's 128 MiB.
  const double per_128 = 128.0 / (4e6 * 32.0 / 1048576.0);
  std::printf("dense_save_4M_cells_cpu: %.3f s\n", t.cpu());
  std::printf("dense_save_cpu_per_128MiB: %.3f s\n", t.cpu() * per_128);
  std::printf("dense_save_4M_cells_wall: %.3f s\n", t.wall());
  std::printf("dense_save_4M_cells_write_calls: %llu calls\n",
              static_cast<unsigned long long>(sink.write_calls()));

  terrastat::GlobalTerrainMap one(terrastat::GridSpec{terrastat::CellIndex{0, 0}, 1000, 1000, 0.2});
  fill(one.mutable_cells(), 2);
  const Timer u;
  UnbufferedSink slow((dir / "unbuffered.tstat").string());
  if (!terrastat::save_terrain_map(one, slow)) {
    return 1;
  }
  std::printf("unbuffered_save_1M_cells_cpu: %.3f s\n", u.cpu());
  return 0;
}

int tiled(const std::filesystem::path& dir) {
  std::string err;
  auto store = terrastat::hal::FileTileStore::open((dir / "maps").string(), err);
  if (!store) {
    std::fprintf(stderr, "bench_storage: %s\n", err.c_str());
    return 1;
  }
  terrastat::TiledMapConfig c;  // 256² tiles of 0.2 m, 64 in the pool: 128 MiB
  terrastat::TiledTerrainMap m(c, store.get());
  if (!m.open_fresh().empty()) {
    return 1;
  }
  std::mt19937_64 rng(3);
  std::normal_distribution<double> z(250.0, 0.2);
  for (std::int32_t ty = 0; ty < 8; ++ty) {
    for (std::int32_t tx = 0; tx < 8; ++tx) {
      for (std::int32_t i = 0; i < 256 * 256; ++i) {
        terrastat::CellStats s;
        s.add(z(rng), 2.0);
        m.absorb(terrastat::CellIndex{tx * 256 + i % 256, ty * 256 + i / 256}, s);
      }
    }
  }
  const Timer t;
  const auto cp = m.checkpoint();
  if (!cp.ok) {
    std::fprintf(stderr, "bench_storage: checkpoint failed: %s (%s)\n", cp.failed_step,
                 store->last_error());
    return 1;
  }
  std::printf("checkpoint_128MiB_cpu: %.3f s\n", t.cpu());
  std::printf("checkpoint_128MiB_wall: %.3f s\n", t.wall());
  std::printf("checkpoint_tiles: %llu tiles\n", static_cast<unsigned long long>(cp.tiles));

  // Evict + reload: cells in 64 further tiles, then back in the first 64, one cell each:
  // every one of the 128 touches writes out a changed 2 MiB tile and reads another back.
  const Timer e;
  const auto reads0 = m.counters().tile_reads;
  for (std::int32_t round = 0; round < 2; ++round) {
    for (std::int32_t k = 0; k < 64; ++k) {
      terrastat::CellStats s;
      s.add(250.0, 1.0);
      m.absorb(terrastat::CellIndex{(k % 8 + (round == 0 ? 8 : 0)) * 256, (k / 8) * 256}, s);
    }
  }
  const double touches = 128.0;
  std::printf("evict_reload_tile_cpu: %.2f ms per tile\n", 1e3 * e.cpu() / touches);
  std::printf("evict_reload_tile_wall: %.2f ms per tile\n", 1e3 * e.wall() / touches);
  std::printf("evict_reload_reads: %llu tiles\n",
              static_cast<unsigned long long>(m.counters().tile_reads - reads0));
  return m.counters().dropped_total() == 0 ? 0 : 1;
}

}  // namespace

int main() {
  const char* tmp = std::getenv("TMPDIR");
  const std::filesystem::path dir = std::filesystem::path(tmp != nullptr ? tmp : "/tmp") /
                                    ("terrastat-bench-storage-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const int rc = dense(dir) != 0 || tiled(dir) != 0 ? 1 : 0;
  std::filesystem::remove_all(dir);
  return rc;
}

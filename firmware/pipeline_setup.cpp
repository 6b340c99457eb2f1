#include "firmware/pipeline_setup.hpp"

#include <cstdio>
#include <new>
#include <stdexcept>
#include <string>

#include "hal/storage/file_tile_store.hpp"
#include "sched/available_memory.hpp"

namespace terrastat::firmware {
namespace {

constexpr std::uint64_t kMiB = std::uint64_t{1} << 20U;

unsigned long long mib_up(std::uint64_t b) { return (b + kMiB - 1) / kMiB; }

std::string parts(const pipeline::PipelineMemory& m) {
  char buf[192];
  std::snprintf(buf, sizeof buf,
                "local maps %llu, global tile pools %llu, scan buffers %llu, rings and "
                "snapshots %llu",
                mib_up(m.local_maps()), mib_up(m.global), mib_up(m.scan_buffers),
                mib_up(m.object + m.snapshots));
  return buf;
}

}  // namespace

std::string memory_refusal(const pipeline::PipelineMemory& plan, std::uint64_t available_bytes,
                           bool locked) {
  return "the pipeline needs about " + std::to_string(mib_up(plan.total())) + " MiB (" +
         parts(plan) + "), only " + std::to_string(available_bytes / kMiB) +
         " MiB are available (MemAvailable" +
         (locked ? ", no swap: the run locks its memory" : " + SwapFree") +
         "; within RLIMIT_AS, RLIMIT_DATA and the cgroup's limit): fewer [terrain_map] cells "
         "(cells_x, cells_y), fewer [global_tiles] pool tiles (terrain_pool_tiles, "
         "trav_pool_tiles) or [lidar] scan_slots, or a machine with more memory";
}

std::string memory_plan_line(const pipeline::PipelineMemory& plan) {
  return "about " + std::to_string(mib_up(plan.total())) + " MiB at start-up (" + parts(plan) + ")";
}

bool open_pipeline(const RunOptions& o, RunReport& rep) {
  const auto cal = o.lidar_calibration ? o.lidar_calibration
                                       : hal::velodyne::default_calibration(o.pipeline.lidar.model);
  if (!cal) {
    rep.error = "no built-in calibration for the configured lidar model";
    return false;
  }
  if (!o.map_dir.empty()) {
    std::string err;
    rep.store = hal::FileTileStore::open(o.map_dir, err);
    if (!rep.store) {
      rep.error = "map folder: " + err;
      return false;
    }
  }
  rep.memory_plan = pipeline::pipeline_memory(o.pipeline);
  // Threaded runs mlockall (Executive::init): their pages must fit in RAM, not swap.
  const bool locked = !o.virtual_clock;
  const std::uint64_t available = sched::available_memory_bytes(
      locked ? sched::MemoryUse::kLocked : sched::MemoryUse::kPageable);
  if (rep.memory_plan.total() > available) {
    rep.error = memory_refusal(rep.memory_plan, available, locked);
    return false;
  }
  try {
    rep.pipeline =
        std::make_unique<pipeline::Pipeline>(o.pipeline, *cal, 0.0, 0.0, rep.store.get());
  } catch (const std::invalid_argument& e) {
    rep.error = e.what();
    return false;
  } catch (const std::bad_alloc&) {
    rep.error = "out of memory allocating the pipeline: it needs " +
                memory_plan_line(rep.memory_plan) + ", and " + std::to_string(available / kMiB) +
                " MiB were available just before";
    return false;
  }
  pipeline::GlobalStage& g = rep.pipeline->global();
  const std::string err =
      g.start(o.resume ? pipeline::GlobalStart::kResumeOrFresh : pipeline::GlobalStart::kFresh);
  if (!err.empty()) {
    rep.error = "map folder " + o.map_dir + ": " + err +
                (o.resume ? "" : " (--resume continues it; or choose another --out)");
    return false;
  }
  if (o.resume && !o.map_dir.empty()) {
    // Said on stderr at start-up: which checkpoint a restart continues, or that there was none.
    const auto what = [](bool resumed, std::uint64_t seq) {
      return resumed ? "checkpoint #" + std::to_string(seq) + " resumed"
                     : std::string("no checkpoint: fresh");
    };
    std::fprintf(stderr, "terrastatd: map folder %s: terrain %s, traversability %s\n",
                 o.map_dir.c_str(),
                 what(g.resumed_terrain(), g.terrain().checkpoint_sequence()).c_str(),
                 what(g.resumed_trav(), g.trav().checkpoint_sequence()).c_str());
  }
  return true;
}

}  // namespace terrastat::firmware

#include "firmware/pipeline_setup.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "hal/storage/file_tile_store.hpp"

namespace terrastat::firmware {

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
  try {
    rep.pipeline =
        std::make_unique<pipeline::Pipeline>(o.pipeline, *cal, 0.0, 0.0, rep.store.get());
  } catch (const std::invalid_argument& e) {
    rep.error = e.what();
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

#pragma once
// The run's pipeline allocated (every map, ring and snapshot buffer: pipeline::Pipeline),
// with its global maps over the map folder's tile store (hal::FileTileStore, locked) when
// o.map_dir is set, started fresh or, with o.resume, from the folder's checkpoint (which
// one is said on stderr). The lidar calibration: o.lidar_calibration, else the model's
// built-in table.
//
// Start-up, main thread: allocates, reads the folder. rep owns the store and the pipeline
// (rep.store declared first, so it outlives the pipeline that points to it). False with
// rep.error set, nothing started.
#include "firmware/daemon_run.hpp"

namespace terrastat::firmware {

bool open_pipeline(const RunOptions& o, RunReport& rep);

}  // namespace terrastat::firmware

#pragma once
// What terrastatd leaves behind at the end of a run (the non-real-time end, after every
// task stopped): besides the tiled checkpoint in the map folder, the global maps' known
// tiles as single map files (dense windows, each written atomically through a 1 MiB
// buffer, not one write(2) per cell) and the one-page summary. Empty string on success.
#include <string>

#include "firmware/daemon_run.hpp"

namespace terrastat::firmware {

// Allocates the dense windows (pipeline::GlobalStage::dense_terrain); may read stored tiles.
std::string save_maps(pipeline::Pipeline& p, const std::string& dir);
// The summary: what ran, rates, misses, health; also printed to stdout.
std::string write_summary(const RunReport& r, const RunOptions& o, const std::string& path);

}  // namespace terrastat::firmware

#pragma once
// What terrastatd leaves behind at the end of a run (the non-real-time end, after every
// task stopped): the global maps as map files (each written atomically through a 1 MiB
// buffer, not one write(2) per cell) and the one-page summary. Empty string on success.
#include <string>

#include "firmware/replay_run.hpp"

namespace terrastat::firmware {

std::string save_maps(const pipeline::Pipeline& p, const std::string& dir);
// The summary: what ran, rates, misses, health; also printed to stdout.
std::string write_summary(const ReplayRunReport& r, const ReplayRunOptions& o,
                          const std::string& path);

}  // namespace terrastat::firmware

#pragma once
// Warm-up of every path that allocates or faults on first use, so that none of it happens
// on a task's job: one rollover fit (OpenBLAS and LAPACKE, OpenBLAS forced single-threaded:
// its own thread pool would compete with the real-time tasks), one lidar packet through a
// decoder, one INS log through framer and decoder. Start-up only (it allocates), main
// thread, before the executive starts; bench_firmware calls it before its timed loops too.
#include "pipeline/stages.hpp"

namespace terrastat::firmware {

void warm_up(const pipeline::PipelineConfig& config);

}  // namespace terrastat::firmware

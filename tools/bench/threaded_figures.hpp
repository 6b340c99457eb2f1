#pragma once
// bench_firmware's threaded figures: terrastatd's replay at 1x on the executive (the same
// run_daemon terrastatd calls), every thread's CPU per second of lidar data, per-task WCET,
// p99 and misses, the scan -> published-snapshot latency and the process's peak RSS, as
// `<tag>_...: value unit` lines on stdout. Bench only.
#include <optional>
#include <string>

#include "config/firmware_config.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/stages.hpp"

namespace terrastat::bench {

// One run of `pcap` + `ins` (lidar_s seconds of lidar data) with the task set of `fw` and
// the pipeline `cfg`. False on failure (said on stderr).
bool threaded_figures(const char* tag, const std::string& pcap, const std::string& ins,
                      double lidar_s, const config::FirmwareConfig& fw,
                      const pipeline::PipelineConfig& cfg,
                      const std::optional<hal::velodyne::Calibration>& cal);

}  // namespace terrastat::bench

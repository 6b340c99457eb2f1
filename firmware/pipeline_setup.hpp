#pragma once
// The run's pipeline allocated (every map, ring and snapshot buffer: pipeline::Pipeline),
// with its global maps over the map folder's tile store (hal::FileTileStore, locked) when
// o.map_dir is set, started fresh or, with o.resume, from the folder's checkpoint (which
// one is said on stderr). The lidar calibration: o.lidar_calibration, else the model's
// built-in table.
//
// Before anything is allocated, the pipeline's memory plan (pipeline/memory_plan.hpp) is
// checked against what the machine and the process's limits can still give
// (sched::available_memory_bytes, without swap for a threaded run, which locks its memory;
// the replay's inputs are loaded by then). The plan is the pipeline's: thread stacks, the
// devices' buffers and the audit log come after it, a few MiB (the shipped run's peak
// resident size is ~20 MiB above its 212 MiB plan). A configuration
// that validates but does not fit is refused with its figures, not left to std::bad_alloc or
// the OOM killer half-way through the start. A std::bad_alloc all the same (the figure is a
// plan: memory can go between the check and the allocation) is refused the same way.
//
// Start-up, main thread: allocates, reads the folder. rep owns the store and the pipeline
// (rep.store declared first, so it outlives the pipeline that points to it). False with
// rep.error set, nothing started.
#include <cstdint>
#include <string>

#include "firmware/daemon_run.hpp"
#include "pipeline/memory_plan.hpp"

namespace terrastat::firmware {

bool open_pipeline(const RunOptions& o, RunReport& rep);

// "the pipeline needs about N MiB (local maps A, global tile pools B, scan buffers C, rings and
// snapshots D), only M MiB are available (...): what to make smaller" (sizes in MiB, rounded
// up; M rounded down). `locked`: the run locks its memory (no swap counted).
std::string memory_refusal(const pipeline::PipelineMemory& plan, std::uint64_t available_bytes,
                           bool locked);
// "about N MiB at start-up (local maps A, global tile pools B, scan buffers C, rings and
// snapshots D)": --check-config and the summary.
std::string memory_plan_line(const pipeline::PipelineMemory& plan);

}  // namespace terrastat::firmware

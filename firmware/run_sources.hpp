#pragma once
// The run's inputs behind the source interfaces (input_source.hpp): a replay's files loaded
// whole into memory (replay_source.hpp: the tasks never touch a file), or live the Velodyne
// UDP receiver and the INS serial port or CAN source (live_source.hpp, live_can_ins.hpp),
// opened after the pipeline's allocation and before anything starts.
//
// Start-up and the end only, main thread: loading and opening allocate and may block on the
// files and devices. Sources owns the objects; the tasks get plain pointers (RunState), and
// the Sources must outlive the executive.
#include <memory>
#include <string>

#include "firmware/daemon_run.hpp"
#include "firmware/input_source.hpp"
#include "firmware/live_can_ins.hpp"
#include "firmware/live_source.hpp"
#include "hal/replay/replay_feed.hpp"

namespace terrastat::firmware {

struct Sources {
  std::unique_ptr<hal::replay::ReplayFeed> feed;
  std::unique_ptr<LidarSource> lidar;
  std::unique_ptr<InsSource> ins;
  const LiveLidarSource* live_lidar = nullptr;     // the same objects, for their counters
  LiveInsSource* live_ins = nullptr;               // non-const: start-up gives it the PPS line
  const LiveCanInsSource* live_can_ins = nullptr;  // [ins] source = "can" instead
};

// The capture and the INS stream (o.pcap_path, o.ins_path, at most o.max_replay_bytes) into
// memory with their time indexes. False with rep.error set.
bool load_replay(const RunOptions& o, Sources& s, RunReport& rep);

// The live devices of o.live_input: a receive buffer smaller than asked is a warning on
// stderr (not fatal). False with rep.error set (a missing device: nothing started).
bool open_live(const RunOptions& o, Sources& s, RunReport& rep);

// The live sources' counter lines by cause (counter_lines.hpp), after the run.
std::string live_counts(const Sources& s);

}  // namespace terrastat::firmware

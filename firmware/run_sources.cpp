#include "firmware/run_sources.hpp"

#include <cstdio>

#include "firmware/counter_lines.hpp"
#include "firmware/replay_source.hpp"
#include "firmware/task_set.hpp"

namespace terrastat::firmware {

bool load_replay(const RunOptions& o, Sources& s, RunReport& rep) {
  s.feed = std::make_unique<hal::replay::ReplayFeed>();
  if (!s.feed->load(o.pcap_path, o.ins_path, o.max_replay_bytes, &rep.error)) {
    return false;
  }
  s.lidar = std::make_unique<ReplayLidarSource>(*s.feed, o.pipeline.lidar.leap_seconds);
  s.ins = std::make_unique<ReplayInsSource>(*s.feed);
  return true;
}

bool open_live(const RunOptions& o, Sources& s, RunReport& rep) {
  auto lidar = std::make_unique<LiveLidarSource>();
  if (!lidar->open(o.live_input, &rep.error)) {
    return false;
  }
  if (lidar->receive_buffer_granted() < lidar->receive_buffer_asked()) {
    // Not fatal (the receiver works), but a sensor burst or a stall then overflows it: said
    // at start-up, where the bring-up sees it, and in the summary's udp line.
    std::fprintf(stderr,
                 "terrastatd: warning: lidar receive buffer %d KiB of %d KiB asked: "
                 "net.core.rmem_max caps it (raise it, docs/hardening.md)\n",
                 lidar->receive_buffer_granted() / 1024, lidar->receive_buffer_asked() / 1024);
  }
  if (o.live_input.ins_source == "can") {
    auto can = std::make_unique<LiveCanInsSource>();
    if (!can->open(o.live_input, o.pipeline.lidar.leap_seconds, &rep.error)) {
      return false;
    }
    s.live_can_ins = can.get();
    s.ins = std::move(can);
  } else {
    auto ins = std::make_unique<LiveInsSource>();
    if (!ins->open(o.live_input, o.tasks[static_cast<std::size_t>(TaskId::kIns)].period_ns,
                   &rep.error)) {
      return false;
    }
    s.live_ins = ins.get();
    s.ins = std::move(ins);
  }
  s.live_lidar = lidar.get();
  s.lidar = std::move(lidar);
  return true;
}

std::string live_counts(const Sources& s) {
  return udp_counts(*s.live_lidar) +
         (s.live_can_ins != nullptr ? can_ins_counts(*s.live_can_ins) : serial_counts(*s.live_ins));
}

}  // namespace terrastat::firmware

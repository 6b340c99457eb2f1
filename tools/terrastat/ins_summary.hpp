#pragma once
// terrastat ins FILE's analysis (cmd_ins.cpp): a NovAtel byte stream framed, decoded and
// gated as terrastatd's INS stage does (hal/ins), summarised (message counts, INS status
// changes, poses the gate accepted, distance, duration, sigma ranges) and printed through
// the command's Report (text and --json fields). The accepted poses can also go to a CSV
// (ENU map frame, SI units, GPS-time nanoseconds). Allocates (the counts' map, the status
// lines); one thread; off any real-time path.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "core/common/time.hpp"
#include "hal/ins/ins_gate.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "tools/terrastat/files.hpp"
#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

// The smallest and largest of the values added.
struct InsRange {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
};

struct InsSummary {
  std::map<std::string, int> counts;
  hal::novatel::DecodeStats decode;
  std::vector<std::string> status_changes;
  bool have_status = false;
  std::uint32_t status = 0;
  std::size_t poses = 0;
  double distance_m = 0.0;
  terrastat::TimeNs first_ns = 0;
  terrastat::TimeNs last_ns = 0;
  InsRange sigma[6];  // east, north, up (m); roll, pitch, yaw (rad)
};

// Frames, decodes and gates `bytes` (the INS gate with `gate_cfg`, its pose history 16 deep
// with a 1 s gap), with a progress line on `report`; each accepted pose also to `csv` when
// not null. `framing` and `gating` get the framer's and the gate's counters.
InsSummary summarise_ins(const std::vector<std::byte>& bytes,
                         const hal::ins::InsGateConfig& gate_cfg, OutputFile* csv,
                         const Report& report, hal::novatel::FramerStats& framing,
                         hal::ins::InsGateStats& gating);

// The summary as text (Report::say) and --json fields.
void print_ins_summary(Report& r, const InsSummary& s, const hal::novatel::FramerStats& f,
                       const hal::ins::InsGateStats& g);

}  // namespace terrastat::cli

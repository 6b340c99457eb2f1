#pragma once
// Shared by the live bring-up views (decode --live, ins --serial). Tools only.
//  * StopOnSignal: while it lives, Ctrl-C / SIGTERM only raise a flag the view's loop polls,
//    so the view ends with its totals and exit status instead of being killed (one at a time).
//  * draw_status: the once-a-second status block, redrawn in place on a terminal (cursor up
//    over the previous block, clear to the end), printed as plain text otherwise.
#include <string>

#include "tools/terrastat/report.hpp"

namespace terrastat::cli {

// `lines`: how many lines the block has; `drawn`: whether one is on screen (updated).
void draw_status(Report& report, const std::string& text, int lines, bool tty, bool& drawn);

class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  StopOnSignal(StopOnSignal&&) = delete;
  StopOnSignal& operator=(StopOnSignal&&) = delete;
  [[nodiscard]] bool requested() const;
};

}  // namespace terrastat::cli

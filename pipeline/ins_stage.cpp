#include "pipeline/ins_stage.hpp"

#include <variant>

#include "hal/ins/time_base.hpp"

namespace terrastat::pipeline {

void InsStage::drain_frames() noexcept {
  hal::novatel::Frame frame;
  while (framer_.next(frame)) {  // bounded by the framer's buffer
    const hal::novatel::DecodeResult r = hal::novatel::decode(frame, message_);
    decode_.count(r);
    if (r != hal::novatel::DecodeResult::kOk) {
      continue;
    }
    ++counters_.messages;
    if (gate_.on_message(message_) == hal::ins::GateResult::kAccepted) {
      ++counters_.poses;
      if (const auto* pva = std::get_if<hal::novatel::InsPva>(&message_.body)) {
        if (const auto t = hal::ins::gps_time_ns(pva->week, pva->seconds)) {
          counters_.last_pose = GpsNs{*t};
        }
      }
    }
  }
}

void InsStage::on_sample(const hal::ins::InsSample& sample) noexcept {
  ++counters_.messages;
  if (gate_.on_sample(sample) == hal::ins::GateResult::kAccepted) {
    ++counters_.poses;
    counters_.last_pose = GpsNs{sample.t_gps_ns};
  }
}

void InsStage::on_bytes(std::span<const std::byte> bytes) noexcept {
  // Each pass takes bytes and drains the frames they complete, which frees room; a pass
  // that takes nothing ends the loop (the framer counts what it could not take).
  while (!bytes.empty()) {
    const std::size_t n = framer_.write(bytes);
    bytes = bytes.subspan(n);
    drain_frames();
    if (n == 0) {
      break;
    }
  }
}

}  // namespace terrastat::pipeline

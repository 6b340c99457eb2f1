#include "hal/ins/n2k_fast_packet.hpp"

#include <algorithm>
#include <cstring>

namespace terrastat::hal::n2k {

J1939Id parse_j1939_id(std::uint32_t id29) noexcept {
  J1939Id id;
  id.priority = static_cast<std::uint8_t>((id29 >> 26U) & 0x7U);
  id.source = static_cast<std::uint8_t>(id29 & 0xFFU);
  const std::uint32_t dp = (id29 >> 24U) & 0x3U;  // EDP and DP
  const std::uint32_t pf = (id29 >> 16U) & 0xFFU;
  const std::uint32_t ps = (id29 >> 8U) & 0xFFU;
  if (pf < 240U) {  // PDU1: PS is the destination address
    id.pgn = (dp << 16U) | (pf << 8U);
    id.destination = static_cast<std::uint8_t>(ps);
  } else {
    id.pgn = (dp << 16U) | (pf << 8U) | ps;
    id.destination = 0xFF;
  }
  return id;
}

std::uint32_t make_j1939_id(const J1939Id& id) noexcept {
  std::uint32_t v = (static_cast<std::uint32_t>(id.priority & 0x7U) << 26U) |
                    ((id.pgn & 0x3FFFFU) << 8U) | id.source;
  if (((id.pgn >> 8U) & 0xFFU) < 240U) {
    v = (v & ~0xFF00U) | (static_cast<std::uint32_t>(id.destination) << 8U);
  }
  return v;
}

FastPacketAssembler::Slot* FastPacketAssembler::find(std::uint32_t pgn, std::uint8_t source,
                                                     TimeNs t_ns) noexcept {
  for (Slot& s : slots_) {
    if (s.active && t_ns - s.started_ns > max_age_ns_) {
      s.active = false;
      ++stats_.stale;
    }
    if (s.active && s.pgn == pgn && s.source == source) {
      return &s;
    }
  }
  return nullptr;
}

FastPacketAssembler::Slot* FastPacketAssembler::claim(TimeNs t_ns) noexcept {
  for (Slot& s : slots_) {
    if (!s.active) {
      return &s;
    }
  }
  static_cast<void>(t_ns);
  ++stats_.no_slot;
  return nullptr;
}

bool FastPacketAssembler::start(const CanFrame& f, const J1939Id& id, TimeNs t_ns,
                                FastPacketMessage& out) noexcept {
  const std::size_t length = f.data[1];
  if (length > kFastPacketMax || f.len < 2) {
    ++stats_.bad_frame;
    return false;
  }
  Slot* s = claim(t_ns);
  if (s == nullptr) {
    return false;
  }
  s->active = true;
  s->pgn = id.pgn;
  s->source = id.source;
  s->sequence = static_cast<std::uint8_t>(f.data[0] >> 5U);
  s->next_index = 1;
  s->length = length;
  s->started_ns = t_ns;
  s->received = std::min<std::size_t>(f.len - 2U, 6);
  std::memcpy(s->data.data(), f.data.data() + 2, s->received);
  if (s->received >= s->length) {
    s->active = false;
    ++stats_.completed;
    out = {s->pgn, s->source, std::span(s->data.data(), s->length)};
    return true;
  }
  return false;
}

bool FastPacketAssembler::push(const CanFrame& f, TimeNs t_ns, FastPacketMessage& out) noexcept {
  ++stats_.frames;
  if (!f.extended) {
    ++stats_.not_extended;
    return false;
  }
  if (f.len < 1 || f.len > 8) {
    ++stats_.bad_frame;
    return false;
  }
  const J1939Id id = parse_j1939_id(f.id);
  const auto sequence = static_cast<std::uint8_t>(f.data[0] >> 5U);
  const auto index = static_cast<std::uint8_t>(f.data[0] & 0x1FU);
  Slot* s = find(id.pgn, id.source, t_ns);
  if (index == 0) {
    if (s != nullptr) {
      s->active = false;
      ++stats_.restarted;
    }
    return start(f, id, t_ns, out);
  }
  if (s == nullptr) {
    ++stats_.orphan;
    return false;
  }
  if (sequence != s->sequence || index != s->next_index) {
    s->active = false;
    ++stats_.sequence_errors;
    return false;
  }
  const std::size_t n = std::min<std::size_t>(f.len - 1U, s->length - s->received);
  std::memcpy(s->data.data() + s->received, f.data.data() + 1, n);
  s->received += n;
  ++s->next_index;
  if (s->received < s->length) {
    return false;
  }
  s->active = false;
  ++stats_.completed;
  out = {s->pgn, s->source, std::span(s->data.data(), s->length)};
  return true;
}

std::size_t encode_fast_packet(const J1939Id& id, std::uint8_t sequence,
                               std::span<const std::uint8_t> payload,
                               std::span<CanFrame> out) noexcept {
  if (payload.size() > kFastPacketMax) {
    return 0;
  }
  const std::size_t frames = payload.size() <= 6 ? 1 : 1 + (payload.size() - 6 + 6) / 7;
  if (frames > out.size()) {
    return 0;
  }
  std::size_t pos = 0;
  for (std::size_t i = 0; i < frames; ++i) {
    CanFrame& f = out[i];
    f = {};
    f.id = make_j1939_id(id);
    f.extended = true;
    f.len = 8;
    f.data.fill(0xFF);  // unused bytes of the last frame, as NMEA 2000 pads them
    f.data[0] = static_cast<std::uint8_t>(((sequence & 0x7U) << 5U) | i);
    std::size_t at = 1;
    if (i == 0) {
      f.data[1] = static_cast<std::uint8_t>(payload.size());
      at = 2;
    }
    const std::size_t n = std::min(payload.size() - pos, 8 - at);
    std::memcpy(f.data.data() + at, payload.data() + pos, n);
    pos += n;
  }
  return frames;
}

}  // namespace terrastat::hal::n2k

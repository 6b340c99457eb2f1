#include "hal/ins/novatel_framer.hpp"

#include <algorithm>
#include <cstring>

#include "core/common/crc.hpp"
#include "hal/ins/novatel_protocol.hpp"

namespace terrastat::hal::novatel {
namespace {

constexpr auto u8(std::byte b) { return static_cast<std::uint8_t>(b); }

bool is_sync_start(std::uint8_t b) { return b == kSync0 || b == '#' || b == '%'; }

int hex_value(std::uint8_t c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  return -1;
}

bool parse_hex32(std::span<const std::byte> digits, std::uint32_t& out) {
  std::uint32_t v = 0;
  for (const std::byte d : digits) {
    const int h = hex_value(u8(d));
    if (h < 0) {
      return false;
    }
    v = (v << 4U) | static_cast<std::uint32_t>(h);
  }
  out = v;
  return true;
}

std::uint32_t load_u32_le(const std::byte* p) {
  return static_cast<std::uint32_t>(u8(p[0])) | (static_cast<std::uint32_t>(u8(p[1])) << 8U) |
         (static_cast<std::uint32_t>(u8(p[2])) << 16U) |
         (static_cast<std::uint32_t>(u8(p[3])) << 24U);
}

}  // namespace

Framer::Framer(const FramerConfig& config) noexcept : config_(config) {
  // Two maximal frames must fit so that a bad length never starves the buffer.
  config_.max_binary_body =
      std::min(config_.max_binary_body, kCapacity / 2 - kLongHeaderBytes - kCrcBytes - 255);
  config_.max_ascii_chars = std::min(config_.max_ascii_chars, kCapacity / 2);
}

std::size_t Framer::write(std::span<const std::byte> data) noexcept {
  if (begin_ > 0 && end_ + data.size() > kCapacity) {
    const std::size_t held = end_ - begin_;
    std::memmove(buffer_.data(), buffer_.data() + begin_, held);
    begin_ = 0;
    end_ = held;
  }
  const std::size_t n = std::min(data.size(), kCapacity - end_);
  if (n > 0) {
    std::memcpy(buffer_.data() + end_, data.data(), n);
  }
  end_ += n;
  stats_.bytes_in += n;
  stats_.short_writes += n < data.size() ? 1U : 0U;
  return n;
}

void Framer::skip_garbage() noexcept {
  std::size_t i = begin_ + 1;
  while (i < end_ && !is_sync_start(u8(buffer_[i]))) {
    ++i;
  }
  // Receivers interleave command replies ("<OK", "[COM1]") and NMEA with their logs; that
  // text is expected, binary junk is not, so they are counted apart.
  for (std::size_t k = begin_; k < i; ++k) {
    const auto c = u8(buffer_[k]);
    if ((c >= 0x20 && c <= 0x7E) || c == '\r' || c == '\n') {
      ++stats_.text_bytes;
    } else {
      ++stats_.garbage_bytes;
    }
  }
  begin_ = i;
}

bool Framer::next(Frame& frame) noexcept {
  // Each pass consumes at least one byte or returns, so the loop is bounded by buffered().
  while (begin_ < end_) {
    const std::uint8_t b = u8(buffer_[begin_]);
    Step step = Step::kReject;
    if (b == kSync0) {
      step = try_binary(frame);
    } else if (b == '#' || b == '%') {
      step = try_ascii(frame);
    } else {
      skip_garbage();
      continue;
    }
    if (step == Step::kFrame) {
      return true;
    }
    if (step == Step::kNeedMore) {
      return false;
    }
    ++begin_;  // rejected: the real frame may start inside the bytes we just examined
  }
  begin_ = 0;
  end_ = 0;
  ascii_checked_ = 0;
  return false;
}

Framer::Step Framer::try_binary(Frame& frame) noexcept {
  const std::byte* p = buffer_.data() + begin_;
  const std::size_t avail = end_ - begin_;
  if (avail < 4) {
    return Step::kNeedMore;
  }
  if (u8(p[1]) != kSync1 || (u8(p[2]) != kSyncLong && u8(p[2]) != kSyncShort)) {
    ++stats_.garbage_bytes;
    return Step::kReject;
  }
  const bool is_long = u8(p[2]) == kSyncLong;
  std::size_t header_len = kShortHeaderBytes;
  std::size_t body_len = u8(p[3]);
  if (is_long) {
    header_len = u8(p[3]);
    if (header_len < kLongHeaderBytes) {
      ++stats_.length_errors;
      return Step::kReject;
    }
    if (avail < 10) {
      return Step::kNeedMore;
    }
    body_len = static_cast<std::size_t>(u8(p[8])) | (static_cast<std::size_t>(u8(p[9])) << 8U);
  } else if (avail < kShortHeaderBytes) {
    return Step::kNeedMore;
  }
  if (body_len > config_.max_binary_body) {
    ++stats_.length_errors;
    return Step::kReject;
  }
  const std::size_t total = header_len + body_len + kCrcBytes;
  if (avail < total) {
    return Step::kNeedMore;
  }
  const std::size_t covered = header_len + body_len;
  const std::uint32_t crc = crc32_novatel(std::span(p, covered));
  if (crc != load_u32_le(p + covered)) {
    ++stats_.crc_errors;
    return Step::kReject;
  }
  frame.format = is_long ? FrameFormat::kBinaryLong : FrameFormat::kBinaryShort;
  frame.message_id = static_cast<std::uint16_t>(u8(p[4]) | static_cast<unsigned>(u8(p[5]) << 8U));
  frame.bytes = std::span(p, total);
  frame.header = std::span(p, header_len);
  frame.body = std::span(p + header_len, body_len);
  frame.text = {};
  ++stats_.frames_binary;
  begin_ += total;
  return Step::kFrame;
}

Framer::Step Framer::try_ascii(Frame& frame) noexcept {
  const std::byte* p = buffer_.data() + begin_;
  const std::size_t avail = end_ - begin_;
  const std::size_t limit = std::min(avail, config_.max_ascii_chars);
  // Resume where the last call for this candidate stopped (those characters were checked).
  std::size_t star = std::max<std::size_t>(1, ascii_checked_);
  ascii_checked_ = 0;  // set again below only if this candidate needs more bytes
  while (star < limit) {
    const auto c = u8(p[star]);
    if (c == '*') {
      break;
    }
    // A frame is printable text on one line; anything else means this was not a frame.
    if (c < 0x20 || c > 0x7E || c == '#' || c == '%') {
      ++stats_.ascii_format_errors;
      return Step::kReject;
    }
    ++star;
  }
  if (star >= limit) {
    if (avail >= config_.max_ascii_chars) {
      ++stats_.length_errors;
      return Step::kReject;
    }
    ascii_checked_ = star;
    return Step::kNeedMore;
  }
  const std::size_t total = star + 1 + 8;
  if (avail < total) {
    return Step::kNeedMore;
  }
  std::uint32_t stored = 0;
  if (!parse_hex32(std::span(p + star + 1, 8), stored)) {
    ++stats_.ascii_format_errors;
    return Step::kReject;
  }
  if (crc32_novatel(std::span(p + 1, star - 1)) != stored) {
    ++stats_.crc_errors;
    return Step::kReject;
  }
  frame.format = u8(p[0]) == '#' ? FrameFormat::kAsciiLong : FrameFormat::kAsciiShort;
  frame.message_id = 0;
  frame.bytes = std::span(p, total);
  frame.header = {};
  frame.body = {};
  frame.text = std::string_view(reinterpret_cast<const char*>(p + 1), star - 1);
  ++stats_.frames_ascii;
  begin_ += total;
  return Step::kFrame;
}

void Framer::finish() noexcept {
  stats_.truncated_bytes += end_ - begin_;
  begin_ = 0;
  end_ = 0;
  ascii_checked_ = 0;
}

}  // namespace terrastat::hal::novatel

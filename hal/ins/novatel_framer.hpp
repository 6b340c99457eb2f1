#pragma once
// Streaming framer for NovAtel logs: takes bytes in whatever chunks the transport delivers
// (a serial read returns any length), finds binary (AA 44 12 / AA 44 13) and ASCII
// (#...*xxxxxxxx / %...*xxxxxxxx) frames, checks the length against fixed bounds before
// trusting it, verifies the CRC and hands out complete frames. After garbage or a bad frame
// it moves one byte on and searches again, so a good frame right behind a bad one is kept.
// Fixed buffer, no allocation, every loop bounded by the bytes held; a frame that arrives
// in many small reads is scanned once (the scan resumes where the last read stopped).
//
//   while (!chunk.empty()) {
//     chunk = chunk.subspan(framer.write(chunk));
//     while (framer.next(frame)) handle(frame);
//   }
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace terrastat::hal::novatel {

enum class FrameFormat : std::uint8_t { kBinaryLong, kBinaryShort, kAsciiLong, kAsciiShort };

// A verified frame. Spans point into the framer's buffer and stay valid until the next
// write() or next() call.
struct Frame {
  FrameFormat format = FrameFormat::kBinaryLong;
  std::uint16_t message_id = 0;       // binary only (ASCII: decode the name)
  std::span<const std::byte> bytes;   // whole frame, sync to CRC inclusive
  std::span<const std::byte> header;  // binary header
  std::span<const std::byte> body;    // binary body
  std::string_view text;              // ASCII: characters between the sync and '*'
};

struct FramerStats {
  std::uint64_t bytes_in = 0;  // bytes write() took (each byte once)
  // write() calls that took fewer bytes than offered because the buffer was full: back-
  // pressure, not loss (the caller keeps the rest and offers it again after next()), so it
  // counts calls, never bytes; a caller that discards what write() refused counts its own.
  std::uint64_t short_writes = 0;
  std::uint64_t garbage_bytes = 0;  // non-text bytes skipped while searching for a sync
  std::uint64_t text_bytes = 0;     // printable text skipped: prompts, replies, NMEA
  std::uint64_t frames_binary = 0;
  std::uint64_t frames_ascii = 0;
  std::uint64_t crc_errors = 0;           // binary and ASCII
  std::uint64_t length_errors = 0;        // header or body length outside the bounds
  std::uint64_t ascii_format_errors = 0;  // non-printable char, no '*', bad hex CRC
  std::uint64_t truncated_bytes = 0;      // left in the buffer at finish()
};

struct FramerConfig {
  std::size_t max_binary_body = 8192;  // longest binary body accepted (bytes)
  std::size_t max_ascii_chars = 2048;  // longest ASCII frame accepted
};

class Framer {
 public:
  static constexpr std::size_t kCapacity = std::size_t{32} * 1024;

  explicit Framer(const FramerConfig& config = {}) noexcept;

  // Copies as much of `data` as fits; returns the bytes taken. Bytes it cannot take are
  // the caller's to offer again after draining with next().
  std::size_t write(std::span<const std::byte> data) noexcept;

  // Extracts the next verified frame; false when more bytes are needed.
  bool next(Frame& frame) noexcept;

  // End of stream: whatever is still buffered is a truncated frame; count and drop it.
  void finish() noexcept;

  [[nodiscard]] const FramerStats& stats() const noexcept { return stats_; }
  [[nodiscard]] std::size_t buffered() const noexcept { return end_ - begin_; }

 private:
  enum class Step : std::uint8_t { kFrame, kNeedMore, kReject };

  Step try_binary(Frame& frame) noexcept;
  Step try_ascii(Frame& frame) noexcept;
  void skip_garbage() noexcept;

  FramerConfig config_;
  FramerStats stats_;
  std::size_t begin_ = 0;  // first unconsumed byte
  std::size_t end_ = 0;    // one past the last byte held
  // An ASCII candidate at begin_ that needed more bytes: how many of its characters (from
  // begin_) were already checked printable with no '*', so the next call resumes there
  // instead of rescanning. A frame that arrives in reads of a few bytes (a serial port) is
  // then scanned once, not once per read (quadratic: up to 2048²/2 checks per frame). 0
  // when there is no such candidate; reset whenever begin_ moves or the buffer empties.
  std::size_t ascii_checked_ = 0;
  std::array<std::byte, kCapacity> buffer_{};
};

}  // namespace terrastat::hal::novatel

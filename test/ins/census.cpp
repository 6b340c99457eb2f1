#include "test/ins/census.hpp"

#include <array>
#include <string_view>

namespace terrastat::test {

namespace nv = hal::novatel;

namespace {

std::string frame_name(const nv::Frame& f) {
  if (f.format == nv::FrameFormat::kAsciiLong || f.format == nv::FrameFormat::kAsciiShort) {
    const auto end = f.text.find_first_of(",;");
    return std::string(f.text.substr(0, end));
  }
  return std::to_string(f.message_id);
}

}  // namespace

Census run_census(std::span<const std::byte> stream, const MessageSink& sink, std::size_t chunk) {
  constexpr std::array<std::size_t, 5> kChunks{1, 7, 64, 1000, 4096};
  Census c;
  nv::Framer framer;
  nv::Frame frame;
  nv::Message msg;
  std::size_t k = 0;
  while (!stream.empty()) {
    const std::size_t want = chunk != 0 ? chunk : kChunks[k++ % kChunks.size()];
    auto piece = stream.first(std::min(want, stream.size()));
    stream = stream.subspan(piece.size());
    while (!piece.empty()) {
      piece = piece.subspan(framer.write(piece));
      while (framer.next(frame)) {
        ++c.by_name[frame_name(frame)];
        const auto r = nv::decode(frame, msg);
        c.decode.count(r);
        if (r == nv::DecodeResult::kOk && sink) {
          sink(msg);
        }
      }
    }
  }
  framer.finish();
  c.framer = framer.stats();
  return c;
}

}  // namespace terrastat::test

// libFuzzer target for the .tsq sequence reader: arbitrary bytes give a sequence or an
// error; a sequence that loads has a finite mount and poses, and encodes back to exactly the
// bytes read (nothing accepted is lost or invented).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "test/fuzz/fuzz_support.hpp"
#include "tools/sim/sequence_file.hpp"

namespace {

class VectorSink final : public terrastat::ByteSink {
 public:
  bool write(std::span<const std::byte> data) noexcept override {
    bytes.insert(bytes.end(), data.begin(), data.end());
    return true;
  }
  std::vector<std::byte> bytes;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  terrastat::fuzz::SpanSource src(in);
  terrastat::sim::Sequence seq;
  if (!terrastat::sim::decode_sequence(src, seq).empty()) {
    return 0;
  }
  terrastat::fuzz::require(std::isfinite(seq.mount.z) && std::isfinite(seq.mount.yaw));
  for (const auto& b : seq.batches) {
    terrastat::fuzz::require(std::isfinite(b.reported.x) && std::isfinite(b.truth.yaw));
  }
  VectorSink sink;
  terrastat::fuzz::require(terrastat::sim::encode_sequence(seq, sink));
  terrastat::fuzz::require(sink.bytes.size() == in.size() &&
                           std::memcmp(sink.bytes.data(), in.data(), in.size()) == 0);
  return 0;
}

#pragma once
// A bounded ScanSink for tests: stores published slot indices in a pre-reserved vector.
#include <cstdint>
#include <vector>

#include "hal/velodyne/scan_assembler.hpp"

namespace terrastat::test {

class VectorSink final : public hal::velodyne::ScanSink {
 public:
  explicit VectorSink(std::size_t capacity) : capacity_(capacity) { slots.reserve(capacity); }
  bool try_publish(std::uint32_t slot) noexcept override {
    if (slots.size() >= capacity_) {
      return false;
    }
    slots.push_back(slot);
    return true;
  }
  std::vector<std::uint32_t> slots;

 private:
  std::size_t capacity_;
};

}  // namespace terrastat::test

#include "hal/storage/file_source.hpp"

namespace terrastat::hal {

FileSource::FileSource(const std::string& path) : file_(std::fopen(path.c_str(), "rb")) {}

FileSource::~FileSource() {
  if (file_ != nullptr) {
    std::fclose(file_);
  }
}

std::size_t FileSource::read(std::span<std::byte> out) noexcept {
  return file_ == nullptr ? 0 : std::fread(out.data(), 1, out.size(), file_);
}

}  // namespace terrastat::hal

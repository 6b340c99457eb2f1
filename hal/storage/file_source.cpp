#include "hal/storage/file_source.hpp"

#include <sys/stat.h>

namespace terrastat::hal {

FileSource::FileSource(const std::string& path) : file_(std::fopen(path.c_str(), "rb")) {
  struct stat st {};
  if (file_ != nullptr && ::fstat(::fileno(file_), &st) == 0 && S_ISREG(st.st_mode)) {
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
}

FileSource::~FileSource() {
  if (file_ != nullptr) {
    std::fclose(file_);
  }
}

std::size_t FileSource::read(std::span<std::byte> out) noexcept {
  const std::size_t n = file_ == nullptr ? 0 : std::fread(out.data(), 1, out.size(), file_);
  read_ += n;
  return n;
}

std::optional<std::uint64_t> FileSource::remaining() const noexcept {
  if (!size_) {
    return std::nullopt;
  }
  return *size_ > read_ ? *size_ - read_ : 0;
}

}  // namespace terrastat::hal

#include "hal/storage/write_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hal/storage/destination.hpp"
#include "hal/storage/file_ops.hpp"

namespace terrastat::hal {

std::string write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes) {
  const auto slash = path.find_last_of('/');
  const std::string folder =
      slash == std::string::npos ? std::string(".") : path.substr(0, slash == 0 ? 1 : slash);
  const int dir_fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd < 0) {
    return "cannot write " + path + ": its folder " + folder + ": " + std::strerror(errno);
  }
  const char* failed_call = nullptr;
  const int err =
      atomic_write(posix_file_ops(), path.c_str(), bytes.data(), bytes.size(), dir_fd, failed_call);
  ::close(dir_fd);
  if (err == 0) {
    return {};
  }
  if (failed_call != nullptr && std::strcmp(failed_call, kRefusedNonRegular) == 0) {
    const char* kind = non_regular_destination(path.c_str());
    return path + " exists and is " + (kind != nullptr ? std::string(kind) + ", " : "") +
           "not a regular file: refused to replace it";
  }
  return "cannot write " + path + " (" + (failed_call != nullptr ? failed_call : "?") +
         "): " + std::strerror(err);
}

}  // namespace terrastat::hal

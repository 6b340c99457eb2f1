#include "hal/storage/destination.hpp"

#include <sys/stat.h>

#include <cerrno>

namespace terrastat::hal {

const char* non_regular_destination(const char* path) noexcept {
  struct stat st {};
  if (::stat(path, &st) != 0) {
    // A loop would be replaced by the rename like any link: refused, it names no file.
    return errno == ELOOP ? "a symbolic link loop" : nullptr;
  }
  if (S_ISREG(st.st_mode)) {
    return nullptr;
  }
  if (S_ISDIR(st.st_mode)) {
    return "a directory";
  }
  if (S_ISCHR(st.st_mode)) {
    return "a character device";
  }
  if (S_ISBLK(st.st_mode)) {
    return "a block device";
  }
  if (S_ISFIFO(st.st_mode)) {
    return "a FIFO";
  }
  if (S_ISSOCK(st.st_mode)) {
    return "a socket";
  }
  return "an unknown kind of file";
}

}  // namespace terrastat::hal

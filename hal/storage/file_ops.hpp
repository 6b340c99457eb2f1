#pragma once
// The file system calls storage makes, behind an interface so that tests can inject faults:
// a failing write (full disk), or a simulated kill between any two calls (every call after
// the N-th fails and does nothing, which is what the file system sees of a process killed
// there). The real implementation is the plain POSIX call. Same contract as POSIX: -1 with
// errno set on failure. Thread role: whoever owns the storage object; no allocation.
#include <sys/types.h>

#include <cstddef>

namespace terrastat::hal {

class FileOps {
 public:
  FileOps() = default;
  FileOps(const FileOps&) = delete;
  FileOps& operator=(const FileOps&) = delete;
  FileOps(FileOps&&) = delete;
  FileOps& operator=(FileOps&&) = delete;
  virtual ~FileOps() = default;
  virtual int open(const char* path, int flags, mode_t mode) noexcept = 0;
  virtual ssize_t write(int fd, const void* data, std::size_t n) noexcept = 0;
  virtual ssize_t read(int fd, void* data, std::size_t n) noexcept = 0;
  virtual int fsync(int fd) noexcept = 0;
  virtual int close(int fd) noexcept = 0;
  virtual int rename(const char* from, const char* to) noexcept = 0;
  virtual int unlink(const char* path) noexcept = 0;
};

// The real calls (one shared stateless instance).
FileOps& posix_file_ops() noexcept;

// Writes all of `n` bytes (retrying short writes and EINTR); 0 or the errno.
int write_all(FileOps& ops, int fd, const void* data, std::size_t n) noexcept;

// Creates the temporary file `tmp` for writing, exclusively (O_CREAT | O_EXCL | O_NOFOLLOW):
// whatever already has that name is never opened, so a FIFO planted there cannot block the
// open and a link cannot be written through. The name is this process's own (it carries
// the PID), so an entry found there is a leftover of a killed run whose PID this process
// now has, or was planted: it is unlinked once and the create retried. A folder at the name
// cannot be unlinked: the open fails (EEXIST). Returns the fd or -1 with errno.
int open_temporary(FileOps& ops, const char* tmp) noexcept;

// Writes `n` bytes to `path` atomically: a temporary "<path>.tmp.<pid>" in the same folder,
// every byte, fsync, close, rename over `path`, then fsync of the folder `dir_fd` when it
// is ≥ 0. After a crash at any point `path` holds the old bytes or the new ones, never a
// mix; on failure the temporary is removed (if the process lives to do it). Returns 0 or
// the errno of the first failing call; `failed_call` names it. A destination that exists
// and is not a regular file (destination.hpp) is refused: EEXIST, nothing written, and
// `failed_call` is kRefusedNonRegular.
inline constexpr char kRefusedNonRegular[] = "refused to replace a non-regular file";
int atomic_write(FileOps& ops, const char* path, const void* data, std::size_t n, int dir_fd,
                 const char*& failed_call) noexcept;

}  // namespace terrastat::hal

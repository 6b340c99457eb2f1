#pragma once
// Inputs and outputs of the `terrastat` commands, under one rule (docs/cli.md):
//  * an input is a regular file no larger than a stated bound; a device or FIFO only when
//    the command was asked to read one (and then read up to the bound, never unbounded);
//  * an output is written to a temporary file in the destination's folder and renamed over
//    the destination only when complete (hal/storage AtomicFileSink: fsync, rename, folder
//    fsync), so an existing file is never harmed and nothing partial is left; every write
//    is checked. A destination that is a character device or FIFO (/dev/null, /dev/full,
//    a pipe) cannot be renamed over: it is written directly, still checking every write.
//  * outputs are opened (their temporary created) before the work starts, so an
//    unwritable destination fails at once, not after minutes of computation.
// Allocates; not for real-time paths.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "tools/render/image.hpp"

namespace terrastat::hal {
class AtomicFileSink;
}

namespace terrastat::cli {

inline constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;

// Empty when `path` may be read as an input (exists, is a regular file of at most
// `max_bytes`, or a character device/FIFO and `allow_device`); else the reason.
std::string check_input(const std::string& path, std::uint64_t max_bytes, bool allow_device);

// Reads a whole input after check_input(). A device is read up to `max_bytes`; when it had
// more, *truncated is set (never an unbounded read). Empty string on success.
std::string read_input(const std::string& path, std::uint64_t max_bytes, bool allow_device,
                       std::vector<std::byte>& out, bool* truncated);

class OutputFile {
 public:
  // Opens the temporary file (or the device) now; ok() says whether that worked.
  explicit OutputFile(std::string path);
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  OutputFile(OutputFile&&) = delete;
  OutputFile& operator=(OutputFile&&) = delete;
  ~OutputFile();  // without commit(): the temporary is removed, the destination untouched

  [[nodiscard]] bool ok() const { return error_.empty(); }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  void write(std::span<const std::byte> data);
  void print(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  // Flushes, fsyncs and renames (or closes the device). Empty string on success.
  std::string commit();

 private:
  void flush();
  void fail(const std::string& what);
  std::string path_;
  std::string error_;
  std::string buffer_;
  std::unique_ptr<hal::AtomicFileSink> sink_;  // regular destinations
  int device_fd_ = -1;                         // character devices and FIFOs
};

// Creates `dir` (and parents) when missing and proves it writable by creating and removing
// a file in it. Empty string on success, else the reason (never an exception).
std::string prepare_output_dir(const std::string& dir);

// Writes `image` as PNG to a temporary file next to `path`, checks it is complete (ends
// with the IEND chunk), fsyncs and renames it over `path`. Empty string on success.
std::string write_png_atomic(const render::Image& image, const std::string& path);

}  // namespace terrastat::cli

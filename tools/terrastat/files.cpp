#include "tools/terrastat/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "hal/storage/atomic_file.hpp"
#include "tools/render/png_writer.hpp"

namespace terrastat::cli {
namespace {

constexpr std::size_t kFlushBytes = std::size_t{256} * 1024;

std::string errno_text() { return std::strerror(errno); }

bool is_stream_device(mode_t m) { return S_ISCHR(m) || S_ISFIFO(m); }

std::string mib(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / kMiB);
  return buf;
}

}  // namespace

std::string check_input(const std::string& path, std::uint64_t max_bytes, bool allow_device) {
  if (path.empty()) {
    return "empty input path";
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    return "cannot open " + path + ": " + errno_text();
  }
  if (S_ISDIR(st.st_mode)) {
    return path + " is a directory, not a file";
  }
  if (!S_ISREG(st.st_mode)) {
    if (allow_device && is_stream_device(st.st_mode)) {
      return {};
    }
    return path + " is not a regular file" +
           (is_stream_device(st.st_mode) ? " (this command reads devices only when asked)" : "");
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    return path + " is " + mib(static_cast<std::uint64_t>(st.st_size)) + ", more than the " +
           mib(max_bytes) + " this command reads";
  }
  if (::access(path.c_str(), R_OK) != 0) {
    return "cannot read " + path + ": " + errno_text();
  }
  return {};
}

std::string read_input(const std::string& path, std::uint64_t max_bytes, bool allow_device,
                       std::vector<std::byte>& out, bool* truncated) {
  if (auto err = check_input(path, max_bytes, allow_device); !err.empty()) {
    return err;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return "cannot open " + path + ": " + errno_text();
  }
  out.clear();
  std::array<std::byte, std::size_t{64} * 1024> chunk{};
  std::string err;
  bool more = false;
  while (true) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0) {
      err = "cannot read " + path + ": " + errno_text();
      break;
    }
    if (n == 0) {
      break;
    }
    const std::size_t room = static_cast<std::size_t>(max_bytes) - out.size();
    const std::size_t take = std::min(room, static_cast<std::size_t>(n));
    out.insert(out.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(take));
    if (take < static_cast<std::size_t>(n) || out.size() >= max_bytes) {
      more = true;  // bounded: a device (or a file that grew) may have more
      break;
    }
  }
  ::close(fd);
  if (truncated != nullptr) {
    *truncated = more;
  }
  return err;
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) {
    fail("empty output path");
    return;
  }
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) {
      fail(path_ + " is a directory");
      return;
    }
    if (is_stream_device(st.st_mode)) {
      device_fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      if (device_fd_ < 0) {
        fail("cannot write " + path_ + ": " + errno_text());
      }
      return;
    }
    if (!S_ISREG(st.st_mode)) {
      fail(path_ + " exists and is not a regular file");
      return;
    }
  }
  sink_ = std::make_unique<hal::AtomicFileSink>(path_);
  if (!sink_->is_open()) {
    fail("cannot write " + path_ + ": " + sink_->error());
  }
}

OutputFile::~OutputFile() {
  if (device_fd_ >= 0) {
    ::close(device_fd_);
  }
}

void OutputFile::fail(const std::string& what) {
  if (error_.empty()) {
    error_ = what;
  }
}

void OutputFile::flush() {
  if (!ok() || buffer_.empty()) {
    buffer_.clear();
    return;
  }
  const auto bytes = std::as_bytes(std::span(buffer_.data(), buffer_.size()));
  if (sink_) {
    if (!sink_->write(bytes)) {
      fail("writing " + path_ + " failed: " + sink_->error());
    }
  } else {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(device_fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) {
        continue;
      }
      if (n <= 0) {
        fail("writing " + path_ + " failed: " + errno_text());
        break;
      }
      done += static_cast<std::size_t>(n);
    }
  }
  buffer_.clear();
}

void OutputFile::write(std::span<const std::byte> data) {
  if (!ok()) {
    return;
  }
  buffer_.append(reinterpret_cast<const char*>(data.data()), data.size());
  if (buffer_.size() >= kFlushBytes) {
    flush();
  }
}

void OutputFile::print(const char* fmt, ...) {
  if (!ok()) {
    return;
  }
  char small[512];
  std::va_list ap;
  va_start(ap, fmt);
  std::va_list copy;
  va_copy(copy, ap);
  const int n = std::vsnprintf(small, sizeof small, fmt, ap);
  va_end(ap);
  if (n < 0) {
    va_end(copy);
    fail("formatting output for " + path_ + " failed");
    return;
  }
  if (static_cast<std::size_t>(n) < sizeof small) {
    buffer_.append(small, static_cast<std::size_t>(n));
  } else {
    std::string big(static_cast<std::size_t>(n) + 1, '\0');
    std::vsnprintf(big.data(), big.size(), fmt, copy);
    buffer_.append(big.data(), static_cast<std::size_t>(n));
  }
  va_end(copy);
  if (buffer_.size() >= kFlushBytes) {
    flush();
  }
}

std::string OutputFile::commit() {
  flush();
  if (ok() && sink_ && !sink_->commit()) {
    fail("cannot complete " + path_ + ": " + sink_->error());
  }
  if (device_fd_ >= 0) {
    if (::close(device_fd_) != 0) {
      fail("closing " + path_ + " failed: " + errno_text());
    }
    device_fd_ = -1;
  }
  return error_;
}

std::string prepare_output_dir(const std::string& dir) {
  if (dir.empty()) {
    return "empty output folder name";
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return "cannot create output folder " + dir + ": " + ec.message();
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    return dir + " is not a folder";
  }
  const std::string probe = dir + "/.terrastat-probe." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    return "cannot write in output folder " + dir + ": " + errno_text();
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return {};
}

std::string write_png_atomic(const render::Image& image, const std::string& path) {
  // Encoded in memory, written and checked call by call, renamed into place only whole
  // (render::write_png → hal::write_file_atomic): no IEND probe needed afterwards.
  return render::write_png(image, path);
}

}  // namespace terrastat::cli

#pragma once
// A scratch folder per test, on tmpfs when there is one (the crash tests fsync thousands of
// small files; on tmpfs that costs nothing and the semantics under test — rename, unlink,
// what a killed process leaves — are the same).
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

namespace terrastat::test {

class Scratch {
 public:
  explicit Scratch(const std::string& tag) {
    static std::atomic<int> serial{0};
    const std::filesystem::path shm("/dev/shm");
    std::error_code ec;
    const std::filesystem::path base =
        std::filesystem::is_directory(shm, ec) && ::access("/dev/shm", W_OK) == 0
            ? shm
            : std::filesystem::temp_directory_path();
    path_ = base / ("terrastat-" + tag + "-" + std::to_string(::getpid()) + "-" +
                    std::to_string(serial++));
    std::filesystem::remove_all(path_, ec);
    std::filesystem::create_directories(path_);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  Scratch(Scratch&&) = delete;
  Scratch& operator=(Scratch&&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace terrastat::test

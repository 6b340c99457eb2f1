#pragma once
// A test thread on a stack the test allocates itself, as the executive's task threads are.
// (Also the only way threads start under this machine's qemu-aarch64 7.2, where
// pthread_create with a glibc-allocated stack hangs; a caller-provided stack works.)
#include <pthread.h>
#include <sys/mman.h>

#include <cstddef>
#include <stdexcept>
#include <utility>

namespace terrastat::test {

template <typename F>
class TestThread {
 public:
  explicit TestThread(F fn, std::size_t stack_bytes = std::size_t{8} << 20U)
      : fn_(std::move(fn)), stack_bytes_(stack_bytes) {
    stack_ = mmap(nullptr, stack_bytes_, PROT_READ | PROT_WRITE,
                  MAP_PRIVATE | MAP_ANONYMOUS | MAP_STACK, -1, 0);
    if (stack_ == MAP_FAILED) {
      throw std::runtime_error("TestThread: mmap failed");
    }
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstack(&attr, stack_, stack_bytes_);
    const int err = pthread_create(&thread_, &attr, &TestThread::trampoline, this);
    pthread_attr_destroy(&attr);
    if (err != 0) {
      munmap(stack_, stack_bytes_);
      throw std::runtime_error("TestThread: pthread_create failed");
    }
  }
  TestThread(const TestThread&) = delete;
  TestThread& operator=(const TestThread&) = delete;
  TestThread(TestThread&&) = delete;
  TestThread& operator=(TestThread&&) = delete;
  ~TestThread() { join(); }

  void join() {
    if (!joined_) {
      pthread_join(thread_, nullptr);
      munmap(stack_, stack_bytes_);
      joined_ = true;
    }
  }

 private:
  static void* trampoline(void* self) {
    static_cast<TestThread*>(self)->fn_();
    return nullptr;
  }

  F fn_;
  pthread_t thread_{};
  void* stack_ = nullptr;
  std::size_t stack_bytes_ = 0;
  bool joined_ = false;
};

}  // namespace terrastat::test

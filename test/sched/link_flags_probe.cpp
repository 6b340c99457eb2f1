// A binary linked lazily and without RELRO on purpose: the negative control of the
// link-flag check (test/sched/CMakeLists.txt). It must not pass as hardened.
#include <cstdio>

int main() {
  std::puts("lazy");
  return 0;
}

#pragma once
// The one way the tools write a whole file they hold in memory (PNGs, reports, logs):
// atomic_write (file_ops.hpp) under the file's own folder — a temporary "<path>.tmp.<pid>"
// created exclusively, every byte written and checked, fsync, a rename over `path` only on
// success, then an fsync of the folder — so an existing file is replaced whole or not at
// all, nothing partial is left, and a destination that is not a regular file is refused.
// Returns an empty string on success, else the path, the failed call and the errno text.
// Thread role: a command's main thread; blocking, allocates (never a real-time path).
#include <cstdint>
#include <span>
#include <string>

namespace terrastat::hal {

std::string write_file_atomic(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace terrastat::hal

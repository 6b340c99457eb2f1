#pragma once
// PNG output of the renderers. The image is encoded in memory and written through
// hal::write_file_atomic, so an existing file is replaced whole or not at all and a failed
// or interrupted write (full disk, kill) leaves neither a partial image nor a temporary.
#include <cstdint>
#include <string>
#include <vector>

#include "tools/render/image.hpp"

namespace terrastat::render {

// 8-bit RGB PNG bytes of `image` into *out. Empty string on success, else what went wrong.
std::string encode_png(const Image& image, std::vector<std::uint8_t>* out);

// Writes an 8-bit RGB PNG to `path` atomically. Empty string on success, else the reason.
std::string write_png(const Image& image, const std::string& path);

}  // namespace terrastat::render

#pragma once
#include <string>

#include "tools/render/image.hpp"

namespace terrastat::render {

// Writes an 8-bit RGB PNG. Returns an empty string on success, else what went wrong.
std::string write_png(const Image& image, const std::string& path);

}  // namespace terrastat::render

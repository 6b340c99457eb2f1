#include "tools/render/png_writer.hpp"

#include <png.h>

#include <new>
#include <vector>

#include "hal/storage/write_file.hpp"

namespace terrastat::render {
namespace {

// libpng's write callback: appends to the vector. An allocation failure must not unwind
// through libpng's C frames: it is reported with png_error, which longjmps to encode_png.
void append(png_structp png, png_bytep data, png_size_t n) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  try {
    out->insert(out->end(), data, data + n);
  } catch (const std::bad_alloc&) {
    png_error(png, "out of memory");
  }
}

void no_flush(png_structp /*png*/) {}

}  // namespace

std::string encode_png(const Image& image, std::vector<std::uint8_t>* out) {
  out->clear();
  if (image.width <= 0 || image.height <= 0) {
    return "empty image";
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return "libpng initialisation failed";
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) {
    // libpng takes non-const row pointers but only reads them when writing.
    rows[static_cast<std::size_t>(y)] =
        const_cast<png_bytep>(reinterpret_cast<const png_byte*>(&image.at(0, y)));  // NOLINT
  }
  // libpng reports errors by longjmp; nothing with a destructor is created between here and
  // the calls below (rows and *out exist already), so the jump skips no cleanup.
  if (setjmp(png_jmpbuf(png)) != 0) {  // NOLINT(cert-err52-cpp)
    png_destroy_write_struct(&png, &info);
    out->clear();
    return "libpng failed encoding the image";
  }
  png_set_write_fn(png, out, &append, &no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return {};
}

std::string write_png(const Image& image, const std::string& path) {
  std::vector<std::uint8_t> bytes;
  if (std::string e = encode_png(image, &bytes); !e.empty()) {
    return e + " (" + path + ")";
  }
  return hal::write_file_atomic(path, bytes);
}

}  // namespace terrastat::render

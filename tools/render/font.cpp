#include "tools/render/font.hpp"

#include <array>
#include <cstdint>

namespace terrastat::render {
namespace {

struct Glyph {
  char c;
  std::array<std::uint8_t, kGlyphH> rows;  // bit 4 = leftmost column
};

constexpr std::array<Glyph, 16> kGlyphs = {{
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'e', {0x00, 0x00, 0x0E, 0x11, 0x1F, 0x10, 0x0E}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}},
    {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
}};

const Glyph* find(char c) {
  for (const auto& g : kGlyphs) {
    if (g.c == c) {
      return &g;
    }
  }
  return nullptr;
}

void plot(Image& img, int x, int y, Rgb colour) {
  if (x >= 0 && y >= 0 && x < img.width && y < img.height) {
    img.at(x, y) = colour;
  }
}

}  // namespace

int text_width(std::string_view text, int scale) {
  return static_cast<int>(text.size()) * (kGlyphW + 1) * scale;
}

void draw_text(Image& img, int x, int y, std::string_view text, Rgb colour, int scale) {
  for (const char c : text) {
    if (const Glyph* g = find(c)) {
      for (int r = 0; r < kGlyphH; ++r) {
        for (int col = 0; col < kGlyphW; ++col) {
          const auto bits = static_cast<unsigned>(g->rows[static_cast<std::size_t>(r)]);
          if (((bits >> static_cast<unsigned>(kGlyphW - 1 - col)) & 1U) == 0) {
            continue;
          }
          for (int dy = 0; dy < scale; ++dy) {
            for (int dx = 0; dx < scale; ++dx) {
              plot(img, x + col * scale + dx, y + r * scale + dy, colour);
            }
          }
        }
      }
    }
    x += (kGlyphW + 1) * scale;
  }
}

}  // namespace terrastat::render

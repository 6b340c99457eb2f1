#pragma once
// A 5x7 bitmap font for the labels of colour bars and scale bars (digits, '.', '-', '+',
// 'e', 'm', space): enough for numbers with units, with no font library.
#include <string_view>

#include "tools/render/image.hpp"

namespace terrastat::render {

inline constexpr int kGlyphW = 5;
inline constexpr int kGlyphH = 7;

// Draws text with its top-left corner at (x, y), each font pixel `scale` pixels wide.
// Characters outside the font draw as blanks. Clipped to the image.
void draw_text(Image& img, int x, int y, std::string_view text, Rgb colour, int scale = 1);
[[nodiscard]] int text_width(std::string_view text, int scale = 1);

}  // namespace terrastat::render

#pragma once
// A 5x7 bitmap font for titles, legends and the labels of colour bars and scale bars: printable
// ASCII letters, digits and the punctuation the labels use (font.cpp lists them), with no
// font library. Greek letters are spelt out ("sigma").
#include <string_view>

#include "tools/render/image.hpp"

namespace terrastat::render {

inline constexpr int kGlyphW = 5;
inline constexpr int kGlyphH = 7;

// Draws text with its top-left corner at (x, y), each font pixel `scale` pixels wide; each
// character advances (kGlyphW + 1) * scale pixels. Characters outside the font draw as
// blanks. Clipped to the image.
void draw_text(Image& img, int x, int y, std::string_view text, Rgb colour, int scale = 1);
[[nodiscard]] int text_width(std::string_view text, int scale = 1);

// Whether the font has the character, and whether its glyph inks column col, row row
// (0-based from the top-left): for tests that look for drawn text.
[[nodiscard]] bool has_glyph(char c);
[[nodiscard]] bool glyph_ink(char c, int col, int row);

}  // namespace terrastat::render

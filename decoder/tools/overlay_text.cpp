#include "overlay_text.h"

#include <algorithm>
#include <cctype>

namespace stereocast::view {
namespace {

constexpr int kGlyphWidth = 3, kGlyphHeight = 5;

// 3x5 glyphs, one row per 3-bit value (bit 2 = leftmost column).
struct Glyph {
  char c;
  unsigned char rows[kGlyphHeight];
};

constexpr Glyph kGlyphs[] = {
    {'0', {7, 5, 5, 5, 7}}, {'1', {2, 6, 2, 2, 7}}, {'2', {7, 1, 7, 4, 7}}, {'3', {7, 1, 7, 1, 7}},
    {'4', {5, 5, 7, 1, 1}}, {'5', {7, 4, 7, 1, 7}}, {'6', {7, 4, 7, 5, 7}}, {'7', {7, 1, 1, 1, 1}},
    {'8', {7, 5, 7, 5, 7}}, {'9', {7, 5, 7, 1, 7}}, {'.', {0, 0, 0, 0, 2}}, {'-', {0, 0, 7, 0, 0}},
    {':', {0, 2, 0, 2, 0}}, {'M', {5, 7, 7, 5, 5}}, {'S', {7, 4, 7, 1, 7}}, {'A', {2, 5, 7, 5, 5}},
    {'N', {5, 7, 7, 7, 5}}, {'G', {7, 4, 5, 5, 7}}, {'L', {4, 4, 4, 4, 7}}, {'Y', {5, 5, 2, 2, 2}},
    {'P', {7, 5, 7, 4, 4}}, {'H', {5, 5, 7, 5, 5}}, {'I', {7, 2, 2, 2, 7}}, {'D', {6, 5, 5, 5, 6}},
    {'E', {7, 4, 6, 4, 7}}, {'B', {6, 5, 6, 5, 6}}, {'T', {7, 2, 2, 2, 2}}, {'O', {7, 5, 5, 5, 7}},
    {'R', {6, 5, 6, 5, 5}}, {'C', {7, 4, 4, 4, 7}}, {'X', {5, 5, 2, 5, 5}}, {'Z', {7, 1, 2, 4, 7}},
};

const Glyph* find_glyph(char c) {
  const char upper = char(std::toupper(static_cast<unsigned char>(c)));
  for (const Glyph& g : kGlyphs)
    if (g.c == upper) return &g;
  return nullptr;
}

void fill_box(Image& image, int x0, int y0, int x1, int y1) {
  for (int y = std::max(0, y0); y < std::min(image.height(), y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width(), x1); ++x)
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = std::uint8_t(image.at(x, y, c) / 4);
}

}  // namespace

void draw_text(Image& image, int x, int y, std::string_view text, int scale) {
  const int advance = (kGlyphWidth + 1) * scale;
  fill_box(image, x - scale, y - scale, x + int(text.size()) * advance + scale,
           y + (kGlyphHeight + 1) * scale);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph* g = find_glyph(text[i]);
    if (!g) continue;
    for (int row = 0; row < kGlyphHeight; ++row)
      for (int col = 0; col < kGlyphWidth; ++col) {
        if (!(g->rows[row] >> (kGlyphWidth - 1 - col) & 1)) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int px = x + int(i) * advance + col * scale + dx, py = y + row * scale + dy;
            if (image.contains(px, py))
              for (int c = 0; c < 3; ++c) image.at(px, py, c) = 255;
          }
      }
  }
}

}  // namespace stereocast::view

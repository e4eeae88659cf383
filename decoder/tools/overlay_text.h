// A tiny bitmap font for the viewer's on-screen figures (digits, '.', ' ', 'm', 's', '-', ':'
// and capitals for layout names), drawn straight into an RGB image.
#pragma once

#include <string_view>

#include "stereocast/image.h"

namespace stereocast::view {

// Draws `text` with its top-left corner at (x, y), each font pixel `scale` image pixels,
// white on a dark box so it reads on any picture. Characters outside the font are blank.
void draw_text(Image& image, int x, int y, std::string_view text, int scale = 2);

}  // namespace stereocast::view

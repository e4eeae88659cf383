// Light-field displays (spec/quilt.md): the views a multi-view display takes, as one quilt
// image per access unit in Looking Glass order.
//
// A quilt of C x R tiles holds N = C·R views. View i sits in column i mod C and row i div C
// counted from the bottom (view 0 bottom-left, left to right, then upward). Its eye is the
// display's nominal eye moved along the screen's right axis ĥ by d·tan(θ_i), d the nominal
// distance and θ_i = cone·(i / (N − 1) − 1/2) (θ = 0 for a single view): the views span the
// view cone from its left edge (view 0) to its right edge (view N − 1), each the off-axis
// projection onto the display's screen at the display's resolution (Display::eye_view).
#pragma once

#include <algorithm>
#include <string_view>
#include <vector>

#include "stereocast/display.h"
#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast {

struct QuiltLayout {
  int columns = 1, rows = 1;
  double view_cone_deg = 40;
  int views() const { return columns * rows; }
};

inline constexpr int kMaxQuiltViews = 256;
// Wider cones put the outer eyes beyond any light-field display's field (tan θ grows without
// bound toward 90°).
inline constexpr double kMaxViewConeDeg = 120;

// From "COLSxROWS" and a cone in degrees. kInvalidArgument naming the problem: not two
// positive integers joined by 'x', more than kMaxQuiltViews views, a cone that is not finite
// or outside (0, kMaxViewConeDeg].
Result<QuiltLayout> parse_quilt_layout(std::string_view columns_x_rows, double view_cone_deg);

// kLimitExceeded when the quilt of `layout` at `display`'s resolution per tile has a side
// beyond limits::kMaxSide or more than limits::kMaxUnitSamples pixels.
Status check_quilt_size(const Display& display, const QuiltLayout& layout);

// The eye of every view, in view order (see above), in the tracker frame.
std::vector<Vec3> quilt_eyes(const Display& display, const QuiltLayout& layout);

// The top-left pixel of view i's tile in a quilt of tiles `tile_width` x `tile_height`.
struct TileOrigin {
  int x = 0, y = 0;
};
TileOrigin quilt_tile_origin(const QuiltLayout& layout, int view, int tile_width, int tile_height);

// Copies `tile` (a plane of the quilt's channels, tile-sized) into view i's place in `quilt`.
template <typename T>
void paste_tile(const Plane<T>& tile, const QuiltLayout& layout, int view, Plane<T>& quilt) {
  const TileOrigin at = quilt_tile_origin(layout, view, tile.width(), tile.height());
  const std::size_t row_values = static_cast<std::size_t>(tile.width()) * tile.channels();
  for (int y = 0; y < tile.height(); ++y)
    std::copy(tile.row(y), tile.row(y) + row_values,
              quilt.row(at.y + y) + static_cast<std::size_t>(at.x) * quilt.channels());
}

}  // namespace stereocast

// Filling unknown samples from the background side. A hole next to a depth edge is where
// the nearer surface hid the farther one (an occlusion, or a disocclusion when the view
// moves), so it belongs to the farther side: the smaller generalized disparity, which is
// also the smaller classic disparity. The same rule serves δ maps and disparity maps.
#include <algorithm>
#include <cmath>

#include "stereocast/encoder.h"

namespace stereocast {

namespace {

// Fills the unknown runs of one line of `count` samples `stride` apart; false if the line
// has no known sample (it is left as it is).
bool fill_line(float* line, int count, int stride) {
  const auto value = [&](int i) -> float& { return line[static_cast<std::ptrdiff_t>(i) * stride]; };
  int previous_known = -1;
  for (int i = 0; i <= count; ++i) {
    if (i < count && std::isnan(value(i))) continue;
    // [previous_known + 1, i) is an unknown run, bounded by previous_known and i.
    if (i - previous_known > 1) {
      if (previous_known < 0 && i == count) return false;
      float fill;
      if (previous_known < 0)
        fill = value(i);
      else if (i == count)
        fill = value(previous_known);
      else
        fill = std::min(value(previous_known), value(i));
      for (int j = previous_known + 1; j < i; ++j) value(j) = fill;
    }
    previous_known = i;
  }
  return true;
}

}  // namespace

bool fill_unknown_from_background(DeltaMap& delta) {
  const int w = delta.width(), h = delta.height();
  bool any_row_empty = false, any_row_known = false;
  for (int y = 0; y < h; ++y) {
    const bool known = fill_line(delta.row(y), w, 1);
    any_row_empty |= !known;
    any_row_known |= known;
  }
  if (!any_row_known) return false;
  // Rows with nothing known take the column-wise fill of the rows that have been filled.
  if (any_row_empty)
    for (int x = 0; x < w; ++x) fill_line(delta.data() + x, h, w);
  return true;
}

}  // namespace stereocast

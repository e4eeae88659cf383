#include "stereocast/quilt.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "stereocast/limits.h"

namespace stereocast {
namespace {

Status invalid(const std::string& message) { return Status(ErrorCode::kInvalidArgument, message); }

// A whole field of decimal digits, 1..kMaxQuiltViews.
bool parse_count(std::string_view text, int& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size() && out >= 1 &&
         out <= kMaxQuiltViews;
}

}  // namespace

Result<QuiltLayout> parse_quilt_layout(std::string_view text, double view_cone_deg) {
  const std::string quoted = "--quilt '" + std::string(text) + "'";
  const std::size_t x = text.find('x');
  QuiltLayout layout;
  if (x == std::string_view::npos || !parse_count(text.substr(0, x), layout.columns) ||
      !parse_count(text.substr(x + 1), layout.rows))
    return invalid(quoted + ": expected COLSxROWS, two whole numbers 1.." +
                   std::to_string(kMaxQuiltViews) + " (e.g. 5x9)");
  if (layout.views() > kMaxQuiltViews)
    return invalid(quoted + " holds " + std::to_string(layout.views()) + " views; at most " +
                   std::to_string(kMaxQuiltViews));
  if (!std::isfinite(view_cone_deg) || view_cone_deg <= 0 || view_cone_deg > kMaxViewConeDeg)
    return invalid("view cone " + std::to_string(view_cone_deg) +
                   " degrees: must be above 0 and at most " + std::to_string(int(kMaxViewConeDeg)) +
                   " (light-field displays span 35-50)");
  layout.view_cone_deg = view_cone_deg;
  return layout;
}

Status check_quilt_size(const Display& display, const QuiltLayout& layout) {
  const std::uint64_t width = std::uint64_t(layout.columns) * display.screen().width_px;
  const std::uint64_t height = std::uint64_t(layout.rows) * display.screen().height_px;
  if (width > limits::kMaxSide || height > limits::kMaxSide ||
      width * height > limits::kMaxUnitSamples)
    return Status(ErrorCode::kLimitExceeded,
                  "a " + std::to_string(layout.columns) + "x" + std::to_string(layout.rows) +
                      " quilt of " + std::to_string(display.screen().width_px) + "x" +
                      std::to_string(display.screen().height_px) + " views is " +
                      std::to_string(width) + "x" + std::to_string(height) + " pixels, beyond " +
                      std::to_string(limits::kMaxSide) + " a side or 2^26 pixels");
  return Status::Ok();
}

std::vector<Vec3> quilt_eyes(const Display& display, const QuiltLayout& layout) {
  const int n = layout.views();
  const double cone = layout.view_cone_deg * std::numbers::pi / 180;
  const double d = display.viewer().nominal_distance_m;
  std::vector<Vec3> eyes;
  for (int i = 0; i < n; ++i) {
    const double theta = n == 1 ? 0.0 : cone * (double(i) / (n - 1) - 0.5);
    eyes.push_back(display.nominal_eye() + (d * std::tan(theta)) * display.screen().right);
  }
  return eyes;
}

TileOrigin quilt_tile_origin(const QuiltLayout& layout, int view, int tile_width, int tile_height) {
  const int column = view % layout.columns, row_from_bottom = view / layout.columns;
  return {column * tile_width, (layout.rows - 1 - row_from_bottom) * tile_height};
}

}  // namespace stereocast

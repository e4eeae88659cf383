// The rendering conformance point (spec/conformance.md, "Rendering"): which streams and
// poses have reference renders, and the bound a renderer must meet against them.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "stereocast/camera.h"
#include "stereocast/image.h"

namespace stereocast::conformance {

struct RenderCase {
  std::string stream;  // in tests/conformance
  std::string name;    // base name of the reference files in tests/conformance/render
  Vec3 offset;         // C' = C + offset, P' = P (view 0 of unit 0)
};

inline std::vector<RenderCase> render_cases() {
  std::vector<RenderCase> out;
  const std::array<Vec3, 3> poses{Vec3{0.05, 0, 0}, Vec3{-0.04, 0.02, 0}, Vec3{0.02, 0, -0.1}};
  for (const char* s : {"v01_one_view", "v02_two_views", "v03_units_header_repeat"})
    for (std::size_t p = 0; p < poses.size(); ++p)
      out.push_back(
          {std::string(s) + ".scast", std::string(s) + "_pose" + std::to_string(p), poses[p]});
  return out;
}

// How a render compares with the reference: PSNR over the pixels both cover, the share of
// those pixels with a channel off by more than 32, and the share of all pixels covered by
// exactly one of the two.
struct RenderComparison {
  double psnr_db = 0, large_error_fraction = 0, coverage_difference = 0;
  bool conforms() const {
    return psnr_db >= 35.0 && large_error_fraction <= 0.01 && coverage_difference <= 0.01;
  }
};

inline RenderComparison compare_render(const Image& colour, const Mask& covered,
                                       const Image& ref_colour, const Mask& ref_covered) {
  RenderComparison c;
  double sq = 0;
  std::size_t both = 0, one = 0, large = 0;
  for (int y = 0; y < colour.height(); ++y)
    for (int x = 0; x < colour.width(); ++x) {
      const bool a = covered.at(x, y) != 0, b = ref_covered.at(x, y) != 0;
      if (a != b) ++one;
      if (!(a && b)) continue;
      ++both;
      int worst = 0;
      for (int k = 0; k < 3; ++k) {
        const int d = int(colour.at(x, y, k)) - int(ref_colour.at(x, y, k));
        sq += double(d) * d;
        worst = std::max(worst, std::abs(d));
      }
      large += worst > 32;
    }
  const double mse = both ? sq / (3.0 * double(both)) : 0;
  c.psnr_db = mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99.0;
  c.large_error_fraction = both ? double(large) / double(both) : 0;
  c.coverage_difference = double(one) / (double(colour.width()) * colour.height());
  return c;
}

}  // namespace stereocast::conformance

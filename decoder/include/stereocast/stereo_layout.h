// How a stereo pair is put into output frames.
#pragma once

#include <optional>
#include <string_view>

#include "stereocast/image.h"

namespace stereocast {

enum class StereoLayout {
  kSeparate,    // two images, one per eye
  kTopBottom,   // one image 2H tall, left eye above right (the paper's layout)
  kSideBySide,  // one image 2W wide, left eye on the left, both at full resolution
  kAnaglyph,    // one red-cyan image (Dubois' least-squares matrices, in linear light)
};

std::optional<StereoLayout> parse_stereo_layout(std::string_view name);  // "top-bottom", ...
std::string_view stereo_layout_name(StereoLayout layout);

// The combined frame of a pair of equal-sized RGB images, for every layout but kSeparate
// (asserted). Sizes must match (asserted: the receiver renders both eyes at the screen's size).
Image compose_stereo(const Image& left, const Image& right, StereoLayout layout);

// Red-cyan anaglyph after E. Dubois (2001): each output pixel is M_left·l + M_right·r in
// linear RGB, clipped to [0, 1], with l and r the eyes' linearised sRGB colours.
Image dubois_anaglyph(const Image& left, const Image& right);

}  // namespace stereocast

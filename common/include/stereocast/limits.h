// The one set of size limits every part of stereocast checks before allocating pixels
// (spec/bitstream.md §11). The encoder refuses inputs beyond them, so it never writes a stream
// its own decoder would refuse; files (rigs, displays, images) are held to the same numbers.
#pragma once

#include <cstdint>

namespace stereocast::limits {

// Width or height of any view, image or display, in pixels.
inline constexpr int kMaxSide = 16384;
// Reference views in one access unit.
inline constexpr int kMaxViews = 16;
// The decoded-size budget: Σ width·height over the views of one unit. 2²⁶ samples is two 8K
// UHD views (7680x4320) or sixteen 2048x2048 ones; decoded, a unit then needs about 0.6 GB
// (three bytes of colour, four of δ and a mask byte per sample).
inline constexpr std::uint64_t kMaxUnitSamples = std::uint64_t{1} << 26;

// True when a w x h plane is within kMaxSide on both sides (and not empty).
constexpr bool side_ok(std::int64_t width, std::int64_t height) {
  return width >= 1 && height >= 1 && width <= kMaxSide && height <= kMaxSide;
}

}  // namespace stereocast::limits

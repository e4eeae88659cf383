// Between the receiver's planes (8-bit RGB texture, float δ with unknown samples) and the
// pictures the video profile codes (spec §13.4-13.6). The way back (picture to plane) is
// normative and in integer arithmetic, so that every decoder gets the same RGB and δ; the way
// there is the writer's choice.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "hevc.h"
#include "stereocast/image.h"
#include "syntax.h"

namespace stereocast::bitstream_internal {

// The writer's colour conversion: BT.709, limited range, chroma left-sited (filter [1 2 1]
// horizontally, rows averaged in pairs); odd sizes pad by repeating the last column or row.
VideoPicture texture_to_picture(const Image& texture);
// spec §13.5: chroma upsampled to the luma grid, BT.709 limited range to RGB, the picture
// cropped to `texture`'s size (which the caller allocated).
void picture_to_texture(const VideoPicture& picture, Image& texture);

// The writer's δ mapping for one random-access period of a view: offset = min δ over the
// period's known samples, step = range / 1023 (spec §13.6). Every sample unknown: 0 and 1.
DeltaPlaneHeader choose_video_delta_mapping(std::span<const DeltaMap* const> period);
// δ to 10-bit codes; unknown samples take the code of the nearest known sample before them in
// the row (or above), which costs the coder almost nothing.
VideoPicture delta_to_picture(const DeltaMap& delta, const DeltaPlaneHeader& mapping);
// The unknown mask as one zstd frame of ⌈N/8⌉ bytes, bit order of spec §7.1.
std::vector<std::uint8_t> encode_unknown_mask(const DeltaMap& delta, int level);
// spec §13.6: δ of each code by the rule of §7.2, NaN where the mask says unknown. `delta` has
// the view's size; the mask was checked to declare ⌈N/8⌉ bytes.
ParseStatus picture_to_delta(const VideoPicture& picture, std::span<const std::uint8_t> mask,
                             const DeltaPlaneHeader& mapping, DeltaMap& delta,
                             std::uint64_t& unknown_samples);

// A picture's samples in the layout of spec §9.1 (what conformance hashes): the planes one after
// another (Y, then Cb and Cr), rows top to bottom; one byte a sample at 8 bits, else two,
// little-endian.
std::vector<std::uint8_t> picture_bytes(const VideoPicture& picture);

}  // namespace stereocast::bitstream_internal

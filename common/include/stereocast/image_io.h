// Image files through OpenImageIO: PNG, JPEG, EXR, TIFF, PNM and whatever else it reads.
#pragma once

#include <string>

#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast {

// Every reader below first checks that `path` is a regular file (kIoError naming it otherwise)
// and reads only the header before allocating: sides beyond limits::kMaxSide or more samples
// than limits::kMaxUnitSamples are kLimitExceeded. A file that opens but does not decode
// whole (a truncated PNG or JPEG: a JPEG must have its end-of-image marker) is
// kUnsupportedFormat.

// What an image file's header says, without decoding pixels.
struct ImageFileInfo {
  int width = 0, height = 0, channels = 0;
  bool has_alpha = false;
  int bits_per_sample = 8;
  bool floating_point = false;
};
Result<ImageFileInfo> probe_image(const std::string& path);

// Reads any image as 8-bit RGB: grey is replicated, wider types rescaled, alpha dropped
// without being multiplied into the colour (a transparent pixel keeps its colour).
Result<Image> read_image(const std::string& path);
// How an image is written. `fast`: a PNG at zlib level 3 rather than the default 6, for the
// frames a decoder writes one after another (3840x1080 stereo frames: writing took a third
// less time, the files a tenth more space); other formats ignore it.
struct ImageWriteOptions {
  bool fast = false;
};
// Writes an 8-bit image (1, 3 or 4 channels); the format follows the file extension.
Status write_image(const std::string& path, const Image& image,
                   const ImageWriteOptions& options = {});

// Reads a generalized-disparity map: the first channel of a float image (any name, any
// number of channels; a channel named "delta" is preferred when there are several).
Result<DeltaMap> read_delta(const std::string& path);
// Writes a δ map as a float EXR with one channel named "delta" (NaN = unknown).
Status write_delta(const std::string& path, const DeltaMap& delta);

// Reads the first channel of any image as float, without rescaling integer values (a
// 16-bit PNG value of 1000 reads as 1000.0f): for disparity and depth maps.
Result<Plane<float>> read_scalar_map(const std::string& path);

}  // namespace stereocast

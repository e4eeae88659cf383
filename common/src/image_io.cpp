#include "stereocast/image_io.h"

#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace stereocast {
namespace {

namespace oiio = OIIO;

// Image sizes we accept from files: far beyond any display, small enough that
// width * height * channels * 4 bytes cannot overflow.
constexpr int kMaxDimension = 1 << 15;

Result<std::unique_ptr<oiio::ImageInput>> open_input(const std::string& path) {
  auto in = oiio::ImageInput::open(path);
  if (!in) {
    return Status(ErrorCode::kIoError, "cannot read image '" + path + "': " + oiio::geterror());
  }
  const oiio::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.width > kMaxDimension ||
      spec.height > kMaxDimension || spec.nchannels <= 0 || spec.nchannels > 64) {
    return Status(ErrorCode::kUnsupportedFormat,
                  "image '" + path + "' has an unsupported size " + std::to_string(spec.width) +
                      "x" + std::to_string(spec.height) + "x" + std::to_string(spec.nchannels));
  }
  return in;
}

Status read_error(const std::string& path, oiio::ImageInput& in) {
  return Status(ErrorCode::kIoError, "cannot decode image '" + path + "': " + in.geterror());
}

template <typename T>
Status write_plane(const std::string& path, const Plane<T>& plane, oiio::TypeDesc type,
                   const std::vector<std::string>& channel_names) {
  auto out = oiio::ImageOutput::create(path);
  if (!out) {
    return Status(ErrorCode::kIoError,
                  "cannot write '" + path + "' (unknown extension?): " + oiio::geterror());
  }
  oiio::ImageSpec spec(plane.width(), plane.height(), plane.channels(), type);
  if (!channel_names.empty()) spec.channelnames = channel_names;
  if (!out->open(path, spec) || !out->write_image(type, plane.data()) || !out->close()) {
    return Status(ErrorCode::kIoError, "cannot write '" + path + "': " + out->geterror());
  }
  return Status::Ok();
}

}  // namespace

Result<Image> read_image(const std::string& path) {
  auto opened = open_input(path);
  if (!opened.ok()) return opened.status();
  oiio::ImageInput& in = **opened;
  const oiio::ImageSpec spec = in.spec();
  const int nch = spec.nchannels;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(spec.width) * spec.height * nch);
  if (!in.read_image(0, 0, 0, nch, oiio::TypeDesc::UINT8, pixels.data()))
    return read_error(path, in);
  Image rgb(spec.width, spec.height, 3);
  const std::size_t n = static_cast<std::size_t>(spec.width) * spec.height;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      // Grey and grey+alpha images replicate their first channel.
      const int src = nch >= 3 ? c : 0;
      rgb.data()[i * 3 + c] = pixels[i * nch + src];
    }
  }
  return rgb;
}

Status write_image(const std::string& path, const Image& image) {
  return write_plane(path, image, oiio::TypeDesc::UINT8, {});
}

Result<DeltaMap> read_delta(const std::string& path) {
  auto opened = open_input(path);
  if (!opened.ok()) return opened.status();
  oiio::ImageInput& in = **opened;
  const oiio::ImageSpec spec = in.spec();
  if (!spec.format.is_floating_point()) {
    return Status(ErrorCode::kUnsupportedFormat,
                  "delta map '" + path + "' is not a floating-point image (got " +
                      std::string(spec.format.c_str()) + "); write δ as float EXR or PFM");
  }
  int channel = 0;
  for (int c = 0; c < spec.nchannels; ++c)
    if (spec.channel_name(c) == "delta") channel = c;
  DeltaMap delta(spec.width, spec.height);
  if (!in.read_image(0, 0, channel, channel + 1, oiio::TypeDesc::FLOAT, delta.data()))
    return read_error(path, in);
  return delta;
}

Status write_delta(const std::string& path, const DeltaMap& delta) {
  if (delta.channels() != 1)
    return Status(ErrorCode::kInvalidArgument, "a delta map has exactly one channel");
  return write_plane(path, delta, oiio::TypeDesc::FLOAT, {"delta"});
}

Result<Plane<float>> read_scalar_map(const std::string& path) {
  auto opened = open_input(path);
  if (!opened.ok()) return opened.status();
  oiio::ImageInput& in = **opened;
  const oiio::ImageSpec spec = in.spec();
  Plane<float> out(spec.width, spec.height);
  const std::size_t n = out.size();
  const oiio::TypeDesc native = spec.format;
  if (native.is_floating_point()) {
    if (!in.read_image(0, 0, 0, 1, oiio::TypeDesc::FLOAT, out.data())) return read_error(path, in);
    return out;
  }
  // Integer maps keep their raw values: read them in their own type, then widen.
  if (native == oiio::TypeDesc::UINT8) {
    std::vector<std::uint8_t> raw(n);
    if (!in.read_image(0, 0, 0, 1, native, raw.data())) return read_error(path, in);
    for (std::size_t i = 0; i < n; ++i) out.data()[i] = raw[i];
  } else if (native == oiio::TypeDesc::UINT16) {
    std::vector<std::uint16_t> raw(n);
    if (!in.read_image(0, 0, 0, 1, native, raw.data())) return read_error(path, in);
    for (std::size_t i = 0; i < n; ++i) out.data()[i] = raw[i];
  } else {
    return Status(ErrorCode::kUnsupportedFormat, "map '" + path + "' has sample type " +
                                                     std::string(native.c_str()) +
                                                     "; use float, 8-bit or 16-bit");
  }
  return out;
}

}  // namespace stereocast

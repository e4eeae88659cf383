#include "stereocast/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include "image_structure.h"
#include "stereocast/input_file.h"
#include "stereocast/limits.h"

namespace stereocast {
namespace {

namespace oiio = OIIO;

// The header's size, checked against the limits every part shares (limits.h) before a pixel
// is allocated: a 70-byte PNG may declare 20000x20000.
Status check_header(const std::string& path, const oiio::ImageSpec& spec) {
  const std::string size = std::to_string(spec.width) + "x" + std::to_string(spec.height);
  if (!limits::side_ok(spec.width, spec.height))
    return Status(ErrorCode::kLimitExceeded, "image '" + path + "' is " + size +
                                                 "; sides must be 1.." +
                                                 std::to_string(limits::kMaxSide));
  if (std::uint64_t(spec.width) * std::uint64_t(spec.height) > limits::kMaxUnitSamples)
    return Status(ErrorCode::kLimitExceeded,
                  "image '" + path + "' is " + size + ", more than the " +
                      std::to_string(limits::kMaxUnitSamples) + " samples a unit may decode to");
  if (spec.nchannels <= 0 || spec.nchannels > 64 || spec.depth > 1)
    return Status(ErrorCode::kUnsupportedFormat,
                  "image '" + path + "' has an unsupported layout (" +
                      std::to_string(spec.nchannels) + " channels, depth " +
                      std::to_string(spec.depth) + ")");
  return Status::Ok();
}

// The file's structure where its decoder would paper over damage (image_structure.h).
Status check_structure(const std::string& path, std::string_view format) {
  if (format != "jpeg" && format != "png") return Status::Ok();
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  return format == "jpeg" ? common_internal::check_jpeg_markers(bytes, path)
                          : common_internal::check_png_chunks(bytes, path);
}

// Opens `path` for reading its header: a regular file (not a directory, device or pipe) whose
// size is within the limits. Colour is read unassociated: a PNG's alpha is not multiplied in.
Result<std::unique_ptr<oiio::ImageInput>> open_input(const std::string& path) {
  STEREOCAST_RETURN_IF_ERROR(check_regular_file(path, "image"));
  oiio::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = oiio::ImageInput::open(path, &config);
  if (!in) {
    return Status(ErrorCode::kIoError, "cannot read image '" + path + "': " + oiio::geterror());
  }
  STEREOCAST_RETURN_IF_ERROR(check_header(path, in->spec()));
  STEREOCAST_RETURN_IF_ERROR(check_structure(path, in->format_name()));
  return in;
}

Status read_error(const std::string& path, oiio::ImageInput& in) {
  return Status(ErrorCode::kUnsupportedFormat,
                "cannot decode image '" + path + "': " + in.geterror());
}

// Writes `bytes` to `path`, every step checked (a full disk fails the write or the close).
Status write_file(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return Status(ErrorCode::kIoError, "cannot write '" + path + "': cannot open it");
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed)
    return Status(ErrorCode::kIoError, "cannot write '" + path + "' (disk full?)");
  return Status::Ok();
}

// OpenImageIO's writers do not all check their own writes (a PNG to a full disk "succeeds"),
// so the file is encoded in memory and written here, where every write is checked. Formats
// that cannot encode to memory are written directly and their size checked after.
template <typename T>
Status write_plane(const std::string& path, const Plane<T>& plane, oiio::TypeDesc type,
                   const std::vector<std::string>& channel_names, int png_level = 6) {
  auto out = oiio::ImageOutput::create(path);
  if (!out) {
    return Status(ErrorCode::kIoError,
                  "cannot write '" + path + "' (unknown extension?): " + oiio::geterror());
  }
  oiio::ImageSpec spec(plane.width(), plane.height(), plane.channels(), type);
  if (!channel_names.empty()) spec.channelnames = channel_names;
  spec.attribute("oiio:UnassociatedAlpha", 1);  // a 4th channel is stored as given
  spec.attribute("png:compressionLevel", png_level);
  std::vector<unsigned char> encoded;
  oiio::Filesystem::IOVecOutput memory(encoded);
  const bool in_memory = out->supports("ioproxy") != 0;
  if (in_memory) out->set_ioproxy(&memory);
  if (!out->open(path, spec) || !out->write_image(type, plane.data()) || !out->close()) {
    return Status(ErrorCode::kIoError, "cannot write '" + path + "': " + out->geterror());
  }
  if (in_memory) return write_file(path, encoded);
  std::error_code error;
  if (std::filesystem::file_size(path, error) == 0 || error)
    return Status(ErrorCode::kIoError, "cannot write '" + path + "' (disk full?)");
  return Status::Ok();
}

}  // namespace

Result<ImageFileInfo> probe_image(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(const auto in, open_input(path));
  const oiio::ImageSpec& spec = in->spec();
  return ImageFileInfo{spec.width,
                       spec.height,
                       spec.nchannels,
                       spec.alpha_channel >= 0,
                       int(spec.format.size()) * 8,
                       spec.format.is_floating_point()};
}

Result<Image> read_image(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(const auto opened, open_input(path));
  oiio::ImageInput& in = *opened;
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

Status write_image(const std::string& path, const Image& image, const ImageWriteOptions& options) {
  return write_plane(path, image, oiio::TypeDesc::UINT8, {}, options.fast ? 3 : 6);
}

Result<DeltaMap> read_delta(const std::string& path) {
  STEREOCAST_ASSIGN_OR_RETURN(const auto opened, open_input(path));
  oiio::ImageInput& in = *opened;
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
  STEREOCAST_ASSIGN_OR_RETURN(const auto opened, open_input(path));
  oiio::ImageInput& in = *opened;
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

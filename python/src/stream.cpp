// encode (the encoder and the stream writer) and read_stream (the whole-stream reader).
#include <pybind11/stl.h>

#include <optional>

#include "arrays.h"
#include "bindings.h"
#include "stereocast/bitstream.h"
#include "stereocast/encoder.h"
#include "stereocast/occlusion_layer.h"
#include "stream_objects.h"

namespace stereocast::python {
namespace {

FeatureKind feature_kind(const std::string& name) {
  if (const std::optional<FeatureKind> kind = parse_feature_kind(name)) return *kind;
  throw py::value_error("features must be 'sift', 'orb' or 'akaze', not '" + name + "'");
}

StreamOptions stream_options(const std::string& texture, int jpeg_quality) {
  StreamOptions options;
  if (texture == "jpeg")
    options.texture = TextureCoding::kJpeg;
  else if (texture != "lossless")
    throw py::value_error("texture must be 'lossless' or 'jpeg', not '" + texture + "'");
  options.jpeg_quality = jpeg_quality;  // the writer checks its range
  return options;
}

// The cameras of an encode: the rig's first two (left, right), or the tools' default
// rectified pair for the left image's size.
std::pair<RigCamera, RigCamera> encode_cameras(const py::object& rig, int width, int height,
                                               bool pair) {
  if (rig.is_none())
    return {default_left_camera(width, height), default_right_camera(width, height)};
  std::vector<RigCamera> cameras = rig_from_argument(rig);
  if (cameras.size() < (pair ? 2u : 1u))
    throw Error(
        Status(ErrorCode::kInvalidArgument, "the rig has " + std::to_string(cameras.size()) +
                                                " camera(s); a pair needs two (left, right)"));
  RigCamera right = cameras.size() > 1 ? cameras[1] : cameras[0];
  return {cameras[0], right};
}

py::bytes encode(const U8Array& left, const std::optional<U8Array>& right, const py::object& rig,
                 const std::optional<F32Array>& delta_left,
                 const std::optional<F32Array>& delta_right, const std::string& texture,
                 int jpeg_quality, const std::string& features, int threads, std::int64_t timestamp,
                 const std::optional<std::string>& occlusion_layer) {
  if (occlusion_layer && *occlusion_layer != "seen" && *occlusion_layer != "inpainted")
    throw py::value_error("occlusion_layer must be None, 'seen' or 'inpainted', not '" +
                          *occlusion_layer + "'");
  Image left_image = image_from_array(left, "left");
  auto [left_camera, right_camera] =
      encode_cameras(rig, left_image.width(), left_image.height(), right.has_value());
  ViewInput left_view{left_camera, std::move(left_image), std::nullopt};
  if (delta_left) left_view.known_delta = delta_from_array(*delta_left, "delta_left");
  std::optional<ViewInput> right_view;
  if (right) {
    right_view = ViewInput{right_camera, image_from_array(*right, "right"), std::nullopt};
    if (delta_right) right_view->known_delta = delta_from_array(*delta_right, "delta_right");
  } else if (delta_right) {
    throw py::value_error("delta_right given without a right image");
  }
  EncoderOptions options;
  options.features = feature_kind(features);
  options.threads = threads;
  const StreamOptions coding = stream_options(texture, jpeg_quality);
  std::vector<std::uint8_t> bytes;
  {
    py::gil_scoped_release unlocked;
    AccessUnit unit;
    unit.timestamp = timestamp;
    unit.views = take(encode_frame(left_view, right_view, options));
    if (occlusion_layer) {
      OcclusionLayerOptions layers;
      layers.inpaint = *occlusion_layer == "inpainted";
      check(add_occlusion_layers(unit, layers));
    }
    StreamWriter writer(coding);
    check(writer.add(unit));
    bytes = writer.finish();
  }
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

Stream read_whole_stream(const py::bytes& data) {
  const std::string_view bytes = data;
  DecodedStream decoded = take(read_stream(
      {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()}, ReadLimits{}));
  const TimeBase base = decoded.header ? decoded.header->time_base : TimeBase{};
  Stream out;
  for (AccessUnit& unit : decoded.units) {
    StreamUnit u{unit.index, unit.timestamp, base.seconds(unit.timestamp), {}, py::none()};
    for (const ReferenceView& v : unit.views)
      u.views.push_back(make_reference_view(v.name, v.view, v.texture, v.delta,
                                            v.occlusion ? &v.occlusion->colour : nullptr,
                                            v.occlusion ? &v.occlusion->delta : nullptr));
    if (unit.placement) u.placement = placement_object(*unit.placement);
    out.units.push_back(std::move(u));
  }
  for (const StreamError& e : decoded.errors) out.errors.push_back(error_object(e));
  return out;
}

}  // namespace

void bind_stream(py::module_& m) {
  bind_stream_objects(m);
  m.def("encode", &encode, py::arg("left"), py::arg("right") = py::none(), py::kw_only(),
        py::arg("rig") = py::none(), py::arg("delta_left") = py::none(),
        py::arg("delta_right") = py::none(), py::arg("texture") = "lossless",
        py::arg("jpeg_quality") = 90, py::arg("features") = "sift", py::arg("threads") = 0,
        py::arg("timestamp") = 0, py::arg("occlusion_layer") = py::none(),
        "Encodes one frame into a stream of one access unit (bytes). left, right: HxWx3 uint8; "
        "rig: a rig file's path or JSON text (spec/rig.md; cameras 0 and 1), default the "
        "rectified pair f = width, centres 1 apart; delta_left/right: known δ (HxW float32, NaN "
        "unknown), used instead of an estimate; a lone left view needs delta_left. texture: "
        "'lossless' or 'jpeg' (jpeg_quality 1..100); threads 0 = all; occlusion_layer: None, "
        "'seen' or 'inpainted', each view's occlusion layer (spec/bitstream.md §8.2), as "
        "stereocast-enc --occlusion-layer.");
  m.def("read_stream", &read_whole_stream, py::arg("data"),
        "Reads a whole stream (bytes): every intact unit, and an error for each damaged part. "
        "Raises stereocast.Error when no unit can be decoded.");
}

}  // namespace stereocast::python

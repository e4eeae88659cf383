// Decoder: the library's Decoder, stream bytes or a file in, the views of cameras and the eyes
// of a tracked head out.
#include "stereocast/decoder.h"

#include <pybind11/stl.h>

#include <optional>

#include "arrays.h"
#include "bindings.h"
#include "stream_objects.h"

namespace stereocast::python {
namespace {

// `colour` unset: the configuration's own (bicubic read-back; forward colours with real_time),
// as stereocast-dec's --colour.
DecoderOptions decoder_options(int threads, bool real_time, const std::string& reconstruction,
                               const std::optional<std::string>& colour, bool compensate_exposure) {
  if (threads < 1 || threads > 256) throw py::value_error("threads must be 1..256");
  DecoderOptions d;
  d.threads = threads;
  d.compensate_exposure = compensate_exposure;
  const std::optional<Reconstruction> method = parse_reconstruction(reconstruction);
  if (!method) throw py::value_error("reconstruction must be 'facets', 'splats' or 'points'");
  d.synthesis.warp.reconstruction = *method;
  if (real_time) d.synthesis = real_time_synthesis();
  if (!colour) return d;
  const std::optional<ColourFetch> fetch = parse_colour_fetch(*colour);
  if (!fetch) throw py::value_error("colour must be 'bicubic', 'bilinear' or 'forward'");
  d.synthesis.fetch = *fetch;
  return d;
}

// The Python object: the library's Decoder, and whether a display was set.
class PyDecoder {
 public:
  explicit PyDecoder(DecoderOptions options) : decoder_(options) {}

  void push(const py::bytes& data) {
    const std::string_view bytes = data;
    decoder_.push({reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()});
  }
  void read_file(const std::string& path) { decoder_.read_from(take(StreamFile::open(path))); }
  void close() { decoder_.close(); }
  bool next_unit() {
    py::gil_scoped_release unlocked;
    return take(decoder_.next_unit());
  }
  bool advance_to(double seconds) {
    py::gil_scoped_release unlocked;
    return take(decoder_.advance_to(seconds));
  }
  bool done() const { return decoder_.done(); }
  std::vector<PyStreamError> take_errors() {
    std::vector<PyStreamError> out;
    for (const StreamError& e : decoder_.take_errors()) out.push_back(error_object(e));
    return out;
  }

  const UnitReferences& unit() const {
    require_unit();
    return decoder_.unit();
  }
  std::uint64_t unit_position() const { return require_unit(), decoder_.unit_position(); }
  double unit_seconds() const { return require_unit(), decoder_.unit_seconds(); }
  // The current unit's references as the decoder holds them (textures exposure-corrected).
  std::vector<PyReferenceView> references() const {
    const UnitReferences& u = unit();
    std::vector<PyReferenceView> out;
    for (std::size_t i = 0; i < u.references.size(); ++i) {
      const Reference& r = u.references[i];
      const Reference* layer = r.occlusion_layer();
      out.push_back(make_reference_view(u.names[i], r.view(), r.colour(), r.delta(),
                                        layer ? &layer->colour() : nullptr,
                                        layer ? &layer->delta() : nullptr));
    }
    return out;
  }

  WarpedImage render_one(const View& view) {
    require_unit();
    WarpedImage image[1];
    py::gil_scoped_release unlocked;
    decoder_.render({&view, 1}, image);
    return std::move(image[0]);
  }

  void set_display(const py::object& display) {
    decoder_.set_display(display_from_argument(display));
    has_display_ = true;
  }
  py::tuple render_eyes(const F64Array& position, const std::optional<F64Array>& rotation) {
    require_unit();
    if (!has_display_)
      throw Error(Status(ErrorCode::kInvalidArgument, "render_eyes needs set_display first"));
    const Vec3 p = vec3_from_array(position, "position");
    const Mat3 R = rotation ? mat3_from_array(*rotation, "rotation") : Mat3::identity();
    // Through pose_from_matrix, so that a pose gets the checks a track file's poses get.
    const Pose pose =
        take(pose_from_matrix({R(0, 0), R(0, 1), R(0, 2), p.x, R(1, 0), R(1, 1), R(1, 2), p.y,
                               R(2, 0), R(2, 1), R(2, 2), p.z, 0, 0, 0, 1}));
    std::vector<StereoFrame> frame(1);
    std::vector<Status> rendered;
    {
      py::gil_scoped_release unlocked;
      rendered = decoder_.render_eyes({&pose, 1}, frame);
    }
    check(rendered[0]);
    return py::make_tuple(array_from_image(frame[0].left.colour),
                          array_from_image(frame[0].right.colour));
  }

 private:
  void require_unit() const {
    if (!decoder_.has_unit())
      throw Error(Status(ErrorCode::kInvalidArgument, "no current unit: call next_unit() first"));
  }
  Decoder decoder_;
  bool has_display_ = false;
};

View view_from_uvo(const F64Array& C, const F64Array& U, const F64Array& V, const F64Array& O,
                   int width, int height) {
  return take(View::from_uvo(vec3_from_array(C, "C"), vec3_from_array(U, "U"),
                             vec3_from_array(V, "V"), vec3_from_array(O, "O"), width, height));
}

}  // namespace

void bind_decoder(py::module_& m) {
  py::class_<PyDecoder>(m, "Decoder",
                        "The receiver: push stream bytes (or read a file), take units with "
                        "next_unit(), render the views of cameras and the eyes of a head.")
      .def(py::init([](int threads, bool real_time, const std::string& reconstruction,
                       const std::optional<std::string>& colour, bool compensate_exposure) {
             return PyDecoder(
                 decoder_options(threads, real_time, reconstruction, colour, compensate_exposure));
           }),
           py::kw_only(), py::arg("threads") = 1, py::arg("real_time") = false,
           py::arg("reconstruction") = "facets", py::arg("colour") = py::none(),
           py::arg("compensate_exposure") = true,
           "The defaults are stereocast-dec's: facets, bicubic colours, exposure compensated; "
           "colour (bicubic, bilinear, forward) also applies with real_time, whose own is "
           "forward.")
      .def("push", &PyDecoder::push, py::arg("data"), "Appends stream bytes")
      .def("close", &PyDecoder::close, "Ends pushed input")
      .def("read_file", &PyDecoder::read_file, py::arg("path"),
           "Reads units from a stream file as they are needed")
      .def("next_unit", &PyDecoder::next_unit,
           "Makes the next decodable unit current; False when there is none (yet)")
      .def("advance_to", &PyDecoder::advance_to, py::arg("seconds"),
           "Makes current the unit a sample at `seconds` sees")
      .def_property_readonly("done", &PyDecoder::done)
      .def("take_errors", &PyDecoder::take_errors, "The damage met since the last call")
      .def_property_readonly("unit_position", &PyDecoder::unit_position)
      .def_property_readonly("unit_seconds", &PyDecoder::unit_seconds)
      .def_property_readonly("references", &PyDecoder::references)
      .def(
          "render",
          [](PyDecoder& d, const View& view) {
            return array_from_image(d.render_one(view).colour);
          },
          py::arg("view"), "The view of a camera (scene frame) as HxWx3 uint8")
      .def(
          "render",
          [](PyDecoder& d, const F64Array& C, const F64Array& U, const F64Array& V,
             const F64Array& O, int width, int height) {
            return array_from_image(d.render_one(view_from_uvo(C, U, V, O, width, height)).colour);
          },
          py::arg("C"), py::arg("U"), py::arg("V"), py::arg("O"), py::arg("width"),
          py::arg("height"))
      .def(
          "render_layers",
          [](PyDecoder& d, const View& view) {
            const WarpedImage image = d.render_one(view);
            return py::make_tuple(array_from_image(image.colour), array_from_delta(image.delta),
                                  array_from_mask(image.holes));
          },
          py::arg("view"), "(colour HxWx3 uint8, δ' HxW float32, holes HxW bool)")
      .def("set_display", &PyDecoder::set_display, py::arg("display"),
           "A display file's path or JSON text (spec/display.md)")
      .def("render_eyes", &PyDecoder::render_eyes, py::arg("position"),
           py::arg("rotation") = py::none(),
           "(left, right) HxWx3 uint8 for a head at `position` (tracker frame, metres) turned "
           "by the 3x3 `rotation` (receiver -> tracker, default identity)");
}

}  // namespace stereocast::python

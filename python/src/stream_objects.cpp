#include "stream_objects.h"

#include <pybind11/stl.h>

#include "arrays.h"

namespace stereocast::python {

PyReferenceView make_reference_view(const std::string& name, const View& view, const Image& texture,
                                    const DeltaMap& delta, const Image* layer_colour,
                                    const DeltaMap* layer_delta) {
  PyReferenceView v{name,
                    view,
                    array_from_vec3(view.C()),
                    array_from_vec3(view.U()),
                    array_from_vec3(view.V()),
                    array_from_vec3(view.O()),
                    array_from_image(texture),
                    array_from_delta(delta)};
  if (layer_colour && layer_delta)
    v.occlusion = py::make_tuple(array_from_image(*layer_colour), array_from_delta(*layer_delta));
  return v;
}

py::dict placement_object(const Placement& placement) {
  py::dict d;
  d["scale"] = placement.scale;
  d["R"] = array_from_mat3(placement.R);
  d["t"] = array_from_vec3(placement.t);
  return d;
}

PyStreamError error_object(const StreamError& error) {
  return {std::string(stream_error_name(error.id)), error.offset, error.message};
}

void bind_stream_objects(py::module_& m) {
  py::class_<PyReferenceView>(m, "ReferenceView", "One reference view of an access unit")
      .def_readonly("name", &PyReferenceView::name)
      .def_readonly("view", &PyReferenceView::view)
      .def_readonly("C", &PyReferenceView::C)
      .def_readonly("U", &PyReferenceView::U)
      .def_readonly("V", &PyReferenceView::V)
      .def_readonly("O", &PyReferenceView::O)
      .def_readonly("texture", &PyReferenceView::texture)
      .def_readonly("delta", &PyReferenceView::delta)
      .def_readonly("occlusion", &PyReferenceView::occlusion,
                    "None, or the occlusion layer (colour, delta), delta NaN where it has no "
                    "sample")
      .def("__repr__", [](const PyReferenceView& v) {
        return "<stereocast.ReferenceView '" + v.name + "' " + std::to_string(v.view.width()) +
               "x" + std::to_string(v.view.height()) + ">";
      });
  py::class_<StreamUnit>(m, "Unit", "One access unit: its reference views")
      .def_readonly("index", &StreamUnit::index)
      .def_readonly("timestamp", &StreamUnit::timestamp)
      .def_readonly("seconds", &StreamUnit::seconds)
      .def_readonly("views", &StreamUnit::views)
      .def_readonly("placement", &StreamUnit::placement);
  py::class_<PyStreamError>(m, "StreamError",
                            "A damaged part of a stream: its spec §10 identifier and byte offset")
      .def_readonly("id", &PyStreamError::id)
      .def_readonly("offset", &PyStreamError::offset)
      .def_readonly("message", &PyStreamError::message)
      .def("__repr__", [](const PyStreamError& e) {
        return "<stereocast.StreamError " + e.id + " at byte " + std::to_string(e.offset) + ">";
      });
  py::class_<Stream>(m, "Stream", "What read_stream found: the intact units and the damage")
      .def_readonly("units", &Stream::units)
      .def_readonly("errors", &Stream::errors)
      .def("__len__", [](const Stream& s) { return s.units.size(); });
}

}  // namespace stereocast::python

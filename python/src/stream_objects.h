// The plain Python objects the stream functions and the Decoder return: their fields are numpy
// arrays built once, so reading unit.views[0].texture twice does not copy twice.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "stereocast/bitstream.h"
#include "stereocast/camera.h"
#include "stereocast/image.h"
#include "stereocast/placement.h"

namespace stereocast::python {

namespace py = pybind11;

struct PyReferenceView {
  std::string name;
  View view;
  py::array C, U, V, O;  // float64 3-vectors
  py::array texture;     // HxWx3 uint8
  py::array delta;       // HxW float32, NaN = unknown
  // None, or the view's occlusion layer (spec/bitstream.md §8.2) as (colour HxWx3 uint8,
  // δ HxW float32, NaN where the layer has no sample).
  py::object occlusion = py::none();
};

struct StreamUnit {
  std::uint64_t index = 0;
  std::int64_t timestamp = 0;
  double seconds = 0;  // timestamp in the stream's time base
  std::vector<PyReferenceView> views;
  py::object placement;  // None, or a dict {"scale", "R", "t"}
};

struct PyStreamError {
  std::string id;  // spec §10's name: "chunk_crc_mismatch", ...
  std::uint64_t offset = 0;
  std::string message;
};

struct Stream {
  std::vector<StreamUnit> units;
  std::vector<PyStreamError> errors;
};

// `layer_colour` and `layer_delta` are the occlusion layer's, or both null.
PyReferenceView make_reference_view(const std::string& name, const View& view, const Image& texture,
                                    const DeltaMap& delta, const Image* layer_colour = nullptr,
                                    const DeltaMap* layer_delta = nullptr);
py::dict placement_object(const Placement& placement);
PyStreamError error_object(const StreamError& error);
void bind_stream_objects(py::module_& m);

}  // namespace stereocast::python

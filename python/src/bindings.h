// The parts of the stereocast Python module, each adding its names to the module.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "stereocast/display_file.h"
#include "stereocast/rig_file.h"

namespace stereocast::python {

namespace py = pybind11;

void bind_views(py::module_& m);    // View, read_image, read_delta, write_image
void bind_stream(py::module_& m);   // encode, read_stream, ReferenceView, Unit, StreamError
void bind_decoder(py::module_& m);  // Decoder

// A file argument given either as a path (str or os.PathLike) or as the JSON text itself
// (anything whose first non-blank character is '{').
std::vector<RigCamera> rig_from_argument(const py::object& rig);
DisplaySetup display_from_argument(const py::object& display);

}  // namespace stereocast::python

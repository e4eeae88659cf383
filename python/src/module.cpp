// The stereocast Python module: numpy arrays in and out of the encoder, the bitstream and the
// Decoder. Its functions are thin layers over the library's entry points, as the tools are.
#include <pybind11/pybind11.h>

#include "arrays.h"
#include "bindings.h"
#include "stereocast/process_memory.h"

#ifndef STEREOCAST_VERSION
#define STEREOCAST_VERSION "unknown"
#endif

namespace stereocast::python {
namespace {

// Whether a text argument is the JSON itself rather than a path to it.
bool is_json_text(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && text[first] == '{';
}

std::string path_or_text(const py::object& argument) {
  return py::str(py::module_::import("os").attr("fspath")(argument));
}

}  // namespace

std::vector<RigCamera> rig_from_argument(const py::object& rig) {
  const std::string text = path_or_text(rig);
  return take(is_json_text(text) ? parse_rig(text, "rig") : read_rig_file(text));
}

DisplaySetup display_from_argument(const py::object& display) {
  const std::string text = path_or_text(display);
  return take(is_json_text(text) ? parse_display(text, "display") : read_display_file(text));
}

}  // namespace stereocast::python

PYBIND11_MODULE(stereocast, m) {
  using namespace stereocast::python;
  m.doc() =
      "stereocast: head-tracked stereoscopic broadcast. Encode a pair (HxWx3 uint8 arrays) into "
      "a stream, read streams back, and synthesise the views of cameras and tracked eyes.";
  m.attr("__version__") = STEREOCAST_VERSION;
  // Errors from the library carry its stable error name first: "size_mismatch: ...".
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  bind_views(m);
  bind_stream(m);
  bind_decoder(m);
  m.def("keep_freed_memory", &stereocast::keep_freed_memory,
        "Keeps the memory the process frees for its next allocations (glibc): for a program "
        "that encodes or decodes frame after frame, where each frame's planes would otherwise "
        "be fresh pages (stereocast/process_memory.h). Sets the allocator of the whole process; "
        "results never depend on it.");
}

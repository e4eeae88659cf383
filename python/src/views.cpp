// View (the camera model, spec/conventions.md) and image files.
#include "arrays.h"
#include "bindings.h"
#include "stereocast/camera.h"
#include "stereocast/image_io.h"

namespace stereocast::python {

void bind_views(py::module_& m) {
  py::class_<View>(m, "View",
                   "A camera: centre C and P = [U | V | O]; pixel (x, y) sees along "
                   "O + x·U + y·V (spec/conventions.md).")
      .def(py::init([](const F64Array& C, const F64Array& U, const F64Array& V, const F64Array& O,
                       int width, int height) {
             return take(View::from_uvo(vec3_from_array(C, "C"), vec3_from_array(U, "U"),
                                        vec3_from_array(V, "V"), vec3_from_array(O, "O"), width,
                                        height));
           }),
           py::arg("C"), py::arg("U"), py::arg("V"), py::arg("O"), py::arg("width"),
           py::arg("height"))
      .def_static(
          "pinhole",
          [](int width, int height, double focal_px, const F64Array& C) {
            return take(View::pinhole(width, height, focal_px, vec3_from_array(C, "C")));
          },
          py::arg("width"), py::arg("height"), py::arg("focal_px"), py::arg("C"),
          "f = focal_px, principal point at the image centre, R = I")
      .def_static(
          "from_krc",
          [](const F64Array& K, const F64Array& R, const F64Array& C, int width, int height) {
            return take(View::from_krc(mat3_from_array(K, "K"), mat3_from_array(R, "R"),
                                       vec3_from_array(C, "C"), width, height));
          },
          py::arg("K"), py::arg("R"), py::arg("C"), py::arg("width"), py::arg("height"),
          "P = Rᵀ·K⁻¹ (R maps world to camera)")
      .def_property_readonly("C", [](const View& v) { return array_from_vec3(v.C()); })
      .def_property_readonly("U", [](const View& v) { return array_from_vec3(v.U()); })
      .def_property_readonly("V", [](const View& v) { return array_from_vec3(v.V()); })
      .def_property_readonly("O", [](const View& v) { return array_from_vec3(v.O()); })
      .def_property_readonly("P", [](const View& v) { return array_from_mat3(v.P()); })
      .def_property_readonly("width", &View::width)
      .def_property_readonly("height", &View::height)
      .def("__repr__", [](const View& v) {
        return "<stereocast.View " + std::to_string(v.width()) + "x" + std::to_string(v.height()) +
               " at (" + std::to_string(v.C().x) + ", " + std::to_string(v.C().y) + ", " +
               std::to_string(v.C().z) + ")>";
      });

  m.def(
      "read_image",
      [](const std::string& path) { return array_from_image(take(read_image(path))); },
      py::arg("path"), "An image file as an HxWx3 uint8 array (grey becomes R = G = B)");
  m.def(
      "read_delta",
      [](const std::string& path) { return array_from_delta(take(read_delta(path))); },
      py::arg("path"), "A δ map (float EXR or PFM) as an HxW float32 array, NaN = unknown");
  m.def(
      "write_image",
      [](const std::string& path, const U8Array& image) {
        check(write_image(path, image_from_array(image, "image")));
      },
      py::arg("path"), py::arg("image"), "Writes an HxWx3 uint8 array (PNG, by the extension)");
}

}  // namespace stereocast::python

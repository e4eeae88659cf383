// numpy arrays <-> stereocast planes and vectors, for the Python module. Every conversion
// copies: a plane handed to Python outlives the C++ object it came from, and an array handed
// in may be a strided view of something else.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

#include "stereocast/geometry.h"
#include "stereocast/image.h"
#include "stereocast/status.h"

namespace stereocast::python {

namespace py = pybind11;

// What a failed Status becomes: stereocast.Error, whose message is Status::to_string() (the
// stable error name, then the library's message).
class Error : public std::runtime_error {
 public:
  explicit Error(const Status& status) : std::runtime_error(status.to_string()) {}
};

inline void check(const Status& status) {
  if (!status.ok()) throw Error(status);
}
template <typename T>
T take(Result<T> result) {
  if (!result.ok()) throw Error(result.status());
  return std::move(result).value();
}

// forcecast: a float64 or int array is converted rather than refused, as numpy users expect.
using U8Array = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;
using F32Array = py::array_t<float, py::array::c_style | py::array::forcecast>;
using F64Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An HxWx3 uint8 array as an RGB image; `what` names the argument in the ValueError.
Image image_from_array(const U8Array& array, const std::string& what);
// An HxW float32 array as a δ map (NaN = unknown).
DeltaMap delta_from_array(const F32Array& array, const std::string& what);
Vec3 vec3_from_array(const F64Array& array, const std::string& what);
Mat3 mat3_from_array(const F64Array& array, const std::string& what);

py::array_t<std::uint8_t> array_from_image(const Image& image);  // HxWxC, C = channels
py::array_t<float> array_from_delta(const DeltaMap& delta);      // HxW
py::array_t<bool> array_from_mask(const Mask& mask);             // HxW, true = hole
py::array_t<double> array_from_vec3(const Vec3& v);
py::array_t<double> array_from_mat3(const Mat3& m);

}  // namespace stereocast::python

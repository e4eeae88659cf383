#include "arrays.h"

#include <algorithm>
#include <cstring>

namespace stereocast::python {
namespace {

std::string shape_text(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i)
    text += (i ? ", " : "") + std::to_string(array.shape(i));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

// Sides are checked against int before a plane is sized from them.
int side(const py::array& array, int axis, const std::string& what) {
  const py::ssize_t n = array.shape(axis);
  if (n < 1 || n > (py::ssize_t{1} << 30))
    throw py::value_error(what + ": shape " + shape_text(array) + " has an empty or huge side");
  return static_cast<int>(n);
}

template <typename T>
py::array_t<T> copy_out(const T* data, std::vector<py::ssize_t> shape) {
  py::array_t<T> out(shape);
  std::memcpy(out.mutable_data(), data, static_cast<std::size_t>(out.size()) * sizeof(T));
  return out;
}

}  // namespace

Image image_from_array(const U8Array& array, const std::string& what) {
  if (array.ndim() != 3 || array.shape(2) != 3)
    throw py::value_error(what + ": expected an HxWx3 uint8 array (RGB), got shape " +
                          shape_text(array));
  Image image(side(array, 1, what), side(array, 0, what), 3);
  std::memcpy(image.data(), array.data(), image.size());
  return image;
}

DeltaMap delta_from_array(const F32Array& array, const std::string& what) {
  if (array.ndim() != 2)
    throw py::value_error(what + ": expected an HxW float32 array (δ, NaN = unknown), got shape " +
                          shape_text(array));
  DeltaMap delta(side(array, 1, what), side(array, 0, what));
  std::memcpy(delta.data(), array.data(), delta.size() * sizeof(float));
  return delta;
}

Vec3 vec3_from_array(const F64Array& array, const std::string& what) {
  if (array.size() != 3 || array.ndim() != 1)
    throw py::value_error(what + ": expected 3 numbers, got shape " + shape_text(array));
  return {array.at(0), array.at(1), array.at(2)};
}

Mat3 mat3_from_array(const F64Array& array, const std::string& what) {
  if (array.ndim() != 2 || array.shape(0) != 3 || array.shape(1) != 3)
    throw py::value_error(what + ": expected a 3x3 array, got shape " + shape_text(array));
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = array.at(r, c);
  return m;
}

py::array_t<std::uint8_t> array_from_image(const Image& image) {
  return copy_out(image.data(), {image.height(), image.width(), image.channels()});
}

py::array_t<float> array_from_delta(const DeltaMap& delta) {
  return copy_out(delta.data(), {delta.height(), delta.width()});
}

py::array_t<bool> array_from_mask(const Mask& mask) {
  py::array_t<bool> out({mask.height(), mask.width()});
  std::transform(mask.data(), mask.data() + mask.size(), out.mutable_data(),
                 [](std::uint8_t v) { return v != 0; });
  return out;
}

py::array_t<double> array_from_vec3(const Vec3& v) {
  const double values[3] = {v.x, v.y, v.z};
  return copy_out(values, {3});
}

py::array_t<double> array_from_mat3(const Mat3& m) {
  double values[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) values[3 * r + c] = m(r, c);
  return copy_out(values, {3, 3});
}

}  // namespace stereocast::python

// Small fixed-size linear algebra in double precision: all camera maths uses it.
#pragma once

#include <array>
#include <cmath>
#include <optional>

namespace stereocast {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3 operator+(const Vec3& b) const { return {x + b.x, y + b.y, z + b.z}; }
  constexpr Vec3 operator-(const Vec3& b) const { return {x - b.x, y - b.y, z - b.z}; }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  constexpr Vec3 operator/(double s) const { return {x / s, y / s, z / s}; }
  constexpr bool operator==(const Vec3&) const = default;
};

constexpr Vec3 operator*(double s, const Vec3& v) { return v * s; }
constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3& v) { return std::sqrt(dot(v, v)); }
inline Vec3 normalized(const Vec3& v) { return v / norm(v); }
inline bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Row-major 3x3 matrix: m[row][col].
struct Mat3 {
  std::array<std::array<double, 3>, 3> m{};

  static constexpr Mat3 identity() { return {{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }
  static constexpr Mat3 from_columns(const Vec3& c0, const Vec3& c1, const Vec3& c2) {
    return {{{{c0.x, c1.x, c2.x}, {c0.y, c1.y, c2.y}, {c0.z, c1.z, c2.z}}}};
  }
  static constexpr Mat3 from_rows(const Vec3& r0, const Vec3& r1, const Vec3& r2) {
    return {{{{r0.x, r0.y, r0.z}, {r1.x, r1.y, r1.z}, {r2.x, r2.y, r2.z}}}};
  }

  constexpr double operator()(int r, int c) const { return m[r][c]; }
  constexpr double& operator()(int r, int c) { return m[r][c]; }
  constexpr Vec3 col(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
  constexpr Vec3 row(int r) const { return {m[r][0], m[r][1], m[r][2]}; }

  constexpr Vec3 operator*(const Vec3& v) const {
    return {dot(row(0), v), dot(row(1), v), dot(row(2), v)};
  }
  constexpr Mat3 operator*(const Mat3& b) const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = dot(row(i), b.col(j));
    return r;
  }
  constexpr Mat3 operator*(double s) const {
    Mat3 r = *this;
    for (auto& row_values : r.m)
      for (double& v : row_values) v *= s;
    return r;
  }
  constexpr Mat3 transposed() const { return from_rows(col(0), col(1), col(2)); }
  constexpr double determinant() const { return dot(col(0), cross(col(1), col(2))); }
  bool is_finite() const;
  constexpr bool operator==(const Mat3&) const = default;
};

// The inverse of `a`, or nothing when `a` is singular relative to its own scale
// (|det| <= 1e-12 * |c0||c1||c2|, a test that does not change when `a` is scaled) or not finite.
std::optional<Mat3> inverse(const Mat3& a);

// Largest absolute entry of a - b.
double max_abs_difference(const Mat3& a, const Mat3& b);

}  // namespace stereocast

// Mat3 and Mat4: row-major square matrices acting on column vectors (y = M x).
//
// Mat3 holds rotations and linear maps; Mat4 is the general homogeneous matrix used for
// projections (seed 002 §1: view and projection matrices) and for exporting a Transform.
// Stored as rows m[r][c], so M * v is a dot product per row.
#pragma once

#include <array>
#include <cmath>
#include <optional>

#include "tessera/core/vec.h"

namespace tessera {

template <typename T>
struct Mat3 {
  std::array<Vec3<T>, 3> m{};  // rows

  static constexpr Mat3 identity() { return {{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }
  static constexpr Mat3 fromRows(const Vec3<T>& r0, const Vec3<T>& r1, const Vec3<T>& r2) {
    return {{{r0, r1, r2}}};
  }
  static constexpr Mat3 fromColumns(const Vec3<T>& c0, const Vec3<T>& c1, const Vec3<T>& c2) {
    return fromRows({c0.x, c1.x, c2.x}, {c0.y, c1.y, c2.y}, {c0.z, c1.z, c2.z});
  }
  static constexpr Mat3 diagonal(const Vec3<T>& d) {
    return {{{{d.x, 0, 0}, {0, d.y, 0}, {0, 0, d.z}}}};
  }

  constexpr Vec3<T>& operator[](int r) { return m[r]; }
  constexpr const Vec3<T>& operator[](int r) const { return m[r]; }
  constexpr Vec3<T> column(int c) const { return {m[0][c], m[1][c], m[2][c]}; }
  friend constexpr bool operator==(const Mat3&, const Mat3&) = default;
};

template <typename T>
constexpr Vec3<T> operator*(const Mat3<T>& a, const Vec3<T>& v) {
  return {dot(a[0], v), dot(a[1], v), dot(a[2], v)};
}
template <typename T>
constexpr Mat3<T> operator*(const Mat3<T>& a, const Mat3<T>& b) {
  Mat3<T> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}
template <typename T>
constexpr Mat3<T> operator*(const Mat3<T>& a, T s) {
  return Mat3<T>::fromRows(a[0] * s, a[1] * s, a[2] * s);
}
template <typename T>
constexpr Mat3<T> operator+(const Mat3<T>& a, const Mat3<T>& b) {
  return Mat3<T>::fromRows(a[0] + b[0], a[1] + b[1], a[2] + b[2]);
}
template <typename T>
constexpr Mat3<T> transpose(const Mat3<T>& a) {
  return Mat3<T>::fromColumns(a[0], a[1], a[2]);
}
template <typename T>
constexpr T determinant(const Mat3<T>& a) {
  return dot(a[0], cross(a[1], a[2]));
}
// Inverse by the adjugate; nullopt when |det| is not above `eps` (singular).
template <typename T>
std::optional<Mat3<T>> inverse(const Mat3<T>& a, T eps = T(0)) {
  Vec3<T> c0 = cross(a[1], a[2]), c1 = cross(a[2], a[0]), c2 = cross(a[0], a[1]);
  T det = dot(a[0], c0);
  if (!(std::abs(det) > eps)) return std::nullopt;
  return Mat3<T>::fromColumns(c0, c1, c2) * (T(1) / det);
}

template <typename T>
struct Mat4 {
  std::array<Vec4<T>, 4> m{};  // rows

  static constexpr Mat4 identity() {
    return {{{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}};
  }
  // The affine matrix [A t; 0 1].
  static constexpr Mat4 affine(const Mat3<T>& a, const Vec3<T>& t) {
    return {{{Vec4<T>(a[0], t.x), Vec4<T>(a[1], t.y), Vec4<T>(a[2], t.z), Vec4<T>(0, 0, 0, 1)}}};
  }
  constexpr Vec4<T>& operator[](int r) { return m[r]; }
  constexpr const Vec4<T>& operator[](int r) const { return m[r]; }
  constexpr Mat3<T> upper3() const { return Mat3<T>::fromRows(m[0].xyz(), m[1].xyz(), m[2].xyz()); }
  friend constexpr bool operator==(const Mat4&, const Mat4&) = default;
};

template <typename T>
constexpr Vec4<T> operator*(const Mat4<T>& a, const Vec4<T>& v) {
  return {dot(a[0], v), dot(a[1], v), dot(a[2], v), dot(a[3], v)};
}
template <typename T>
constexpr Mat4<T> operator*(const Mat4<T>& a, const Mat4<T>& b) {
  Mat4<T> r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] + a[i][3] * b[3][j];
  return r;
}
template <typename T>
constexpr Mat4<T> transpose(const Mat4<T>& a) {
  Mat4<T> r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = a[j][i];
  return r;
}
// Point transform with the homogeneous divide.
template <typename T>
constexpr Vec3<T> transformPoint(const Mat4<T>& a, const Vec3<T>& p) {
  Vec4<T> h = a * Vec4<T>(p, T(1));
  return Vec3<T>{h.x, h.y, h.z} / h.w;
}

// General 4×4 inverse by cofactor expansion over 2×2 sub-determinants; nullopt if singular.
template <typename T>
std::optional<Mat4<T>> inverse(const Mat4<T>& a) {
  const auto& m = a.m;
  T s0 = m[0][0] * m[1][1] - m[1][0] * m[0][1], s1 = m[0][0] * m[1][2] - m[1][0] * m[0][2];
  T s2 = m[0][0] * m[1][3] - m[1][0] * m[0][3], s3 = m[0][1] * m[1][2] - m[1][1] * m[0][2];
  T s4 = m[0][1] * m[1][3] - m[1][1] * m[0][3], s5 = m[0][2] * m[1][3] - m[1][2] * m[0][3];
  T c5 = m[2][2] * m[3][3] - m[3][2] * m[2][3], c4 = m[2][1] * m[3][3] - m[3][1] * m[2][3];
  T c3 = m[2][1] * m[3][2] - m[3][1] * m[2][2], c2 = m[2][0] * m[3][3] - m[3][0] * m[2][3];
  T c1 = m[2][0] * m[3][2] - m[3][0] * m[2][2], c0 = m[2][0] * m[3][1] - m[3][0] * m[2][1];
  T det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
  if (det == T(0) || !std::isfinite(det)) return std::nullopt;
  T k = T(1) / det;
  Mat4<T> r;
  r[0] = {(m[1][1] * c5 - m[1][2] * c4 + m[1][3] * c3) * k,
          (-m[0][1] * c5 + m[0][2] * c4 - m[0][3] * c3) * k,
          (m[3][1] * s5 - m[3][2] * s4 + m[3][3] * s3) * k,
          (-m[2][1] * s5 + m[2][2] * s4 - m[2][3] * s3) * k};
  r[1] = {(-m[1][0] * c5 + m[1][2] * c2 - m[1][3] * c1) * k,
          (m[0][0] * c5 - m[0][2] * c2 + m[0][3] * c1) * k,
          (-m[3][0] * s5 + m[3][2] * s2 - m[3][3] * s1) * k,
          (m[2][0] * s5 - m[2][2] * s2 + m[2][3] * s1) * k};
  r[2] = {(m[1][0] * c4 - m[1][1] * c2 + m[1][3] * c0) * k,
          (-m[0][0] * c4 + m[0][1] * c2 - m[0][3] * c0) * k,
          (m[3][0] * s4 - m[3][1] * s2 + m[3][3] * s0) * k,
          (-m[2][0] * s4 + m[2][1] * s2 - m[2][3] * s0) * k};
  r[3] = {(-m[1][0] * c3 + m[1][1] * c1 - m[1][2] * c0) * k,
          (m[0][0] * c3 - m[0][1] * c1 + m[0][2] * c0) * k,
          (-m[3][0] * s3 + m[3][1] * s1 - m[3][2] * s0) * k,
          (m[2][0] * s3 - m[2][1] * s1 + m[2][2] * s0) * k};
  return r;
}

using Mat3f = Mat3<float>;
using Mat3d = Mat3<double>;
using Mat4f = Mat4<float>;
using Mat4d = Mat4<double>;

template <typename To, typename From>
constexpr Mat3<To> matCast(const Mat3<From>& a) {
  return Mat3<To>::fromRows(vecCast<To>(a[0]), vecCast<To>(a[1]), vecCast<To>(a[2]));
}
template <typename To, typename From>
constexpr Mat4<To> matCast(const Mat4<From>& a) {
  Mat4<To> r;
  for (int i = 0; i < 4; ++i) r[i] = vecCast<To>(a[i]);
  return r;
}

}  // namespace tessera

// Small fixed-size vectors: Vec2, Vec3, Vec4 over float, double or integers.
//
// Plain aggregates (x, y, z, w members, array access by index) so that arrays of them are
// tightly packed structure-of-arrays-friendly data. Arithmetic is component-wise; dot, cross,
// length and normalize are free functions. Float code never relies on fused multiply-add: the
// project compiles with -ffp-contract=off so results are identical on every target.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace tessera {

template <typename T>
struct Vec2 {
  T x{}, y{};
  static constexpr int kSize = 2;
  constexpr T& operator[](int i) { return i == 0 ? x : y; }
  constexpr const T& operator[](int i) const { return i == 0 ? x : y; }
  friend constexpr bool operator==(const Vec2&, const Vec2&) = default;
};

template <typename T>
struct Vec3 {
  T x{}, y{}, z{};
  static constexpr int kSize = 3;
  constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

template <typename T>
struct Vec4 {
  T x{}, y{}, z{}, w{};
  static constexpr int kSize = 4;
  constexpr Vec4() = default;
  constexpr Vec4(T x_, T y_, T z_, T w_) : x(x_), y(y_), z(z_), w(w_) {}
  constexpr Vec4(const Vec3<T>& v, T w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
  constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
  constexpr const T& operator[](int i) const {
    return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w));
  }
  constexpr Vec3<T> xyz() const { return {x, y, z}; }
  friend constexpr bool operator==(const Vec4&, const Vec4&) = default;
};

using Vec2f = Vec2<float>;
using Vec3f = Vec3<float>;
using Vec4f = Vec4<float>;
using Vec2d = Vec2<double>;
using Vec3d = Vec3<double>;
using Vec4d = Vec4<double>;
using Vec2i = Vec2<int32_t>;
using Vec3i = Vec3<int32_t>;

// Component-wise operators, written once for all three sizes.
template <typename V>
concept VecType = requires {
  V::kSize;
};

#define TESSERA_VEC_BINOP(op)                                  \
  template <template <typename> class V, typename T>           \
  requires VecType<V<T>>                                       \
  constexpr V<T> operator op(V<T> a, const V<T>& b) {          \
    for (int i = 0; i < V<T>::kSize; ++i) a[i] = a[i] op b[i]; \
    return a;                                                  \
  }                                                            \
  template <template <typename> class V, typename T>           \
  requires VecType<V<T>>                                       \
  constexpr V<T>& operator op##=(V<T>& a, const V<T>& b) {     \
    for (int i = 0; i < V<T>::kSize; ++i) a[i] = a[i] op b[i]; \
    return a;                                                  \
  }
TESSERA_VEC_BINOP(+)
TESSERA_VEC_BINOP(-)
TESSERA_VEC_BINOP(*)
TESSERA_VEC_BINOP(/)
#undef TESSERA_VEC_BINOP

template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> operator*(V<T> a, T s) {
  for (int i = 0; i < V<T>::kSize; ++i) a[i] *= s;
  return a;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> operator*(T s, V<T> a) {
  return a * s;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> operator/(V<T> a, T s) {
  for (int i = 0; i < V<T>::kSize; ++i) a[i] /= s;
  return a;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T>& operator*=(V<T>& a, T s) {
  return a = a * s;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T>& operator/=(V<T>& a, T s) {
  return a = a / s;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> operator-(V<T> a) {
  for (int i = 0; i < V<T>::kSize; ++i) a[i] = -a[i];
  return a;
}

template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr T dot(const V<T>& a, const V<T>& b) {
  T s = a[0] * b[0];
  for (int i = 1; i < V<T>::kSize; ++i) s += a[i] * b[i];
  return s;
}
template <typename T>
constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// z of the 3D cross product: twice the signed area of (0, a, b).
template <typename T>
constexpr T cross(const Vec2<T>& a, const Vec2<T>& b) {
  return a.x * b.y - a.y * b.x;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr T lengthSquared(const V<T>& a) {
  return dot(a, a);
}
template <template <typename> class V, typename T>
requires VecType<V<T>> T length(const V<T>& a) {
  return std::sqrt(dot(a, a));
}
template <template <typename> class V, typename T>
requires VecType<V<T>> T distance(const V<T>& a, const V<T>& b) {
  return length(a - b);
}
// Unit vector along a; the zero vector stays zero (callers that care test the length first).
template <template <typename> class V, typename T>
requires VecType<V<T>> V<T> normalize(const V<T>& a) {
  T len = length(a);
  return len > T(0) ? a / len : a;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> min(V<T> a, const V<T>& b) {
  for (int i = 0; i < V<T>::kSize; ++i) a[i] = std::min(a[i], b[i]);
  return a;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> max(V<T> a, const V<T>& b) {
  for (int i = 0; i < V<T>::kSize; ++i) a[i] = std::max(a[i], b[i]);
  return a;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> lerp(const V<T>& a, const V<T>& b, T t) {
  return a + (b - a) * t;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
bool isFinite(const V<T>& a) {
  for (int i = 0; i < V<T>::kSize; ++i)
    if (!std::isfinite(a[i])) return false;
  return true;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr T maxComponent(const V<T>& a) {
  T m = a[0];
  for (int i = 1; i < V<T>::kSize; ++i) m = std::max(m, a[i]);
  return m;
}

template <typename To, template <typename> class V, typename From>
requires VecType<V<From>>
constexpr V<To> vecCast(const V<From>& a) {
  V<To> r;
  for (int i = 0; i < V<From>::kSize; ++i) r[i] = static_cast<To>(a[i]);
  return r;
}

}  // namespace tessera

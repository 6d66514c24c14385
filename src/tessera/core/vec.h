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
#include <type_traits>
#include <utility>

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

// Component-wise operations. Each is written out per component through `apply`, a fold over
// the component indices known at compile time: no loop, no runtime index, so every operation is
// a handful of instructions that the compiler inlines at -O2 (hot loops over millions of
// vectors call these).
template <typename V>
concept VecType = requires {
  V::kSize;
};

namespace detail {
template <template <typename> class V, typename T, int I>
constexpr T& component(V<T>& v, std::integral_constant<int, I>) {
  if constexpr (I == 0)
    return v.x;
  else if constexpr (I == 1)
    return v.y;
  else if constexpr (I == 2)
    return v.z;
  else
    return v.w;
}
template <template <typename> class V, typename T, int I>
constexpr const T& component(const V<T>& v, std::integral_constant<int, I>) {
  if constexpr (I == 0)
    return v.x;
  else if constexpr (I == 1)
    return v.y;
  else if constexpr (I == 2)
    return v.z;
  else
    return v.w;
}
// f(integral_constant<I>) for I = 0 .. N−1.
template <int N, typename F>
constexpr void forEachComponent(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) {
    (f(std::integral_constant<int, I>{}), ...);
  }
  (std::make_integer_sequence<int, N>{});
}
}  // namespace detail

#define TESSERA_VEC_BINOP(op)                                                       \
  template <template <typename> class V, typename T>                                \
  requires VecType<V<T>>                                                            \
  constexpr V<T> operator op(V<T> a, const V<T>& b) {                               \
    detail::forEachComponent<V<T>::kSize>([&](auto i) {                             \
      detail::component(a, i) = detail::component(a, i) op detail::component(b, i); \
    });                                                                             \
    return a;                                                                       \
  }                                                                                 \
  template <template <typename> class V, typename T>                                \
  requires VecType<V<T>>                                                            \
  constexpr V<T>& operator op##=(V<T>& a, const V<T>& b) {                          \
    return a = a op b;                                                              \
  }
TESSERA_VEC_BINOP(+)
TESSERA_VEC_BINOP(-)
TESSERA_VEC_BINOP(*)
TESSERA_VEC_BINOP(/)
#undef TESSERA_VEC_BINOP

template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> operator*(V<T> a, T s) {
  detail::forEachComponent<V<T>::kSize>([&](auto i) { detail::component(a, i) *= s; });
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
  detail::forEachComponent<V<T>::kSize>([&](auto i) { detail::component(a, i) /= s; });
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
  detail::forEachComponent<V<T>::kSize>(
      [&](auto i) { detail::component(a, i) = -detail::component(a, i); });
  return a;
}

// Summed left to right (x, then y, z, w): the same rounding on every target.
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr T dot(const V<T>& a, const V<T>& b) {
  T s = a.x * b.x;
  detail::forEachComponent<V<T>::kSize>([&](auto i) {
    if constexpr (decltype(i)::value > 0) s += detail::component(a, i) * detail::component(b, i);
  });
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
  detail::forEachComponent<V<T>::kSize>([&](auto i) {
    detail::component(a, i) = std::min(detail::component(a, i), detail::component(b, i));
  });
  return a;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr V<T> max(V<T> a, const V<T>& b) {
  detail::forEachComponent<V<T>::kSize>([&](auto i) {
    detail::component(a, i) = std::max(detail::component(a, i), detail::component(b, i));
  });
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
  bool ok = true;
  detail::forEachComponent<V<T>::kSize>(
      [&](auto i) { ok = ok && std::isfinite(detail::component(a, i)); });
  return ok;
}
template <template <typename> class V, typename T>
requires VecType<V<T>>
constexpr T maxComponent(const V<T>& a) {
  T m = a.x;
  detail::forEachComponent<V<T>::kSize>([&](auto i) { m = std::max(m, detail::component(a, i)); });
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

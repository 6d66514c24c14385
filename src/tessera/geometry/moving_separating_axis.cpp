// See moving_separating_axis.h.
#include "tessera/geometry/moving_separating_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace tessera {

namespace {

// The running [TFirst, TLast] over the axes; `never` once an axis separates for all time.
template <typename T>
struct Window {
  T first = 0, last = std::numeric_limits<T>::infinity();
  bool never = false;

  // One axis: A's projection [a0, a1], B's [b0, b1] at t = 0, B's moving at speed s.
  void add(T a0, T a1, T b0, T b1, T s) {
    T enter, exit;
    if (b1 < a0) {
      if (s <= 0) return void(never = true);
      enter = (a0 - b1) / s, exit = (a1 - b0) / s;
    } else if (a1 < b0) {
      if (s >= 0) return void(never = true);
      enter = (a1 - b0) / s, exit = (a0 - b1) / s;
    } else {
      enter = 0;
      exit = s > 0 ? (a1 - b0) / s : s < 0 ? (a0 - b1) / s : std::numeric_limits<T>::infinity();
    }
    first = std::max(first, enter);
    last = std::min(last, exit);
  }

  MovingContact<T> result(T t_max) const {
    MovingContact<T> c;
    c.t_first = first;
    c.t_last = last;
    c.intersects = !never && first <= last && first <= t_max;
    return c;
  }
};

template <typename T>
void projectBox(const ObbT<T>& box, const Vec3<T>& d, T& lo, T& hi) {
  const T c = dot(d, box.center);
  const T r = box.projectedRadius(d);
  lo = c - r, hi = c + r;
}

template <typename T>
void projectPoints(const std::vector<Vec3<T>>& points, const Vec3<T>& d, T& lo, T& hi) {
  lo = std::numeric_limits<T>::infinity(), hi = -lo;
  for (const Vec3<T>& p : points) {
    const T x = dot(d, p);
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
}

}  // namespace

template <typename T>
MovingContact<T> findFirstContact(const ObbT<T>& a, const Vec3<T>& velocity_a, const ObbT<T>& b,
                                  const Vec3<T>& velocity_b, T t_max) {
  Window<T> w;
  if (a.isEmpty() || b.isEmpty()) return {};
  const Vec3<T> v = velocity_b - velocity_a;
  auto axis = [&](const Vec3<T>& d) {
    if (lengthSquared(d) == T(0)) return;  // parallel edges: decided by the face normals
    T a0, a1, b0, b1;
    projectBox(a, d, a0, a1);
    projectBox(b, d, b0, b1);
    w.add(a0, a1, b0, b1, dot(d, v));
  };
  for (int i = 0; i < 3 && !w.never; ++i) axis(a.axis[i]);
  for (int i = 0; i < 3 && !w.never; ++i) axis(b.axis[i]);
  for (int i = 0; i < 3 && !w.never; ++i)
    for (int j = 0; j < 3 && !w.never; ++j) axis(cross(a.axis[i], b.axis[j]));
  return w.result(t_max);
}

template <typename T>
MovingContact<T> findFirstContact(const ConvexPolyhedronT<T>& a, const Vec3<T>& velocity_a,
                                  const ConvexPolyhedronT<T>& b, const Vec3<T>& velocity_b,
                                  T t_max) {
  Window<T> w;
  if (a.vertices.empty() || b.vertices.empty()) return {};
  const Vec3<T> v = velocity_b - velocity_a;
  auto axis = [&](const Vec3<T>& d) {
    if (lengthSquared(d) == T(0)) return;
    T a0, a1, b0, b1;
    projectPoints(a.vertices, d, a0, a1);
    projectPoints(b.vertices, d, b0, b1);
    w.add(a0, a1, b0, b1, dot(d, v));
  };
  for (const PlaneT<T>& p : a.planes) axis(p.normal);
  for (const PlaneT<T>& p : b.planes) axis(p.normal);
  for (const auto& [a0, a1] : a.edges)
    for (const auto& [b0, b1] : b.edges)
      axis(cross(a.vertices[a1] - a.vertices[a0], b.vertices[b1] - b.vertices[b0]));
  return w.result(t_max);
}

template MovingContact<float> findFirstContact(const ObbT<float>&, const Vec3<float>&,
                                               const ObbT<float>&, const Vec3<float>&, float);
template MovingContact<double> findFirstContact(const ObbT<double>&, const Vec3<double>&,
                                                const ObbT<double>&, const Vec3<double>&, double);
template MovingContact<float> findFirstContact(const ConvexPolyhedronT<float>&, const Vec3<float>&,
                                               const ConvexPolyhedronT<float>&, const Vec3<float>&,
                                               float);
template MovingContact<double> findFirstContact(const ConvexPolyhedronT<double>&,
                                                const Vec3<double>&,
                                                const ConvexPolyhedronT<double>&,
                                                const Vec3<double>&, double);

}  // namespace tessera

// Plane n·x = d with unit normal n. signedDistance > 0 is the positive (front) side.
#pragma once

#include "tessera/core/vec.h"

namespace tessera {

template <typename T>
struct PlaneT {
  Vec3<T> normal{0, 0, 1};
  T d = 0;

  static PlaneT fromPointNormal(const Vec3<T>& p, const Vec3<T>& n) {
    Vec3<T> u = normalize(n);
    return {u, dot(u, p)};
  }
  // Through three points, normal by the right-hand rule (a, b, c counter-clockwise seen from
  // the front). A degenerate triangle gives a zero normal; callers check `isValid`.
  static PlaneT fromPoints(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
    Vec3<T> n = normalize(cross(b - a, c - a));
    return {n, dot(n, a)};
  }
  bool isValid() const { return lengthSquared(normal) > T(0); }
  T signedDistance(const Vec3<T>& p) const { return dot(normal, p) - d; }
  Vec3<T> project(const Vec3<T>& p) const { return p - normal * signedDistance(p); }
};

using Plane = PlaneT<float>;
using Planed = PlaneT<double>;

}  // namespace tessera

// A triangle in 3D (vertices a, b, c; counter-clockwise seen from the side its normal points
// to) — the primitive of seed 002 §8–11's triangle queries.
#pragma once

#include "tessera/core/vec.h"
#include "tessera/geometry/plane.h"

namespace tessera {

template <typename T>
struct TriangleT {
  Vec3<T> v[3]{};

  // Unnormalised normal (b − a) × (c − a): twice the area, zero when degenerate.
  Vec3<T> normalTimesTwiceArea() const { return cross(v[1] - v[0], v[2] - v[0]); }
  T area() const { return length(normalTimesTwiceArea()) / T(2); }
  bool isDegenerate() const { return lengthSquared(normalTimesTwiceArea()) == T(0); }
  PlaneT<T> plane() const { return PlaneT<T>::fromPoints(v[0], v[1], v[2]); }
  Vec3<T> centroid() const { return (v[0] + v[1] + v[2]) / T(3); }
  // The point with barycentric coordinates (1 − u − w, u, w).
  Vec3<T> at(T u, T w) const { return v[0] + (v[1] - v[0]) * u + (v[2] - v[0]) * w; }
};

using Triangle3 = TriangleT<float>;
using Triangle3d = TriangleT<double>;

}  // namespace tessera

// Line origin + t·direction (all t), ray (t ≥ 0) and segment p0 → p1.
#pragma once

#include "tessera/core/vec.h"

namespace tessera {

template <typename T>
struct LineT {
  Vec3<T> origin{};
  Vec3<T> direction{0, 0, 1};
  Vec3<T> at(T t) const { return origin + direction * t; }
};

template <typename T>
struct RayT {
  Vec3<T> origin{};
  Vec3<T> direction{0, 0, 1};
  Vec3<T> at(T t) const { return origin + direction * t; }
};

template <typename T>
struct SegmentT {
  Vec3<T> p0{}, p1{};
  Vec3<T> at(T t) const { return p0 + (p1 - p0) * t; }
  T length() const { return tessera::length(p1 - p0); }
  Vec3<T> center() const { return (p0 + p1) * T(0.5); }
};

using Line = LineT<float>;
using Lined = LineT<double>;
using Ray = RayT<float>;
using Rayd = RayT<double>;
using Segment = SegmentT<float>;
using Segmentd = SegmentT<double>;

}  // namespace tessera

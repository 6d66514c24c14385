// Solids bounded by quadric (and one quartic) surfaces for picking — seed 002 §8 "Picking:
// intersection of line and (solid) object"; the sphere (sphere.h) and boxes are elsewhere.
// Every solid is closed (its surface belongs to it) and described by a centre or apex, an axis
// direction and its radii. The axis should be unit length (the documented coordinates below
// assume it); the queries (intersect_quadric.h) renormalise it in double, so a float axis
// normalised in float is exact enough, and a zero axis is never hit.
// For a point x write w = axis·(x − origin) (the coordinate along the axis, origin = center or
// apex) and ρ = |x − origin − axis·w| (the distance from the axis).
#pragma once

#include "tessera/core/vec.h"

namespace tessera {

// Capped cylinder: |w| ≤ height/2 and ρ ≤ radius, w measured from `center`, the middle of the
// axis segment. Surface: the side ρ = radius and the two caps w = ±height/2. radius < 0 or
// height < 0 is empty; radius = 0 is a segment, height = 0 a disk.
template <typename T>
struct CylinderT {
  Vec3<T> center{};
  Vec3<T> axis{0, 0, 1};
  T radius = -1;
  T height = 0;  // full length along the axis
};

// Capped cone: 0 ≤ w ≤ height and ρ·height ≤ radius·w, w measured from the `apex` along `axis`
// (which points from the apex into the cone, towards the base disk at w = height of the given
// `radius`). Surface: the lateral side ρ·height = radius·w and the base cap w = height. height ≤ 0
// or radius < 0 is empty; radius = 0 is the segment from the apex to the base centre.
template <typename T>
struct ConeT {
  Vec3<T> apex{};
  Vec3<T> axis{0, 0, 1};
  T height = 0;
  T radius = -1;  // of the base disk
};

// Solid torus: the points within `minorRadius` of the circle of radius `majorRadius` about
// `axis` through `center`, in the plane orthogonal to the axis: (ρ − R)² + w² ≤ r². Surface: its
// boundary, the outer sheet of the quartic (|x − center|² + R² − r²)² = 4R²ρ². A spindle torus
// (r > R) is allowed: its quartic's inner sheet lies inside the solid and is not surface.
// majorRadius ≤ 0 or minorRadius < 0 is empty.
template <typename T>
struct TorusT {
  Vec3<T> center{};
  Vec3<T> axis{0, 0, 1};
  T majorRadius = 0;   // R: centre to the tube's centre circle
  T minorRadius = -1;  // r: tube radius
};

using Cylinder = CylinderT<float>;
using Cylinderd = CylinderT<double>;
using Cone = ConeT<float>;
using Coned = ConeT<double>;
using Torus = TorusT<float>;
using Torusd = TorusT<double>;

}  // namespace tessera

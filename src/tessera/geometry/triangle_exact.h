// Exact triangle–triangle intersection test — after Devillers & Guigue, "Faster Triangle-Triangle
// Intersection Tests" (INRIA RR-4488, 2002): every decision is the sign of an exact orient3d, or
// of an exact orient2d in the coplanar case (predicates.h), so the answer is the exact answer for
// the real triangles the doubles represent. Derivations in triangle_exact.cpp.
//
// Triangles are CLOSED sets: the convex hull of their three vertices. Touching counts — a shared
// vertex, a shared edge, a vertex on the other's edge or face, edges crossing in one point,
// coplanar triangles meeting only along their boundaries, one inside the other: all true. Vertex
// order and orientation do not matter, and the test is symmetric in a, b.
//
// Zero-area triangles are the sets they are: three collinear vertices make the segment between
// the two extreme ones, three equal vertices a point. They are tested exactly as such (segment
// or point against a triangle, segment, or point): a segment crossing or touching a face is
// true, a point is true exactly when it lies on the other set.
//
// Non-finite input: if any coordinate is NaN or ±∞ the answer is false. The answer is exact in
// orient3d's range (every coordinate 0 or 2^−300 ≤ |x| ≤ 2^300).
//
// Cost: 3 orient3d when b lies strictly on one side of a's plane, 6 when a lies strictly on one
// side of b's plane, otherwise 8 for triangles whose planes cross; coplanar and zero-area cases
// add up to about 25 orient2d (choosing the projection, then the edge tests). Each predicate is a
// filtered double evaluation unless the configuration is (nearly) degenerate.
#pragma once

#include "tessera/geometry/triangle.h"

namespace tessera {

bool testIntersectionExact(const Triangle3d& a, const Triangle3d& b);

}  // namespace tessera

// Exact orientation predicates — Shewchuk, "Adaptive Precision Floating-Point Arithmetic and Fast
// Robust Geometric Predicates" (Discrete Comput. Geom. 18, 1997): a floating-point filter with a
// rigorous error bound, then exact evaluation by floating-point expansion arithmetic (two-sum,
// two-product, grow-expansion, scale-expansion, zero elimination). Written for Tessera; the
// derivations are in predicates.cpp.
//
// Both predicates return a double whose SIGN is exactly the sign of the determinant of the real
// numbers the inputs represent:
//
//   orient2d(a, b, c)    = det | a.x − c.x   a.y − c.y |  = (b − a) × (c − a)
//                              | b.x − c.x   b.y − c.y |
//     > 0 when a, b, c turn counter-clockwise (y up), < 0 clockwise, 0 when collinear.
//
//   orient3d(a, b, c, d) = det | a − d |  = (a − d) · ((b − a) × (c − a))
//                              | b − d |    (rows)
//                              | c − d |
//     > 0 when d lies below the plane of a, b, c, "below" meaning on the side opposite to the
//     normal (b − a) × (c − a), i.e. a, b, c appear counter-clockwise seen from above; < 0 above;
//     0 when the four points are coplanar. Example: orient3d((0,0,0), (1,0,0), (0,1,0),
//     (0,0,−1)) = 1.
//
// The magnitude is the determinant itself when the filter decides (within its error bound) and
// otherwise an approximation of it with the correct sign; only the sign is a contract.
//
// Range of exactness (the expansions need every product of two components to have an exactly
// representable error term, i.e. no underflow, and nothing may overflow): every coordinate is 0
// or has 2^−450 ≤ |x| ≤ 2^450 for orient2d, 2^−300 ≤ |x| ≤ 2^300 for orient3d. Outside that
// range (subnormal or huge finite values) the sign may be wrong.
//
// Non-finite input: if any coordinate is NaN or ±∞ the result is NaN and the *Sign helpers
// return 0.
//
// Cost: the filter is ~20 (2D) / ~50 (3D) flops; the exact path runs only when the filter cannot
// decide (|det| within the error bound: (nearly) collinear / coplanar input) and costs up to a
// few microseconds.
#pragma once

#include "tessera/core/vec.h"

namespace tessera {

double orient2d(Vec2d a, Vec2d b, Vec2d c);
double orient3d(Vec3d a, Vec3d b, Vec3d c, Vec3d d);

// −1, 0 or +1: the exact sign of orient2d / orient3d; 0 for non-finite input.
int orient2dSign(Vec2d a, Vec2d b, Vec2d c);
int orient3dSign(Vec3d a, Vec3d b, Vec3d c, Vec3d d);

}  // namespace tessera

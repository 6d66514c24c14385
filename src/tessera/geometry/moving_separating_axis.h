// Moving convex objects by separating axes — seed 002 §10–11 ("moving objects": with constant
// velocities over [0, TMax], each potential separating axis gives the time interval during
// which the projections overlap; the objects meet in [TFirst, TLast], the intersection of
// those intervals, when it is non-empty and TFirst ≤ TMax).
//
// Along an axis D, A projects to [a0, a1] and B to [b0, b1] at t = 0, and B's interval moves by
// s = D·(vB − vA) per unit time. B below A (b1 < a0) meets it at (a0 − b1)/s and leaves at
// (a1 − b0)/s when s > 0, never when s ≤ 0; B above A symmetrically; overlapping at t = 0 they
// separate at (a1 − b0)/s for s > 0, (a0 − b1)/s for s < 0, never for s = 0. TFirst is the
// latest entry, TLast the earliest exit. The axes are those of the stationary test (the
// orientations do not change: only translations move): for OBBs the 3 + 3 face normals and 9
// edge crosses, for convex polyhedra the face normals and edge-pair crosses; a cross product of
// parallel edges is zero and skipped (the face normals decide such pairs). Closed sets:
// touching counts (TFirst = TLast is a contact).
#pragma once

#include "tessera/geometry/convex_polyhedron.h"
#include "tessera/geometry/obb.h"

namespace tessera {

template <typename T>
struct MovingContact {
  bool intersects = false;  // they meet at some time in [0, t_max]
  T t_first = 0;            // first contact time (0 when overlapping at the start)
  T t_last = 0;             // last contact time (may exceed t_max; +∞ when they never part)
};

template <typename T>
MovingContact<T> findFirstContact(const ObbT<T>& a, const Vec3<T>& velocity_a, const ObbT<T>& b,
                                  const Vec3<T>& velocity_b, T t_max);

template <typename T>
MovingContact<T> findFirstContact(const ConvexPolyhedronT<T>& a, const Vec3<T>& velocity_a,
                                  const ConvexPolyhedronT<T>& b, const Vec3<T>& velocity_b,
                                  T t_max);

}  // namespace tessera

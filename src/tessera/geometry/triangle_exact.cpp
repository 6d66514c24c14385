// Exact triangle–triangle test — after Devillers & Guigue 2002 (see triangle_exact.h).
//
// Notation. V(a, b, c, d) = orient3d(a, b, c, d) = (a − d)·((b − a) × (c − a)); it equals the
// 4 × 4 determinant with rows (a, 1), (b, 1), (c, 1), (d, 1), so it is affine in each argument and
// changes sign when two arguments swap. For a triangle p = (p1, p2, p3) with normal
// n1 = (p2 − p1) × (p3 − p1), f1(x) = V(p1, p2, p3, x) = −n1·(x − p1); likewise f2, n2 for q.
//
// 1. Plane classification: the signs of f1 at q's vertices and of f2 at p's. All three of one
//    triangle strictly on one side of the other's plane: disjoint. All zero: the triangles are
//    coplanar, or one of them has zero area (then every V against its "plane" is 0) — step 3.
// 2. Planes crossing (both triangles proper). The lone vertex p1 of p: one of the vertices
//    lies weakly on side σ of plane q and the other two weakly on side −σ, and p1 is not on the
//    plane together with another vertex. It exists in every remaining sign pattern: a vertex whose
//    nonzero sign neither other vertex shares; else the pattern is (s, s, 0) and p1 is the 0
//    vertex with σ = −s. (Relabelling is cyclic, so f1, f2 do not change.) Then p ∩ plane q is the
//    segment I1 = [i12, i13], i1k the point where the edge p1pk meets plane q (i12 = i13 = p1 when
//    p1 is on the plane), and likewise I2 = [j12, j13] = q ∩ plane p from q's lone vertex q1 with
//    side τ w.r.t. plane p. Both lie on the line L of the two planes, with direction D = n1 × n2,
//    and the triangles meet iff I1 and I2 overlap on L. Three facts, for k, l ∈ {2, 3}:
//      (a) D·(i13 − i12) has the sign σ of f2(p1): with e = i13 − i12 and r = p1 − i12,
//          n1 = λ e × r (λ > 0: i1k − p1 are positive multiples of pk − p1), so
//          D·e = −λ|e|² n2·r = λ|e|² f2(p1). By symmetry D·(j13 − j12) has the sign −τ.
//      (b) V(p1, pk, q1, ql) = (j1l − i1k)·(u × w), u = pk − p1, w = ql − q1: in the 4 × 4 form
//          replace row (pk, 1) by (u, 0), then row (p1, 1) by (i1k, 1) (i1k is p1 + t·u), the same
//          for q, subtract row (i1k, 1) from row (j1l, 1) and expand along the last column.
//      (c) D·(u × w) = (n1·u)(n2·w) − (n1·w)(n2·u) = −(n1·w)(n2·u)
//          = −(f1(q1) − f1(ql))(f2(p1) − f2(pk)), whose factors have the signs τ and σ.
//    Hence sign D·(j1l − i1k) = −στ·sign V(p1, pk, q1, ql). Measured along E = σD, I1 runs from
//    i12 to i13, I2 from j12 to j13 when τ = −σ and from j13 to j12 when τ = σ, and
//    sign E·(j1l − i1k) = −τ·sign V(p1, pk, q1, ql). Overlap (closed: lo1 ≤ hi2 and lo2 ≤ hi1):
//      τ = −σ:  σ·V(p1, p2, q1, q3) ≥ 0  and  σ·V(p1, p3, q1, q2) ≤ 0,
//      τ = σ:   σ·V(p1, p2, q1, q2) ≤ 0  and  σ·V(p1, p3, q1, q3) ≥ 0.
//    Every sign pattern with zeros (a vertex on the other plane, an edge in it) is a case of the
//    above, so touching configurations need no special code.
// 3. Flat cases. Proper/zero-area is decided exactly: the normal's components are the orient2d
//    of the three coordinate projections. Coplanar proper triangles are projected along an axis
//    whose projected orient2d is not 0 (the one of the largest approximate normal component when
//    possible; dropping a coordinate is exact and injective on the plane). A zero-area triangle is
//    the segment between its two extreme vertices along an axis on which they differ (a point if
//    all coincide). Then, all in closed sets:
//      - 2D convex sets are disjoint iff the Minkowski difference misses 0, iff some edge line of
//        it strictly separates 0; its edges are parallel to edges of the two sets, so: iff all of
//        one set lies strictly outside an edge line of the other (for a segment, both sides of its
//        line). Used for triangle–triangle and segment/point–triangle.
//      - segment [a, b] (a ≠ b or a point) against a proper triangle t in 3D: a, b strictly on
//        one side of t's plane: false; both on it: the 2D test; otherwise [a, b] meets the plane
//        in one point X and the three V(a, b, t_i, t_i+1) have the signs of the in-plane
//        orientations of (X, t_i, t_i+1) times one common factor (affinity in the argument of
//        the endpoint that is not X), so X ∈ t iff they are not of mixed strict sign.
//      - two segments (or points): not coplanar (V ≠ 0): false; else projected along an axis that
//        keeps the rank of the four points, and the usual orient2d straddle test, with
//        collinear ones decided by overlap of their coordinate intervals on both axes.
#include "tessera/geometry/triangle_exact.h"

#include <cmath>
#include <utility>

#include "tessera/core/assert.h"
#include "tessera/geometry/predicates.h"

namespace tessera {
namespace {

bool finite(const Triangle3d& t) {
  for (const Vec3d& p : t.v) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
  }
  return true;
}

// The point without coordinate `axis`, in cyclic order (so a normal with a positive component
// along `axis` projects counter-clockwise).
Vec2d project(const Vec3d& p, int axis) {
  switch (axis) {
    case 0:
      return {p.y, p.z};
    case 1:
      return {p.z, p.x};
    default:
      return {p.x, p.y};
  }
}

struct Projection {
  int axis = 2;
  int orientation = 0;  // exact sign of the projected triangle; 0: zero area
};

// An axis along which the triangle projects with nonzero area, the largest approximate normal
// component first; orientation 0 when every projection is flat, i.e. the triangle has zero area.
Projection projectionOf(const Triangle3d& t) {
  const Vec3d n = cross(t.v[1] - t.v[0], t.v[2] - t.v[0]);
  int order[3] = {0, 1, 2};
  const double mag[3] = {std::fabs(n.x), std::fabs(n.y), std::fabs(n.z)};
  if (mag[order[1]] > mag[order[0]]) std::swap(order[0], order[1]);
  if (mag[order[2]] > mag[order[1]]) std::swap(order[1], order[2]);
  if (mag[order[1]] > mag[order[0]]) std::swap(order[0], order[1]);
  for (int axis : order) {
    const int o = orient2dSign(project(t.v[0], axis), project(t.v[1], axis), project(t.v[2], axis));
    if (o != 0) return {axis, o};
  }
  return {};
}

// A zero-area triangle as the segment [s0, s1] (s0 == s1: a point). Along an axis where the
// collinear vertices differ their order is their order on the line.
void extremes(const Triangle3d& t, Vec3d& s0, Vec3d& s1) {
  s0 = s1 = t.v[0];
  for (int axis = 0; axis < 3; ++axis) {
    int lo = 0, hi = 0;
    for (int i = 1; i < 3; ++i) {
      if (t.v[i][axis] < t.v[lo][axis]) lo = i;
      if (t.v[i][axis] > t.v[hi][axis]) hi = i;
    }
    if (t.v[lo][axis] != t.v[hi][axis]) {
      s0 = t.v[lo];
      s1 = t.v[hi];
      return;
    }
  }
}

// ---- 2D, exact orient2d only ----

// Every point strictly outside the edge (p, q) of a polygon of orientation o (±1).
bool allOutside(Vec2d p, Vec2d q, int o, const Vec2d* pts, int n) {
  for (int i = 0; i < n; ++i) {
    if (o * orient2dSign(p, q, pts[i]) >= 0) return false;
  }
  return true;
}

bool triangles2d(const Vec2d (&t)[3], int ot, const Vec2d (&u)[3], int ou) {
  for (int i = 0; i < 3; ++i) {
    if (allOutside(t[i], t[(i + 1) % 3], ot, u, 3)) return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (allOutside(u[i], u[(i + 1) % 3], ou, t, 3)) return false;
  }
  return true;
}

// Segment [a, b] (a == b allowed) against the proper triangle t of orientation ot.
bool segmentTriangle2d(Vec2d a, Vec2d b, const Vec2d (&t)[3], int ot) {
  const Vec2d s[2] = {a, b};
  for (int i = 0; i < 3; ++i) {
    if (allOutside(t[i], t[(i + 1) % 3], ot, s, 2)) return false;
  }
  const int o0 = orient2dSign(a, b, t[0]);
  const int o1 = orient2dSign(a, b, t[1]);
  const int o2 = orient2dSign(a, b, t[2]);
  return !(o0 != 0 && o0 == o1 && o1 == o2);
}

bool intervalsOverlap(double a0, double a1, double b0, double b1) {
  if (a0 > a1) std::swap(a0, a1);
  if (b0 > b1) std::swap(b0, b1);
  return a0 <= b1 && b0 <= a1;
}

// Closed segments [a, b], [c, d]; either may be a point.
bool segments2d(Vec2d a, Vec2d b, Vec2d c, Vec2d d) {
  const int o1 = orient2dSign(a, b, c), o2 = orient2dSign(a, b, d);
  if (o1 != 0 && o1 == o2) return false;
  const int o3 = orient2dSign(c, d, a), o4 = orient2dSign(c, d, b);
  if (o3 != 0 && o3 == o4) return false;
  if (o1 != 0 || o2 != 0 || o3 != 0 || o4 != 0) return true;
  // All four points on one line (or points): overlap along the line = overlap of both
  // coordinate projections (at least one of them is injective on the line).
  return intervalsOverlap(a.x, b.x, c.x, d.x) && intervalsOverlap(a.y, b.y, c.y, d.y);
}

// ---- 3D ----

// Segment [a, b] (a == b allowed) against the proper triangle t.
bool segmentTriangle3d(const Vec3d& a, const Vec3d& b, const Triangle3d& t, Projection pt) {
  const int sa = orient3dSign(t.v[0], t.v[1], t.v[2], a);
  const int sb = orient3dSign(t.v[0], t.v[1], t.v[2], b);
  if (sa != 0 && sa == sb) return false;
  if (sa == 0 && sb == 0) {
    const Vec2d t2[3] = {project(t.v[0], pt.axis), project(t.v[1], pt.axis),
                         project(t.v[2], pt.axis)};
    return segmentTriangle2d(project(a, pt.axis), project(b, pt.axis), t2, pt.orientation);
  }
  bool positive = false, negative = false;
  for (int i = 0; i < 3; ++i) {
    const int o = orient3dSign(a, b, t.v[i], t.v[(i + 1) % 3]);
    positive |= o > 0;
    negative |= o < 0;
  }
  return !(positive && negative);
}

// Closed segments [a, b], [c, d] in 3D; either may be a point.
bool segments3d(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  if (orient3dSign(a, b, c, d) != 0) return false;
  const Vec3d p[4] = {a, b, c, d};
  // An axis whose projection is injective on the affine hull of the four (coplanar) points:
  // one keeping a non-collinear triple non-collinear, else (all collinear) one keeping two
  // distinct points distinct, else (all equal) any.
  static constexpr int kTriples[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  int axis = -1;
  for (int k = 0; k < 3 && axis < 0; ++k) {
    for (const auto& tr : kTriples) {
      if (orient2dSign(project(p[tr[0]], k), project(p[tr[1]], k), project(p[tr[2]], k)) != 0) {
        axis = k;
        break;
      }
    }
  }
  for (int k = 0; k < 3 && axis < 0; ++k) {
    for (int i = 1; i < 4; ++i) {
      if (!(project(p[i], k) == project(p[0], k))) {
        axis = k;
        break;
      }
    }
  }
  if (axis < 0) return true;  // four equal points
  return segments2d(project(a, axis), project(b, axis), project(c, axis), project(d, axis));
}

// Index of the lone vertex and its side (see the file comment, step 2).
int loneVertex(const int (&s)[3], int& side) {
  for (int k = 0; k < 3; ++k) {
    if (s[k] != 0 && s[(k + 1) % 3] != s[k] && s[(k + 2) % 3] != s[k]) {
      side = s[k];
      return k;
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (s[k] == 0) {
      side = -s[(k + 1) % 3];
      return k;
    }
  }
  TESSERA_ASSERT(false, "loneVertex: sign pattern of one strict side or all zero");
  side = 0;
  return 0;
}

// Proper triangles whose planes cross: sp = signs of p's vertices w.r.t. plane q (f2),
// sq = signs of q's vertices w.r.t. plane p (f1). Step 2 of the file comment.
bool crossingPlanes(const Triangle3d& p, const int (&sp)[3], const Triangle3d& q,
                    const int (&sq)[3]) {
  int sigma = 0, tau = 0;
  const int i = loneVertex(sp, sigma);
  const int j = loneVertex(sq, tau);
  const Vec3d& p1 = p.v[i];
  const Vec3d& p2 = p.v[(i + 1) % 3];
  const Vec3d& p3 = p.v[(i + 2) % 3];
  const Vec3d& q1 = q.v[j];
  const Vec3d& q2 = q.v[(j + 1) % 3];
  const Vec3d& q3 = q.v[(j + 2) % 3];
  if (tau == -sigma) {
    return sigma * orient3dSign(p1, p2, q1, q3) >= 0 && sigma * orient3dSign(p1, p3, q1, q2) <= 0;
  }
  return sigma * orient3dSign(p1, p2, q1, q2) <= 0 && sigma * orient3dSign(p1, p3, q1, q3) >= 0;
}

bool allSameStrict(const int (&s)[3]) {
  return s[0] != 0 && s[0] == s[1] && s[1] == s[2];
}
bool allZero(const int (&s)[3]) {
  return s[0] == 0 && s[1] == 0 && s[2] == 0;
}

}  // namespace

bool testIntersectionExact(const Triangle3d& a, const Triangle3d& b) {
  if (!finite(a) || !finite(b)) return false;
  int sb[3];  // b's vertices against a's plane
  for (int j = 0; j < 3; ++j) sb[j] = orient3dSign(a.v[0], a.v[1], a.v[2], b.v[j]);
  if (allSameStrict(sb)) return false;
  int sa[3];  // a's vertices against b's plane
  for (int i = 0; i < 3; ++i) sa[i] = orient3dSign(b.v[0], b.v[1], b.v[2], a.v[i]);
  if (allSameStrict(sa)) return false;
  // A zero-area triangle makes every sign against its plane 0, so here both are proper.
  if (!allZero(sa) && !allZero(sb)) return crossingPlanes(a, sa, b, sb);

  const Projection pa = projectionOf(a);
  const Projection pb = projectionOf(b);
  if (pa.orientation != 0 && pb.orientation != 0) {  // coplanar
    const int k = pa.axis;
    const Vec2d a2[3] = {project(a.v[0], k), project(a.v[1], k), project(a.v[2], k)};
    const Vec2d b2[3] = {project(b.v[0], k), project(b.v[1], k), project(b.v[2], k)};
    const int ob = orient2dSign(b2[0], b2[1], b2[2]);
    TESSERA_ASSERT(ob != 0, "coplanar proper triangles project with nonzero area");
    return triangles2d(a2, pa.orientation, b2, ob);
  }
  Vec3d s0, s1;
  if (pa.orientation != 0) {
    extremes(b, s0, s1);
    return segmentTriangle3d(s0, s1, a, pa);
  }
  if (pb.orientation != 0) {
    extremes(a, s0, s1);
    return segmentTriangle3d(s0, s1, b, pb);
  }
  Vec3d t0, t1;
  extremes(a, s0, s1);
  extremes(b, t0, t1);
  return segments3d(s0, s1, t0, t1);
}

}  // namespace tessera

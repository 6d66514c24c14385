// Separating-axis tests — seed 002 §9–11. See separating_axis.h for the axes, the closed-set
// convention and the numerics.
#include "tessera/geometry/separating_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tessera/core/assert.h"
#include "tessera/geometry/distance.h"

namespace tessera {
namespace {

// ---- 2D ----

// Outward normal of the CCW edge e: e turned clockwise by 90°.
Vec2d outwardNormal(Vec2d e) {
  return {e.y, -e.x};
}

void interval(std::span<const Vec2d> p, Vec2d d, double& lo, double& hi) {
  lo = hi = dot(d, p[0]);
  for (size_t i = 1; i < p.size(); ++i) {
    const double s = dot(d, p[i]);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
}

// True when an edge normal of p separates p and q (direct: full scans).
bool separatedByEdgesOf(std::span<const Vec2d> p, std::span<const Vec2d> q) {
  for (size_t i1 = 0, i0 = p.size() - 1; i1 < p.size(); i0 = i1, ++i1) {
    const Vec2d d = outwardNormal(p[i1] - p[i0]);
    double lo0, hi0, lo1, hi1;
    interval(p, d, lo0, hi0);
    interval(q, d, lo1, hi1);
    if (hi1 < lo0 || hi0 < lo1) return true;
  }
  return false;
}

// Same with the seed's shortcut: p's interval along its own outward normal D ends at
// D·p[i1] (convexity), so only q's minimum matters — found in O(log m).
bool separatedByEdgesOfLog(std::span<const Vec2d> p, std::span<const Vec2d> q) {
  for (size_t i1 = 0, i0 = p.size() - 1; i1 < p.size(); i0 = i1, ++i1) {
    const Vec2d d = outwardNormal(p[i1] - p[i0]);
    const size_t k = extremeIndex(q, -d);
    if (dot(d, q[k] - p[i1]) > 0) return true;
  }
  return false;
}

// ---- 3D helpers ----

template <typename T>
void interval(const Vec3<T>* p, size_t n, const Vec3<T>& l, T& lo, T& hi) {
  lo = hi = dot(l, p[0]);
  for (size_t i = 1; i < n; ++i) {
    const T s = dot(l, p[i]);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
}

template <typename T>
bool separatedAlong(const Vec3<T>& l, const Vec3<T>* p, size_t np, const Vec3<T>* q, size_t nq) {
  T lo0, hi0, lo1, hi1;
  interval(p, np, l, lo0, hi0);
  interval(q, nq, l, lo1, hi1);
  return hi1 < lo0 || hi0 < lo1;
}

template <typename T>
Vec3<T> edge(const TriangleT<T>& t, int i) {
  return t.v[(i + 1) % 3] - t.v[i];
}

// The triangle's vertices w (relative to the box centre) against the box's interval
// [−r, r], r = Σ e_k |A_k·L|: the support function of the box along L.
template <typename T>
bool separatedFromBox(const Vec3<T>& l, const Vec3<T> (&w)[3], const ObbT<T>& b) {
  T lo, hi;
  interval(w, 3, l, lo, hi);
  const T r = b.projectedRadius(l);
  return lo > r || hi < -r;
}

}  // namespace

// ---- 2D convex polygons ----

bool testIntersection(std::span<const Vec2d> a, std::span<const Vec2d> b) {
  if (a.empty() || b.empty()) return false;
  return !separatedByEdgesOf(a, b) && !separatedByEdgesOf(b, a);
}

// The edge directions e_i = V(i+1) − V(i) of a convex CCW polygon turn counter-clockwise, their
// angles θ_i measured from e_0 increasing from θ_0 = 0 to below 2π, each step below π. Vertex i
// maximises d·V exactly when its incoming edge rises along d (d·e_{i−1} > 0) and its outgoing
// edge does not (d·e_i ≤ 0); the directions with d·e > 0 are the open half-turn before
// φ = angle of perp(d) = (−d.y, d.x), so i is the first edge with θ_i ≥ φ (vertex 0 if none):
// θ_{i−1} < φ ≤ θ_i < θ_{i−1} + π. "θ_i ≥ φ" is monotone in i, so bisection finds it in
// O(log n) orientation tests. Angles are compared without trigonometry: the half-turn
// (0 for [0, π) from e_0, 1 for [π, 2π)) first, then the sign of the 2D cross product.
// This replaces the seed's three-index bisection, whose middle index for i0 == i1 wraps and
// whose loop needs strict convexity to terminate. Rounding can only make the predicate
// non-monotone for nearly parallel edges; a final hill climb along the boundary (strictly
// increasing d·V, so at most n steps, O(1) in practice) makes the result a local, hence by
// convexity global, maximum of the computed values.
size_t extremeIndex(std::span<const Vec2d> polygon, Vec2d d) {
  const size_t n = polygon.size();
  TESSERA_ASSERT(n > 0, "extremeIndex of an empty polygon");
  if (n <= 1) return 0;
  auto edgeAt = [&](size_t i) { return polygon[i + 1 == n ? 0 : i + 1] - polygon[i]; };
  const Vec2d r = edgeAt(0);
  auto half = [&](Vec2d v) {
    const double c = cross(r, v);
    return (c > 0 || (c == 0 && dot(r, v) > 0)) ? 0 : 1;
  };
  auto angleBefore = [&](Vec2d u, Vec2d v) {  // θ(u) < θ(v), both measured from r
    const int hu = half(u), hv = half(v);
    return hu != hv ? hu < hv : cross(u, v) > 0;
  };
  const Vec2d target{-d.y, d.x};
  size_t lo = 0, hi = n;  // first index with θ ≥ φ lies in [lo, hi]; n means none
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (angleBefore(edgeAt(mid), target))
      lo = mid + 1;
    else
      hi = mid;
  }
  size_t best = lo == n ? 0 : lo;
  double fBest = dot(d, polygon[best]);
  for (size_t steps = 0; steps < n; ++steps) {
    const size_t next = best + 1 == n ? 0 : best + 1, prev = best == 0 ? n - 1 : best - 1;
    const double fNext = dot(d, polygon[next]), fPrev = dot(d, polygon[prev]);
    if (fNext > fBest) {
      best = next;
      fBest = fNext;
    } else if (fPrev > fBest) {
      best = prev;
      fBest = fPrev;
    } else {
      break;
    }
  }
  return best;
}

bool testIntersectionLog(std::span<const Vec2d> a, std::span<const Vec2d> b) {
  if (a.empty() || b.empty()) return false;
  return !separatedByEdgesOfLog(a, b) && !separatedByEdgesOfLog(b, a);
}

// ---- OBB–OBB ----

template <typename T>
bool testIntersection(const ObbT<T>& a, const ObbT<T>& b) {
  if (a.isEmpty() || b.isEmpty()) return false;
  constexpr T kEps = T(64) * std::numeric_limits<T>::epsilon();
  T r[3][3], absR[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r[i][j] = dot(a.axis[i], b.axis[j]);
      absR[i][j] = std::abs(r[i][j]) + kEps;
    }
  }
  const Vec3<T> t = a.toLocal(b.center);
  const Vec3<T>& ea = a.extent;
  const Vec3<T>& eb = b.extent;
  // L = A_i: |t_i| against a_i + Σ_j b_j |R_ij|.
  for (int i = 0; i < 3; ++i) {
    const T rb = eb[0] * absR[i][0] + eb[1] * absR[i][1] + eb[2] * absR[i][2];
    if (std::abs(t[i]) > ea[i] + rb) return false;
  }
  // L = B_j: |Σ_i t_i R_ij| against Σ_i a_i |R_ij| + b_j.
  for (int j = 0; j < 3; ++j) {
    const T ra = ea[0] * absR[0][j] + ea[1] * absR[1][j] + ea[2] * absR[2][j];
    const T tl = t[0] * r[0][j] + t[1] * r[1][j] + t[2] * r[2][j];
    if (std::abs(tl) > ra + eb[j]) return false;
  }
  // L = A_i × B_j. With (i, i1, i2) and (j, j1, j2) cyclic: in A's frame L has components
  // L_i1 = −R_i2j, L_i2 = R_i1j (A_i × A_i1 = A_i2), so t·L = t_i2 R_i1j − t_i1 R_i2j and
  // r_A = a_i1 |R_i2j| + a_i2 |R_i1j|; in B's frame likewise L_j1 = A_i·(B_j × B_j1) = R_ij2,
  // L_j2 = −R_ij1, so r_B = b_j1 |R_ij2| + b_j2 |R_ij1|.
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const T ra = ea[i1] * absR[i2][j] + ea[i2] * absR[i1][j];
      const T rb = eb[j1] * absR[i][j2] + eb[j2] * absR[i][j1];
      if (std::abs(t[i2] * r[i1][j] - t[i1] * r[i2][j]) > ra + rb) return false;
    }
  }
  return true;
}

// Box coordinates of the support feature of `box` along d (the points maximising d·x): a
// vertex, or an edge or face where an axis is within kEps of orthogonal to d; free coordinates
// are set nearest to `towards` (box coordinates of a point) so that the point is as central to
// the contact as the feature allows.
template <typename T>
Vec3<T> supportFeaturePoint(const ObbT<T>& box, const Vec3<T>& d, const Vec3<T>& towards) {
  constexpr T kEps = T(64) * std::numeric_limits<T>::epsilon();
  Vec3<T> q;
  for (int k = 0; k < 3; ++k) {
    const T s = dot(box.axis[k], d);
    q[k] = std::abs(s) <= kEps ? std::clamp(towards[k], -box.extent[k], box.extent[k])
                               : (s > 0 ? box.extent[k] : -box.extent[k]);
  }
  return q;
}

template <typename T>
std::optional<Contact<T>> findIntersection(const ObbT<T>& a, const ObbT<T>& b) {
  if (!testIntersection(a, b)) return std::nullopt;
  constexpr T kThin2 =
      T(256) * std::numeric_limits<T>::epsilon() * std::numeric_limits<T>::epsilon();
  const Vec3<T> delta = b.center - a.center;
  T depth = std::numeric_limits<T>::infinity();
  Vec3<T> n{0, 0, 1};
  int kind = 0, ia = 0, jb = 0;
  // An edge–edge axis must beat the faces by more than rounding: A_i × B_j of (nearly) parallel
  // frames is (nearly) a face axis, and its support edges would give a worse point.
  const T margin = T(8) * std::numeric_limits<T>::epsilon() *
                   (a.extent[0] + a.extent[1] + a.extent[2] + b.extent[0] + b.extent[1] +
                    b.extent[2] + std::abs(delta[0]) + std::abs(delta[1]) + std::abs(delta[2]));
  auto consider = [&](const Vec3<T>& u, int k, int i, int j) {
    const T s = dot(delta, u);
    const T overlap = a.projectedRadius(u) + b.projectedRadius(u) - std::abs(s);
    if (!(overlap < (k == 2 && kind != 2 ? depth - margin : depth))) return;
    depth = overlap;
    n = s >= 0 ? u : -u;
    kind = k, ia = i, jb = j;
  };
  for (int i = 0; i < 3; ++i) consider(a.axis[i], 0, i, 0);
  for (int j = 0; j < 3; ++j) consider(b.axis[j], 1, 0, j);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Vec3<T> c = cross(a.axis[i], b.axis[j]);
      const T cc = dot(c, c);
      if (cc > kThin2) consider(c / std::sqrt(cc), 2, i, j);
    }
  }
  Vec3<T> x;
  if (kind == 0) {
    x = b.toWorld(supportFeaturePoint(b, -n, b.toLocal(a.center)));
  } else if (kind == 1) {
    x = a.toWorld(supportFeaturePoint(a, n, a.toLocal(b.center)));
  } else {
    Vec3<T> qa = supportFeaturePoint(a, n, Vec3<T>{}), qb = supportFeaturePoint(b, -n, Vec3<T>{});
    Vec3<T> qa1 = qa, qb1 = qb;
    qa[ia] = -a.extent[ia], qa1[ia] = a.extent[ia];
    qb[jb] = -b.extent[jb], qb1[jb] = b.extent[jb];
    const DistanceResult<T> d = distance(SegmentT<T>{a.toWorld(qa), a.toWorld(qa1)},
                                         SegmentT<T>{b.toWorld(qb), b.toWorld(qb1)});
    x = (d.closest[0] + d.closest[1]) * T(0.5);
  }
  const T top = dot(n, a.center) + a.projectedRadius(n);
  const T bottom = dot(n, b.center) - b.projectedRadius(n);
  return Contact<T>{x + n * ((top + bottom) / 2 - dot(n, x)), n, std::max(depth, T(0))};
}

// ---- Triangle–triangle ----

template <typename T>
bool testIntersection(const TriangleT<T>& a, const TriangleT<T>& b) {
  const Vec3<T> na = a.normalTimesTwiceArea(), nb = b.normalTimesTwiceArea();
  if (separatedAlong(na, a.v, 3, b.v, 3) || separatedAlong(nb, a.v, 3, b.v, 3)) return false;
  Vec3<T> ea[3], eb[3];
  for (int i = 0; i < 3; ++i) {
    ea[i] = edge(a, i);
    eb[i] = edge(b, i);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (separatedAlong(cross(ea[i], eb[j]), a.v, 3, b.v, 3)) return false;
  // In-plane edge normals: decisive for coplanar pairs (see the header).
  const Vec3<T> n = lengthSquared(na) >= lengthSquared(nb) ? na : nb;
  for (int i = 0; i < 3; ++i) {
    if (separatedAlong(cross(n, ea[i]), a.v, 3, b.v, 3)) return false;
    if (separatedAlong(cross(n, eb[i]), a.v, 3, b.v, 3)) return false;
  }
  return true;
}

template <typename T>
std::optional<SegmentT<T>> findIntersection(const TriangleT<T>& a, const TriangleT<T>& b,
                                            bool* coplanar) {
  if (coplanar) *coplanar = false;
  if (!testIntersection(a, b)) return std::nullopt;
  // The plane comes from the better-conditioned triangle (the larger height over its longest
  // edge): a sliver's normal is the cross product of nearly parallel edges, and clipping by
  // its plane could give points off both triangles.
  auto flatness = [](const TriangleT<T>& t) {
    const T l =
        std::max({lengthSquared(edge(t, 0)), lengthSquared(edge(t, 1)), lengthSquared(edge(t, 2))});
    return l > T(0) ? lengthSquared(t.normalTimesTwiceArea()) / (l * l) : T(0);
  };
  const TriangleT<T>* p = &a;
  const TriangleT<T>* q = &b;
  if (flatness(a) > flatness(b)) std::swap(p, q);
  const Vec3<T> nq = q->normalTimesTwiceArea();
  if (lengthSquared(nq) == T(0)) {  // both degenerate: not supported, reported as coplanar
    if (coplanar) *coplanar = true;
    return std::nullopt;
  }
  // S = p ∩ plane(q): p's vertices on the plane and crossings of edges with ends of opposite
  // sign. A triangle meets a plane it does not lie in along at most one segment, so at most
  // two points arise (two crossings; one vertex and one crossing; two vertices).
  T s[3];
  for (int i = 0; i < 3; ++i) s[i] = dot(nq, p->v[i] - q->v[0]);
  Vec3<T> pts[3];
  int count = 0;
  if (s[0] == T(0) && s[1] == T(0) && s[2] == T(0)) {
    if (!p->isDegenerate()) {
      if (coplanar) *coplanar = true;
      return std::nullopt;
    }
    // A segment lying in q's plane: its two farthest vertices.
    int bi = 0;
    T best = T(-1);
    for (int i = 0; i < 3; ++i) {
      const T l = lengthSquared(edge(*p, i));
      if (l > best) best = l, bi = i;
    }
    pts[count++] = p->v[bi];
    pts[count++] = p->v[(bi + 1) % 3];
  } else {
    for (int i = 0; i < 3; ++i)
      if (s[i] == T(0)) pts[count++] = p->v[i];
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if ((s[i] < T(0) && s[j] > T(0)) || (s[i] > T(0) && s[j] < T(0)))
        pts[count++] = p->v[i] + (p->v[j] - p->v[i]) * (s[i] / (s[i] - s[j]));
    }
    if (count == 0) {  // all on one side as computed, touching by the test: nearest vertex
      int bi = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(s[i]) < std::abs(s[bi])) bi = i;
      pts[count++] = p->v[bi];
    }
  }
  const Vec3<T> p0 = pts[0], p1 = count > 1 ? pts[1] : pts[0];
  // Cyrus–Beck: g_j(t) = m_j·(x(t) − q_j) ≤ 0 with m_j = f_j × n_q, outward for q's winding.
  T tlo = 0, thi = 1;
  bool empty = false;
  Vec3<T> m[3];
  for (int j = 0; j < 3; ++j) {
    m[j] = cross(edge(*q, j), nq);
    const T g0 = dot(m[j], p0 - q->v[j]), g1 = dot(m[j], p1 - q->v[j]);
    if (g0 <= T(0) && g1 <= T(0)) continue;
    if (g0 > T(0) && g1 > T(0)) {
      empty = true;
      continue;
    }
    const T tc = g0 / (g0 - g1);
    if (g0 > T(0))
      tlo = std::max(tlo, tc);
    else
      thi = std::min(thi, tc);
  }
  if (!empty && tlo <= thi) {
    const Vec3<T> d = p1 - p0;
    return SegmentT<T>{p0 + d * tlo, p0 + d * thi};
  }
  // Empty by rounding although the test reports contact: the candidate with least violation.
  auto violation = [&](const Vec3<T>& x) {
    T v = std::numeric_limits<T>::lowest();
    for (int j = 0; j < 3; ++j) v = std::max(v, dot(m[j], x - q->v[j]) / length(m[j]));
    return v;
  };
  const T tm = std::clamp((tlo + thi) / T(2), T(0), T(1));
  Vec3<T> best = p0;
  for (const Vec3<T>& x : {p1, p0 + (p1 - p0) * tm})
    if (violation(x) < violation(best)) best = x;
  return SegmentT<T>{best, best};
}

// ---- Triangle–OBB ----

template <typename T>
bool testIntersection(const TriangleT<T>& t, const ObbT<T>& b) {
  if (b.isEmpty()) return false;
  const Vec3<T> w[3] = {t.v[0] - b.center, t.v[1] - b.center, t.v[2] - b.center};
  for (int k = 0; k < 3; ++k)
    if (separatedFromBox(b.axis[k], w, b)) return false;
  if (separatedFromBox(t.normalTimesTwiceArea(), w, b)) return false;
  for (int i = 0; i < 3; ++i) {
    const Vec3<T> e = w[(i + 1) % 3] - w[i];
    for (int k = 0; k < 3; ++k)
      if (separatedFromBox(cross(e, b.axis[k]), w, b)) return false;
  }
  return true;
}

// ---- Convex polyhedra ----

template <typename T>
bool testIntersection(const ConvexPolyhedronT<T>& a, const ConvexPolyhedronT<T>& b) {
  if (a.vertices.empty() || b.vertices.empty()) return false;
  const Vec3<T>* pa = a.vertices.data();
  const Vec3<T>* pb = b.vertices.data();
  const size_t na = a.vertices.size(), nb = b.vertices.size();
  for (const PlaneT<T>& pl : a.planes)
    if (separatedAlong(pl.normal, pa, na, pb, nb)) return false;
  for (const PlaneT<T>& pl : b.planes)
    if (separatedAlong(pl.normal, pa, na, pb, nb)) return false;
  for (const auto& [i0, i1] : a.edges) {
    const Vec3<T> e = pa[i1] - pa[i0];
    for (const auto& [j0, j1] : b.edges) {
      const Vec3<T> l = cross(e, pb[j1] - pb[j0]);
      if (lengthSquared(l) == T(0)) continue;  // parallel edges: no axis (would not separate)
      if (separatedAlong(l, pa, na, pb, nb)) return false;
    }
  }
  return true;
}

#define TESSERA_SAT_INSTANTIATE(T)                                                               \
  template bool testIntersection(const ObbT<T>&, const ObbT<T>&);                                \
  template std::optional<Contact<T>> findIntersection(const ObbT<T>&, const ObbT<T>&);           \
  template bool testIntersection(const TriangleT<T>&, const TriangleT<T>&);                      \
  template std::optional<SegmentT<T>> findIntersection(const TriangleT<T>&, const TriangleT<T>&, \
                                                       bool*);                                   \
  template bool testIntersection(const TriangleT<T>&, const ObbT<T>&);                           \
  template bool testIntersection(const ConvexPolyhedronT<T>&, const ConvexPolyhedronT<T>&);
TESSERA_SAT_INSTANTIATE(float)
TESSERA_SAT_INSTANTIATE(double)
#undef TESSERA_SAT_INSTANTIATE

}  // namespace tessera

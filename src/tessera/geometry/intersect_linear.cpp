// Line/ray/segment, plane and solid-pair intersection queries — seed 002 §8–11; see the header
// for the conventions. Sources of the individual algorithms are named above each one.
#include "tessera/geometry/intersect_linear.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "tessera/geometry/distance.h"

namespace tessera {
namespace {

template <typename T>
constexpr T kInf = std::numeric_limits<T>::infinity();

template <typename T>
std::optional<LinearHit<T>> wholeInterval(const LinearT<T>& l) {
  return LinearHit<T>{l.tmin, l.tmax};
}

// Clip [t0, t1] to the component's interval; none when the result is empty or NaN.
template <typename T>
std::optional<LinearHit<T>> clipTo(const LinearT<T>& l, T t0, T t1) {
  t0 = std::max(t0, l.tmin);
  t1 = std::min(t1, l.tmax);
  if (!(t0 <= t1)) return std::nullopt;
  return LinearHit<T>{t0, t1};
}

// ---- plane -------------------------------------------------------------------------------------
// s(t) = n·(o + t d) − dp = s0 + t·nd is affine in t, so it has a zero on [tmin, tmax] exactly
// when its values at the two ends are not both > 0 or both < 0. An infinite end takes the sign
// of nd (or of s0 when nd = 0). No division: the find divides only after this decision.
template <typename T>
struct PlaneLine {
  T s0, nd;
  bool hit;
};

template <typename T>
T planeValueAt(T s0, T nd, T t) {
  if (std::isinf(t)) return nd == 0 ? s0 : (nd > 0) == (t > 0) ? kInf<T> : -kInf<T>;
  return s0 + t * nd;
}

template <typename T>
PlaneLine<T> planeDecision(const LinearT<T>& l, const PlaneT<T>& p) {
  PlaneLine<T> r{dot(p.normal, l.origin) - p.d, dot(p.normal, l.direction), false};
  if (!l.isUsable() || !p.isValid() || !std::isfinite(r.s0) || !std::isfinite(r.nd)) return r;
  const T a = planeValueAt(r.s0, r.nd, l.tmin), b = planeValueAt(r.s0, r.nd, l.tmax);
  r.hit = !((a > 0 && b > 0) || (a < 0 && b < 0));
  return r;
}

// ---- sphere ------------------------------------------------------------------------------------
// With Δ = o − c and a = d·d, the squared distance |Δ + t d|² is smallest at tc = −(d·Δ)/a;
// clamped to the interval that is t*, and the component meets the ball iff |Δ + t* d|² ≤ r².
// The find then solves |Δ + t d|² = r²: t = tc ± sqrt((r² − h²)/a) with h² = |Δ + tc d|², the
// squared distance of the line to the centre — computed from the closest point rather than as
// b² − ac to avoid the cancellation of the textbook discriminant far from the sphere.
template <typename T>
struct SphereApproach {
  Vec3<T> delta;
  T a, tc, tStar;
  bool hit;
};

template <typename T>
SphereApproach<T> sphereDecision(const LinearT<T>& l, const SphereT<T>& s) {
  SphereApproach<T> r{l.origin - s.center, dot(l.direction, l.direction), 0, 0, false};
  if (!l.isUsable() || !(s.radius >= 0)) return r;
  if (r.a == 0) {
    r.hit = lengthSquared(r.delta) <= s.radius * s.radius;
    return r;
  }
  r.tc = -dot(l.direction, r.delta) / r.a;
  r.tStar = std::clamp(r.tc, l.tmin, l.tmax);
  r.hit = lengthSquared(r.delta + l.direction * r.tStar) <= s.radius * s.radius;
  return r;
}

// ---- slabs -------------------------------------------------------------------------------------
// Kay–Kajiya slab method: on each axis the component is inside the slab lo ≤ x ≤ hi for t
// between (lo − o)/d and (hi − o)/d; a zero direction component (also −0) is inside for all t
// or for none. Division (not a reciprocal) keeps the parameters correctly rounded.
template <typename T>
std::optional<LinearHit<T>> clipSlabs(const Vec3<T>& o, const Vec3<T>& d, const Vec3<T>& lo,
                                      const Vec3<T>& hi, T t0, T t1) {
  for (int i = 0; i < 3; ++i) {
    if (!(lo[i] <= hi[i])) return std::nullopt;  // empty or NaN
    if (d[i] == 0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return std::nullopt;
      continue;
    }
    T a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (!(t0 <= t1)) return std::nullopt;
  }
  return LinearHit<T>{t0, t1};
}

// ---- triangle ----------------------------------------------------------------------------------
// Woop, Benthin, Wald, "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013 (and pbrt-v4's
// IntersectTriangle). The component is sheared so that it runs along +z through the origin; the
// triangle's 2D edge functions U, V, W (weights of v0, v1, v2) are then evaluated from per-vertex
// transformed coordinates only. A shared edge is evaluated from the same two transformed vertices
// in both triangles, with the same products, so its edge function is exactly negated in the
// neighbour: a component through the edge hits at least one of them (watertight). An edge
// function that rounds to zero is recomputed in the wider type (for float, exactly: the products
// of two floats are exact in double; pbrt-v4 does the same, for all three edges at once —
// here per edge, so an edge's value never depends on the third vertex). Two-sided: all of U, V, W ≥
// 0 or all ≤ 0. The edges are closed (a hit exactly on an edge counts). The decision on t is made
// without division: t = T/det ∈ [tmin, tmax] ⟺ tmin·det ≤ T ≤ tmax·det (det > 0; reversed for det <
// 0).
template <typename T>
using Wider = std::conditional_t<std::is_same_v<T, float>, double, long double>;

template <typename T>
struct TriangleSetup {
  T u, v, w, det, tScaled;
  bool hit;
};

template <typename T>
TriangleSetup<T> triangleDecision(const LinearT<T>& l, const TriangleT<T>& tri) {
  TriangleSetup<T> r{0, 0, 0, 0, 0, false};
  if (!l.isUsable()) return r;
  const Vec3<T>& d = l.direction;
  const T ax_ = std::abs(d.x), ay_ = std::abs(d.y), az_ = std::abs(d.z);
  int kz = ax_ >= ay_ ? (ax_ >= az_ ? 0 : 2) : (ay_ >= az_ ? 1 : 2);
  if (d[kz] == 0) return r;  // zero direction
  int kx = (kz + 1) % 3, ky = (kx + 1) % 3;
  if (d[kz] < 0) std::swap(kx, ky);  // keep the winding
  const T sx = d[kx] / d[kz], sy = d[ky] / d[kz], sz = T(1) / d[kz];
  T px[3], py[3], pz[3];
  for (int i = 0; i < 3; ++i) {
    const Vec3<T> p = tri.v[i] - l.origin;
    px[i] = p[kx] - sx * p[kz];
    py[i] = p[ky] - sy * p[kz];
    pz[i] = sz * p[kz];
  }
  // Edge functions: weight of vertex i is the edge (i+1, i+2).
  // Each edge is recomputed on its own, so its value depends on its two vertices only.
  T e[3];
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    e[i] = px[k] * py[j] - py[k] * px[j];
    if (e[i] == 0) {
      using W = Wider<T>;
      e[i] = static_cast<T>(W(px[k]) * W(py[j]) - W(py[k]) * W(px[j]));
    }
  }
  r.u = e[0];
  r.v = e[1];
  r.w = e[2];
  if ((e[0] < 0 || e[1] < 0 || e[2] < 0) && (e[0] > 0 || e[1] > 0 || e[2] > 0)) return r;
  r.det = e[0] + e[1] + e[2];
  if (!(r.det != 0) || !std::isfinite(r.det)) return r;  // degenerate, parallel or NaN
  r.tScaled = e[0] * pz[0] + e[1] * pz[1] + e[2] * pz[2];
  if (!std::isfinite(r.tScaled)) return r;
  const T lo = l.tmin * r.det, hi = l.tmax * r.det;
  r.hit = r.det > 0 ? (lo <= r.tScaled && r.tScaled <= hi) : (hi <= r.tScaled && r.tScaled <= lo);
  return r;
}

// ---- closest points ----------------------------------------------------------------------------

template <typename T>
Vec3<T> closestOnSegment(const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& p) {
  const Vec3<T> ab = b - a;
  const T len2 = dot(ab, ab);
  if (len2 == 0) return a;
  return a + ab * std::clamp(dot(p - a, ab) / len2, T(0), T(1));
}

// Contact of two balls (ca, ra) and (cb, rb) given as their closest centres: the one construction
// behind sphere–sphere, capsule–sphere and capsule–capsule.
template <typename T>
std::optional<Contact<T>> ballContact(const Vec3<T>& ca, T ra, const Vec3<T>& cb, T rb) {
  const Vec3<T> d = cb - ca;
  const T dist2 = dot(d, d), r = ra + rb;
  if (!(ra >= 0 && rb >= 0 && dist2 <= r * r)) return std::nullopt;
  const T dist = std::sqrt(dist2);
  const Vec3<T> n = dist > 0 ? d / dist : Vec3<T>{0, 0, 1};
  const T depth = r - dist;
  return Contact<T>{ca + n * (ra - depth / 2), n, depth};
}

// Contact of a sphere with a solid given the solid's closest point q to the centre (q == c when
// the centre is inside) and, for the inside case, the outward normal f and distance m of the
// nearest boundary face.
template <typename T>
Contact<T> sphereSolidContact(const SphereT<T>& s, const Vec3<T>& q, const Vec3<T>& f, T m) {
  const Vec3<T> d = q - s.center;
  const T dist = length(d);
  if (dist > 0) {
    const Vec3<T> n = d / dist;
    const T depth = s.radius - dist;
    return {(q + s.center + n * s.radius) * T(0.5), n, depth};
  }
  // Centre inside: push the sphere out through the nearest face (along +f), so B lies along −f.
  return {s.center + f * ((m - s.radius) / 2), -f, s.radius + m};
}

// Inside-box data: the nearest face of the box [lo, hi] to p (inside), as an axis-aligned unit
// normal and the distance.
template <typename T>
std::pair<Vec3<T>, T> nearestFace(const Vec3<T>& p, const Vec3<T>& lo, const Vec3<T>& hi) {
  Vec3<T> n{0, 0, 1};
  T best = kInf<T>;
  for (int i = 0; i < 3; ++i) {
    const T toLo = p[i] - lo[i], toHi = hi[i] - p[i];
    if (toLo < best) {
      best = toLo;
      n = Vec3<T>{};
      n[i] = -1;
    }
    if (toHi < best) {
      best = toHi;
      n = Vec3<T>{};
      n[i] = 1;
    }
  }
  return {n, best};
}

// ---- least overlap (penetration depth by separating axes) ---------------------------------------
// For convex A and B that intersect, the penetration depth min{|v| : A and B + v have disjoint
// interiors} is the distance from the origin to the boundary of the Minkowski difference
// M = A − B, i.e. min over unit u of its support h_M(u) = max_A u·x − min_B u·x (the overlap of
// the projections when B moves along +u). Every u gives an upper bound, and the minimum is
// attained at a face normal of M; trying ±u for each candidate covers both orientations.
template <typename T>
struct LeastOverlap {
  Vec3<T> normal{0, 0, 1};
  T depth = kInf<T>;
  int count = 0;
  // u unit; [aLo, aHi] and [bLo, bHi] the projections of A and B on it. Earlier axes and +u
  // win ties.
  void consider(const Vec3<T>& u, T aLo, T aHi, T bLo, T bHi) {
    ++count;
    const T up = aHi - bLo, down = bHi - aLo;
    if (up < depth) depth = up, normal = u;
    if (down < depth) depth = down, normal = -u;
  }
};

// Squared sine of the angle between two factors below which their cross product is no axis:
// sinθ ≤ 16ε, the face of M it stands for is that thin, so skipping it changes the depth by at
// most 16ε times the factors' length.
template <typename T>
constexpr T kThinFace2 =
    T(256) * std::numeric_limits<T>::epsilon() * std::numeric_limits<T>::epsilon();

template <typename T>
bool unitCross(const Vec3<T>& a, const Vec3<T>& b, Vec3<T>& u) {
  const Vec3<T> c = cross(a, b);
  const T cc = dot(c, c);
  if (!(cc > kThinFace2<T> * dot(a, a) * dot(b, b))) return false;
  u = c / std::sqrt(cc);
  return true;
}

// A unit vector orthogonal to v ≠ 0: v × (the coordinate axis v is least aligned with).
template <typename T>
Vec3<T> anyPerpendicular(const Vec3<T>& v) {
  const T ax = std::abs(v.x), ay = std::abs(v.y), az = std::abs(v.z);
  Vec3<T> e{};
  e[ax <= ay ? (ax <= az ? 0 : 2) : (ay <= az ? 1 : 2)] = T(1);
  return normalize(cross(v, e));
}

// Contact of a capsule with a convex solid B given distance(segment, B) = d (≤ radius) and B's
// projection interval `project(u)` = {min, max} of u·y over B. The candidates are the face
// normals of segment − B (see the header) and, when d > 0, the witness direction w from the
// segment's closest point to B's: its overlap is radius − d, the exact depth, but w is
// ill-conditioned when d is small, so a face normal within rounding (8ε of the coordinates) of
// it wins — the contact is then on that face and its normal is exact. `longest` gives the
// fallback axis when no candidate is left.
template <typename T, typename Project, typename Closest>
Contact<T> capsuleContact(const CapsuleT<T>& c, const DistanceResult<T>& d, const Vec3<T>* axes,
                          int axisCount, const Vec3<T>& longest, Project project, Closest closest) {
  const Vec3<T>&p0 = c.segment.p0, &p1 = c.segment.p1;
  LeastOverlap<T> best;
  auto range = [&](const Vec3<T>& u) {
    const T s0 = dot(u, p0), s1 = dot(u, p1);
    return std::pair<T, T>{std::min(s0, s1) - c.radius, std::max(s0, s1) + c.radius};
  };
  auto consider = [&](const Vec3<T>& u) {
    const auto [alo, ahi] = range(u);
    const auto [blo, bhi] = project(u);
    best.consider(u, alo, ahi, blo, bhi);
  };
  for (int i = 0; i < axisCount; ++i) consider(axes[i]);
  Vec3<T> x = d.closest[0];
  if (d.distance > 0) {
    // One alternating-projection step (segment point nearest B's witness, then B's point nearest
    // that): in a flat minimum the distance query's witnesses are exact in distance but not in
    // position, and re-projecting makes the pair, and so its direction, consistent with both.
    Vec3<T> xa = d.closest[0], ya = d.closest[1];
    T dist = d.distance;
    const Vec3<T> xs = closestOnSegment(p0, p1, ya), ys = closest(xs);
    const T ls = length(ys - xs);
    if (ls > 0 && ls <= dist * (1 + 16 * std::numeric_limits<T>::epsilon()))
      xa = xs, ya = ys, dist = ls;  // as close, to rounding (a pair of points of both)
    const Vec3<T> w = (ya - xa) / dist;
    const T overlap = range(w).second - project(w).first;
    auto mag = [](const Vec3<T>& v) { return std::abs(v.x) + std::abs(v.y) + std::abs(v.z); };
    const T margin =
        T(8) * std::numeric_limits<T>::epsilon() * (c.radius + mag(p0) + mag(p1) + mag(ya));
    if (best.count == 0 || overlap < best.depth - margin) best.depth = overlap, best.normal = w;
    ++best.count;
    x = (xa + ya) * T(0.5);
  }
  if (best.count == 0)
    consider(lengthSquared(longest) > 0 ? anyPerpendicular(longest) : Vec3<T>{0, 0, 1});
  const Vec3<T>& n = best.normal;
  const T top = range(n).second, bottom = project(n).first;
  return {x + n * ((top + bottom) / 2 - dot(n, x)), n, std::max(best.depth, T(0))};
}

}  // namespace

// ---- linear components
// ---------------------------------------------------------------------------

template <typename T>
bool testIntersection(const LinearT<T>& l, const PlaneT<T>& p) {
  return planeDecision(l, p).hit;
}
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const PlaneT<T>& p) {
  const PlaneLine<T> r = planeDecision(l, p);
  if (!r.hit) return std::nullopt;
  if (r.nd == 0) return wholeInterval(l);  // lies in the plane
  const T t = std::clamp(-r.s0 / r.nd, l.tmin, l.tmax);
  return LinearHit<T>{t, t};
}

template <typename T>
bool testIntersection(const LinearT<T>& l, const SphereT<T>& s) {
  return sphereDecision(l, s).hit;
}
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const SphereT<T>& s) {
  const SphereApproach<T> r = sphereDecision(l, s);
  if (!r.hit) return std::nullopt;
  if (r.a == 0) return wholeInterval(l);
  const T h2 = lengthSquared(r.delta + l.direction * r.tc);
  const T half = std::sqrt(std::max(s.radius * s.radius - h2, T(0)) / r.a);
  // Mathematically t− ≤ t* ≤ t+; the min/max keep that true under rounding.
  const T t0 = std::min(std::max(r.tc - half, l.tmin), r.tStar);
  const T t1 = std::max(std::min(r.tc + half, l.tmax), r.tStar);
  return LinearHit<T>{t0, t1};
}

template <typename T>
bool testIntersection(const LinearT<T>& l, const AabbT<T>& b) {
  return findIntersection(l, b).has_value();
}
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const AabbT<T>& b) {
  if (!l.isUsable()) return std::nullopt;
  return clipSlabs(l.origin, l.direction, b.min, b.max, l.tmin, l.tmax);
}

template <typename T>
bool testIntersection(const LinearT<T>& l, const ObbT<T>& b) {
  return findIntersection(l, b).has_value();
}
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const ObbT<T>& b) {
  if (!l.isUsable()) return std::nullopt;
  const Vec3<T> o = b.toLocal(l.origin);
  const Vec3<T> d{dot(b.axis[0], l.direction), dot(b.axis[1], l.direction),
                  dot(b.axis[2], l.direction)};
  return clipSlabs(o, d, -b.extent, b.extent, l.tmin, l.tmax);
}

// Capsule = finite cylinder ∪ two balls. It is convex, so along the full line its intersection
// is one interval, the hull of the three pieces' intervals; that hull is then clipped to the
// component. The cylinder piece: with axis a = p1 − p0 and ⊥ the projection orthogonal to a,
// |Δ⊥ + t d⊥|² = r² (solved like the sphere), intersected with the slab 0 ≤ (Δ + t d)·a ≤ a·a.
// A direction exactly parallel to the axis has no cylinder piece; the end balls then cover the
// whole chord.
template <typename T>
bool testIntersection(const LinearT<T>& l, const CapsuleT<T>& c) {
  return findIntersection(l, c).has_value();
}
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const CapsuleT<T>& c) {
  if (!l.isUsable() || !(c.radius >= 0) || !isFinite(c.segment.p0) || !isFinite(c.segment.p1))
    return std::nullopt;
  const T r2 = c.radius * c.radius;
  if (lengthSquared(l.direction) == 0) {
    const Vec3<T> q = closestOnSegment(c.segment.p0, c.segment.p1, l.origin);
    if (lengthSquared(l.origin - q) <= r2) return wholeInterval(l);
    return std::nullopt;
  }
  const LinearT<T> line{l.origin, l.direction, -kInf<T>, kInf<T>};
  T lo = kInf<T>, hi = -kInf<T>;
  auto include = [&](const std::optional<LinearHit<T>>& h) {
    if (!h) return;
    lo = std::min(lo, h->t0);
    hi = std::max(hi, h->t1);
  };
  include(findIntersection(line, SphereT<T>{c.segment.p0, c.radius}));
  include(findIntersection(line, SphereT<T>{c.segment.p1, c.radius}));
  const Vec3<T> axis = c.segment.p1 - c.segment.p0;
  const T aa = dot(axis, axis);
  if (aa > 0) {
    const Vec3<T> delta = l.origin - c.segment.p0;
    const T dA = dot(l.direction, axis), deltaA = dot(delta, axis);
    const Vec3<T> dPerp = l.direction - axis * (dA / aa);
    const Vec3<T> deltaPerp = delta - axis * (deltaA / aa);
    const T qa = dot(dPerp, dPerp);
    if (qa > 0) {
      const T tc = -dot(dPerp, deltaPerp) / qa;
      const T h2 = lengthSquared(deltaPerp + dPerp * tc);
      if (h2 <= r2) {
        const T half = std::sqrt((r2 - h2) / qa);
        T c0 = tc - half, c1 = tc + half;
        bool ok = true;
        if (dA == 0) {
          ok = deltaA >= 0 && deltaA <= aa;
        } else {
          T s0 = -deltaA / dA, s1 = (aa - deltaA) / dA;
          if (s0 > s1) std::swap(s0, s1);
          c0 = std::max(c0, s0);
          c1 = std::min(c1, s1);
          ok = c0 <= c1;
        }
        if (ok) include(LinearHit<T>{c0, c1});
      }
    }
  }
  if (!(lo <= hi)) return std::nullopt;
  return clipTo(l, lo, hi);
}

// Cyrus & Beck, "Generalized two- and three-dimensional clipping", Computers & Graphics 3(1),
// 1978: the solid is ∩ {x : n_i·x ≤ d_i}; each plane bounds t from above (n·d > 0) or below
// (n·d < 0), or keeps or rejects the whole component when n·d = 0.
template <typename T>
bool testIntersection(const LinearT<T>& l, const ConvexPolyhedronT<T>& c) {
  return findIntersection(l, c).has_value();
}
template <typename T>
std::optional<LinearHit<T>> findIntersection(const LinearT<T>& l, const ConvexPolyhedronT<T>& c) {
  if (!l.isUsable() || c.planes.empty()) return std::nullopt;
  T t0 = l.tmin, t1 = l.tmax;
  for (const PlaneT<T>& p : c.planes) {
    const T s0 = dot(p.normal, l.origin) - p.d, nd = dot(p.normal, l.direction);
    if (!std::isfinite(s0) || !std::isfinite(nd)) return std::nullopt;
    if (nd == 0) {
      if (s0 > 0) return std::nullopt;
      continue;
    }
    const T t = -s0 / nd;
    if (nd > 0)
      t1 = std::min(t1, t);
    else
      t0 = std::max(t0, t);
    if (!(t0 <= t1)) return std::nullopt;
  }
  return LinearHit<T>{t0, t1};
}

template <typename T>
bool testIntersection(const LinearT<T>& l, const TriangleT<T>& t) {
  return triangleDecision(l, t).hit;
}
template <typename T>
std::optional<TriangleHit<T>> findIntersection(const LinearT<T>& l, const TriangleT<T>& t) {
  const TriangleSetup<T> r = triangleDecision(l, t);
  if (!r.hit) return std::nullopt;
  const T inv = T(1) / r.det;
  return TriangleHit<T>{std::clamp(r.tScaled * inv, l.tmin, l.tmax), r.v * inv, r.w * inv};
}

// ---- plane vs objects
// ----------------------------------------------------------------------------- Projection onto the
// normal line (seed 002 §8 "Culling"): the object's signed distances form [s − ρ, s + ρ] for a
// centred object of projected radius ρ, or [min, max] over the vertices.

namespace {
template <typename T>
PlaneSide classifyRange(T lo, T hi) {
  if (hi < 0) return PlaneSide::kOutside;
  if (lo >= 0) return PlaneSide::kInside;
  return PlaneSide::kStraddling;
}
template <typename T>
T obbRadius(const PlaneT<T>& p, const ObbT<T>& b) {
  return b.projectedRadius(p.normal);
}
template <typename T>
std::pair<T, T> triangleRange(const PlaneT<T>& p, const TriangleT<T>& t) {
  const T a = p.signedDistance(t.v[0]), b = p.signedDistance(t.v[1]), c = p.signedDistance(t.v[2]);
  if (std::isnan(a) || std::isnan(b) || std::isnan(c)) {
    const T nan = std::numeric_limits<T>::quiet_NaN();
    return {nan, nan};
  }
  return {std::min({a, b, c}), std::max({a, b, c})};
}
template <typename T>
bool rangeHasZero(T lo, T hi) {
  return lo <= 0 && hi >= 0;
}
}  // namespace

template <typename T>
PlaneSide classify(const PlaneT<T>& p, const ObbT<T>& b) {
  if (b.isEmpty()) return PlaneSide::kOutside;
  const T s = p.signedDistance(b.center), rho = obbRadius(p, b);
  return classifyRange(s - rho, s + rho);
}
template <typename T>
PlaneSide classify(const PlaneT<T>& p, const TriangleT<T>& t) {
  const auto [lo, hi] = triangleRange(p, t);
  return classifyRange(lo, hi);
}

template <typename T>
bool testIntersection(const PlaneT<T>& p, const SphereT<T>& s) {
  return s.radius >= 0 && std::abs(p.signedDistance(s.center)) <= s.radius;
}
template <typename T>
bool testIntersection(const PlaneT<T>& p, const AabbT<T>& b) {
  if (!(b.min.x <= b.max.x && b.min.y <= b.max.y && b.min.z <= b.max.z)) return false;
  const Vec3<T> c = b.center(), e = b.extent() * T(0.5);
  const T rho =
      std::abs(p.normal.x) * e.x + std::abs(p.normal.y) * e.y + std::abs(p.normal.z) * e.z;
  return std::abs(p.signedDistance(c)) <= rho;
}
template <typename T>
bool testIntersection(const PlaneT<T>& p, const ObbT<T>& b) {
  if (!(b.extent.x >= 0 && b.extent.y >= 0 && b.extent.z >= 0)) return false;
  return std::abs(p.signedDistance(b.center)) <= obbRadius(p, b);
}
template <typename T>
bool testIntersection(const PlaneT<T>& p, const TriangleT<T>& t) {
  const auto [lo, hi] = triangleRange(p, t);
  return rangeHasZero(lo, hi);
}

// ---- solid pairs
// ----------------------------------------------------------------------------------

template <typename T>
bool testIntersection(const SphereT<T>& a, const SphereT<T>& b) {
  const T r = a.radius + b.radius;
  return a.radius >= 0 && b.radius >= 0 && lengthSquared(b.center - a.center) <= r * r;
}
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& a, const SphereT<T>& b) {
  return ballContact(a.center, a.radius, b.center, b.radius);
}

// Sphere–box: Arvo's closest point (clamp the centre into the box), seed 002 §9's separating
// axis from the centre to that point.
template <typename T>
bool testIntersection(const SphereT<T>& s, const AabbT<T>& b) {
  if (!(s.radius >= 0) || !(b.min.x <= b.max.x && b.min.y <= b.max.y && b.min.z <= b.max.z))
    return false;
  const Vec3<T> q = tessera::min(tessera::max(s.center, b.min), b.max);
  return lengthSquared(q - s.center) <= s.radius * s.radius;
}
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& s, const AabbT<T>& b) {
  if (!testIntersection(s, b)) return std::nullopt;
  const Vec3<T> q = tessera::min(tessera::max(s.center, b.min), b.max);
  const auto [f, m] = nearestFace(s.center, b.min, b.max);
  return sphereSolidContact(s, q, f, m);
}

template <typename T>
bool testIntersection(const SphereT<T>& s, const ObbT<T>& b) {
  if (!(s.radius >= 0) || !(b.extent.x >= 0 && b.extent.y >= 0 && b.extent.z >= 0)) return false;
  const Vec3<T> p = b.toLocal(s.center);
  const Vec3<T> q = tessera::min(tessera::max(p, -b.extent), b.extent);
  return lengthSquared(q - p) <= s.radius * s.radius;
}
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& s, const ObbT<T>& b) {
  if (!testIntersection(s, b)) return std::nullopt;
  // In box coordinates the OBB is the AABB [−e, e]; the contact maps back by the rotation.
  const SphereT<T> local{b.toLocal(s.center), s.radius};
  const Contact<T> c = *findIntersection(local, AabbT<T>{-b.extent, b.extent});
  const Vec3<T> n = b.axis[0] * c.normal.x + b.axis[1] * c.normal.y + b.axis[2] * c.normal.z;
  return Contact<T>{b.toWorld(c.point), n, c.depth};
}

template <typename T>
Vec3<T> closestPoint(const TriangleT<T>& t, const Vec3<T>& p) {
  return distance(p, t).closest[1];
}

template <typename T>
bool testIntersection(const SphereT<T>& s, const TriangleT<T>& t) {
  if (!(s.radius >= 0)) return false;
  return lengthSquared(closestPoint(t, s.center) - s.center) <= s.radius * s.radius;
}
template <typename T>
std::optional<Contact<T>> findIntersection(const SphereT<T>& s, const TriangleT<T>& t) {
  if (!testIntersection(s, t)) return std::nullopt;
  const Vec3<T> q = closestPoint(t, s.center);
  // Centre on the triangle: the triangle is flat, depth is the radius, normal its plane normal.
  return sphereSolidContact(s, q, -normalize(t.normalTimesTwiceArea()), T(0));
}

template <typename T>
bool testIntersection(const AabbT<T>& a, const AabbT<T>& b) {
  const bool nonEmpty = a.min.x <= a.max.x && a.min.y <= a.max.y && a.min.z <= a.max.z &&
                        b.min.x <= b.max.x && b.min.y <= b.max.y && b.min.z <= b.max.z;
  return nonEmpty && a.overlaps(b);
}

template <typename T>
std::optional<Contact<T>> findIntersection(const AabbT<T>& a, const AabbT<T>& b) {
  if (!testIntersection(a, b)) return std::nullopt;
  int axis = 0;
  bool up = true;
  T depth = kInf<T>;
  for (int k = 0; k < 3; ++k) {
    const T u = a.max[k] - b.min[k], d = b.max[k] - a.min[k];
    if (u < depth) depth = u, axis = k, up = true;
    if (d < depth) depth = d, axis = k, up = false;
  }
  Vec3<T> point = (tessera::max(a.min, b.min) + tessera::min(a.max, b.max)) * T(0.5);
  point[axis] = up ? (a.max[axis] + b.min[axis]) / 2 : (b.max[axis] + a.min[axis]) / 2;
  Vec3<T> n{};
  n[axis] = up ? T(1) : T(-1);
  return Contact<T>{point, n, depth};
}

template <typename T>
bool testIntersection(const CapsuleT<T>& a, const CapsuleT<T>& b) {
  return findIntersection(a, b).has_value();
}
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& a, const CapsuleT<T>& b) {
  if (!(a.radius >= 0 && b.radius >= 0)) return std::nullopt;
  const DistanceResult<T> d = distance(a.segment, b.segment);
  return ballContact(d.closest[0], a.radius, d.closest[1], b.radius);
}

template <typename T>
bool testIntersection(const CapsuleT<T>& a, const SphereT<T>& b) {
  if (!(a.radius >= 0 && b.radius >= 0)) return false;
  const T r = a.radius + b.radius;
  const Vec3<T> q = closestOnSegment(a.segment.p0, a.segment.p1, b.center);
  return lengthSquared(b.center - q) <= r * r;
}
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& a, const SphereT<T>& b) {
  if (!(a.radius >= 0 && b.radius >= 0)) return std::nullopt;
  return ballContact(closestOnSegment(a.segment.p0, a.segment.p1, b.center), a.radius, b.center,
                     b.radius);
}

// Capsule–box and capsule–triangle: the distance of the segment decides, the contact is
// capsuleContact's (see the header for the axes).
template <typename T>
bool testIntersection(const CapsuleT<T>& c, const ObbT<T>& b) {
  return c.radius >= 0 && distance(c.segment, b).squared <= c.radius * c.radius;
}
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& c, const ObbT<T>& b) {
  if (!(c.radius >= 0)) return std::nullopt;
  const DistanceResult<T> d = distance(c.segment, b);
  if (!(d.squared <= c.radius * c.radius)) return std::nullopt;
  const Vec3<T> dir = c.segment.p1 - c.segment.p0;
  Vec3<T> axes[6];
  int n = 0;
  for (int i = 0; i < 3; ++i) axes[n++] = b.axis[i];
  for (int i = 0; i < 3; ++i)
    if (unitCross(dir, b.axis[i], axes[n])) ++n;
  return capsuleContact(
      c, d, axes, n, dir,
      [&](const Vec3<T>& u) {
        const T m = dot(u, b.center), rho = b.projectedRadius(u);
        return std::pair<T, T>{m - rho, m + rho};
      },
      [&](const Vec3<T>& p) { return distance(p, b).closest[1]; });
}

template <typename T>
bool testIntersection(const CapsuleT<T>& c, const AabbT<T>& b) {
  return testIntersection(c, ObbT<T>::fromAabb(b));
}
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& c, const AabbT<T>& b) {
  return findIntersection(c, ObbT<T>::fromAabb(b));
}

template <typename T>
bool testIntersection(const CapsuleT<T>& c, const TriangleT<T>& t) {
  return c.radius >= 0 && distance(c.segment, t).squared <= c.radius * c.radius;
}
template <typename T>
std::optional<Contact<T>> findIntersection(const CapsuleT<T>& c, const TriangleT<T>& t) {
  if (!(c.radius >= 0)) return std::nullopt;
  const DistanceResult<T> d = distance(c.segment, t);
  if (!(d.squared <= c.radius * c.radius)) return std::nullopt;
  const Vec3<T> dir = c.segment.p1 - c.segment.p0;
  const Vec3<T> e[3] = {t.v[1] - t.v[0], t.v[2] - t.v[1], t.v[0] - t.v[2]};
  Vec3<T> axes[4];
  int n = 0;
  if (unitCross(e[0], t.v[2] - t.v[0], axes[n])) ++n;
  Vec3<T> longest = dir;
  for (int i = 0; i < 3; ++i) {
    if (unitCross(dir, e[i], axes[n])) ++n;
    if (lengthSquared(e[i]) > lengthSquared(longest)) longest = e[i];
  }
  return capsuleContact(
      c, d, axes, n, longest,
      [&](const Vec3<T>& u) {
        const T s0 = dot(u, t.v[0]), s1 = dot(u, t.v[1]), s2 = dot(u, t.v[2]);
        return std::pair<T, T>{std::min({s0, s1, s2}), std::max({s0, s1, s2})};
      },
      [&](const Vec3<T>& p) { return closestPoint(t, p); });
}

#define TESSERA_INTERSECT_INSTANTIATE(T)                                                           \
  template bool testIntersection(const LinearT<T>&, const PlaneT<T>&);                             \
  template std::optional<LinearHit<T>> findIntersection(const LinearT<T>&, const PlaneT<T>&);      \
  template bool testIntersection(const LinearT<T>&, const SphereT<T>&);                            \
  template std::optional<LinearHit<T>> findIntersection(const LinearT<T>&, const SphereT<T>&);     \
  template bool testIntersection(const LinearT<T>&, const AabbT<T>&);                              \
  template std::optional<LinearHit<T>> findIntersection(const LinearT<T>&, const AabbT<T>&);       \
  template bool testIntersection(const LinearT<T>&, const ObbT<T>&);                               \
  template std::optional<LinearHit<T>> findIntersection(const LinearT<T>&, const ObbT<T>&);        \
  template bool testIntersection(const LinearT<T>&, const CapsuleT<T>&);                           \
  template std::optional<LinearHit<T>> findIntersection(const LinearT<T>&, const CapsuleT<T>&);    \
  template bool testIntersection(const LinearT<T>&, const ConvexPolyhedronT<T>&);                  \
  template std::optional<LinearHit<T>> findIntersection(const LinearT<T>&,                         \
                                                        const ConvexPolyhedronT<T>&);              \
  template bool testIntersection(const LinearT<T>&, const TriangleT<T>&);                          \
  template std::optional<TriangleHit<T>> findIntersection(const LinearT<T>&, const TriangleT<T>&); \
  template PlaneSide classify(const PlaneT<T>&, const ObbT<T>&);                                   \
  template PlaneSide classify(const PlaneT<T>&, const TriangleT<T>&);                              \
  template bool testIntersection(const PlaneT<T>&, const SphereT<T>&);                             \
  template bool testIntersection(const PlaneT<T>&, const AabbT<T>&);                               \
  template bool testIntersection(const PlaneT<T>&, const ObbT<T>&);                                \
  template bool testIntersection(const PlaneT<T>&, const TriangleT<T>&);                           \
  template bool testIntersection(const SphereT<T>&, const SphereT<T>&);                            \
  template std::optional<Contact<T>> findIntersection(const SphereT<T>&, const SphereT<T>&);       \
  template bool testIntersection(const SphereT<T>&, const AabbT<T>&);                              \
  template std::optional<Contact<T>> findIntersection(const SphereT<T>&, const AabbT<T>&);         \
  template bool testIntersection(const SphereT<T>&, const ObbT<T>&);                               \
  template std::optional<Contact<T>> findIntersection(const SphereT<T>&, const ObbT<T>&);          \
  template bool testIntersection(const SphereT<T>&, const TriangleT<T>&);                          \
  template std::optional<Contact<T>> findIntersection(const SphereT<T>&, const TriangleT<T>&);     \
  template bool testIntersection(const AabbT<T>&, const AabbT<T>&);                                \
  template std::optional<Contact<T>> findIntersection(const AabbT<T>&, const AabbT<T>&);           \
  template bool testIntersection(const CapsuleT<T>&, const ObbT<T>&);                              \
  template std::optional<Contact<T>> findIntersection(const CapsuleT<T>&, const ObbT<T>&);         \
  template bool testIntersection(const CapsuleT<T>&, const AabbT<T>&);                             \
  template std::optional<Contact<T>> findIntersection(const CapsuleT<T>&, const AabbT<T>&);        \
  template bool testIntersection(const CapsuleT<T>&, const TriangleT<T>&);                         \
  template std::optional<Contact<T>> findIntersection(const CapsuleT<T>&, const TriangleT<T>&);    \
  template bool testIntersection(const CapsuleT<T>&, const CapsuleT<T>&);                          \
  template std::optional<Contact<T>> findIntersection(const CapsuleT<T>&, const CapsuleT<T>&);     \
  template bool testIntersection(const CapsuleT<T>&, const SphereT<T>&);                           \
  template std::optional<Contact<T>> findIntersection(const CapsuleT<T>&, const SphereT<T>&);      \
  template Vec3<T> closestPoint(const TriangleT<T>&, const Vec3<T>&);

TESSERA_INTERSECT_INSTANTIATE(float)
TESSERA_INTERSECT_INSTANTIATE(double)
#undef TESSERA_INTERSECT_INSTANTIATE

}  // namespace tessera

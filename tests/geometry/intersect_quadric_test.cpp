// Tests of geometry/intersect_quadric.h: lines, rays and segments against capped cylinders,
// capped cones and tori (seed 002 §8, picking). Hand-made cases with exact answers (side, cap,
// apex, rim, tangent, starting inside, the spindle torus's inner sheet), then seeded random
// components — a fifth of them moved to graze the surface — against a reference that shares no
// code with the implementation:
//   - the exact signed distance f of the solid (cylinder and cone by the 2D distance in the
//     meridian half-plane, torus by the distance to its centre circle), 1-Lipschitz, so marching
//     along the component by steps of max(|f|, band) (sphere tracing with a floor) never steps
//     over a crossing deeper than band/2; the first sign change is bisected to t_ref;
//   - a crossing is "clear" when the component then gets farther than the band from the surface
//     on the other side (deeper inside, or farther outside when it started inside) before it
//     comes back.
// Checked on every case: test == find.has_value(); a hit lies in [tmin, tmax], at(t) is the
// point, |f(point)| is within rounding of 0 (so it is on the surface — the implicit equation),
// its normal is the normalised gradient of the implicit function there (either piece's on a rim);
// a clear reference crossing is found, at t ≤ t_ref (+ tolerance); a hit before t_ref (or with no
// reference crossing) can only be a touch shallower than the band, and is counted.
#include "tessera/geometry/intersect_quadric.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <optional>

#include "reference_shapes.h"

namespace tessera {
namespace {

using reference::kInf;
using reference::Rng;
using reference::toD;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void expectNear(const Vec3d& a, const Vec3d& b, double tol) {
  EXPECT_LE(length(a - b), tol) << "(" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x
                                << ", " << b.y << ", " << b.z << ")";
}

// ---- hand-made cases ---------------------------------------------------------------------------

TEST(IntersectQuadric, CylinderSideCapRimInsideAndTangent) {
  const Cylinderd c{{0, 0, 0}, {0, 0, 1}, 1, 4};  // |z| ≤ 2, ρ ≤ 1
  auto side = findIntersection(Rayd{{-5, 0, 0}, {1, 0, 0}}, c);
  ASSERT_TRUE(side);
  EXPECT_EQ(side->t, 4);
  EXPECT_EQ(side->point, (Vec3d{-1, 0, 0}));
  EXPECT_EQ(side->normal, (Vec3d{-1, 0, 0}));
  auto cap = findIntersection(Rayd{{0.5, 0, 5}, {0, 0, -2}}, c);
  ASSERT_TRUE(cap);
  EXPECT_EQ(cap->t, 1.5);
  EXPECT_EQ(cap->normal, (Vec3d{0, 0, 1}));
  // Along the side surface line ρ = 1: enters on the bottom rim, cap normal.
  auto rim = findIntersection(Lined{{1, 0, -5}, {0, 0, 1}}, c);
  ASSERT_TRUE(rim);
  EXPECT_EQ(rim->t, 3);
  EXPECT_EQ(rim->normal, (Vec3d{0, 0, -1}));
  // Tangent to the side: a touch at (0, 1, 0).
  auto tangent = findIntersection(Rayd{{-5, 1, 0}, {1, 0, 0}}, c);
  ASSERT_TRUE(tangent);
  EXPECT_EQ(tangent->t, 5);
  EXPECT_EQ(tangent->normal, (Vec3d{0, 1, 0}));
  EXPECT_FALSE(testIntersection(Rayd{{-5, 1.0000001, 0}, {1, 0, 0}}, c));
  // Starting inside: the exit; a segment wholly inside misses; a segment ending inside hits.
  auto exit = findIntersection(Rayd{{0, 0, 0}, {0, 1, 0}}, c);
  ASSERT_TRUE(exit);
  EXPECT_EQ(exit->t, 1);
  EXPECT_EQ(exit->normal, (Vec3d{0, 1, 0}));
  EXPECT_FALSE(testIntersection(Segmentd{{0, 0, -1}, {0, 0.5, 1}}, c));
  EXPECT_TRUE(testIntersection(Segmentd{{0, 0, 3}, {0, 0, 1}}, c));
  // A line through it: the first point is the entry at the smallest parameter.
  auto line = findIntersection(Lined{{0, 0, 0}, {0, 0, -1}}, c);
  ASSERT_TRUE(line);
  EXPECT_EQ(line->t, -2);
  EXPECT_EQ(line->normal, (Vec3d{0, 0, 1}));
  // A disk (height 0) is hit face on.
  auto disk =
      findIntersection(Rayd{{0.2, 0.2, 1}, {0, 0, -1}}, Cylinderd{{0, 0, 0}, {0, 0, 1}, 1, 0});
  ASSERT_TRUE(disk);
  EXPECT_EQ(disk->t, 1);
  EXPECT_EQ(disk->normal, (Vec3d{0, 0, 1}));
}

TEST(IntersectQuadric, ConeSideBaseApexAndInside) {
  const Coned c{{0, 0, 0}, {0, 0, 1}, 2, 1};  // apex at 0, base z = 2 of radius 1: ρ ≤ z/2
  // Horizontal ray at z = 1 (ρ ≤ 0.5): side at x = −0.5, normal ∝ (−1, 0, −0.5).
  auto side = findIntersection(Rayd{{-3, 0, 1}, {1, 0, 0}}, c);
  ASSERT_TRUE(side);
  EXPECT_EQ(side->t, 2.5);
  expectNear(side->normal, normalize(Vec3d{-1, 0, -0.5}), 1e-15);
  // Down the axis from above: the base.
  auto base = findIntersection(Rayd{{0, 0, 5}, {0, 0, -1}}, c);
  ASSERT_TRUE(base);
  EXPECT_EQ(base->t, 3);
  EXPECT_EQ(base->normal, (Vec3d{0, 0, 1}));
  // Up the axis from below: the apex, normal −axis.
  auto apex = findIntersection(Rayd{{0, 0, -1}, {0, 0, 1}}, c);
  ASSERT_TRUE(apex);
  EXPECT_EQ(apex->t, 1);
  EXPECT_EQ(apex->normal, (Vec3d{0, 0, -1}));
  // The other nappe is not the cone: a ray below the apex inside the mirrored cone misses.
  EXPECT_FALSE(testIntersection(Rayd{{-3, 0, -1}, {1, 0, 0}}, c));
  // Along a generator line ρ = z/2 in the plane y = 0: it lies on the side (touching from
  // z = 0 to 2); the first point is the apex.
  auto gen = findIntersection(Lined{{-1, 0, -2}, {0.5, 0, 1}}, c);
  ASSERT_TRUE(gen);
  EXPECT_NEAR(gen->t, 2, 1e-15);
  // From inside: the exit through the side.
  auto exit = findIntersection(Rayd{{0, 0, 1}, {1, 0, 0}}, c);
  ASSERT_TRUE(exit);
  EXPECT_EQ(exit->t, 0.5);
  expectNear(exit->normal, normalize(Vec3d{1, 0, -0.5}), 1e-15);
}

TEST(IntersectQuadric, TorusEquatorTubeTangentsAndInside) {
  const Torusd t{{0, 0, 0}, {0, 0, 1}, 2, 0.5};
  auto eq = findIntersection(Rayd{{-5, 0, 0}, {1, 0, 0}}, t);
  ASSERT_TRUE(eq);
  EXPECT_NEAR(eq->t, 2.5, 1e-14);
  expectNear(eq->normal, {-1, 0, 0}, 1e-12);
  EXPECT_FALSE(testIntersection(Lined{{0, 0, 0}, {0, 0, 1}}, t));  // through the hole
  auto tube = findIntersection(Rayd{{2, 0, -5}, {0, 0, 1}}, t);
  ASSERT_TRUE(tube);
  EXPECT_NEAR(tube->t, 4.5, 1e-14);
  expectNear(tube->normal, {0, 0, -1}, 1e-12);
  // Tangent to the top circle z = r over ρ = R, and to the outer equator: touches.
  auto top = findIntersection(Rayd{{-5, 2, 0.5}, {1, 0, 0}}, t);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->t, 5, 1e-6);
  expectNear(top->normal, {0, 0, 1}, 1e-6);
  auto outer = findIntersection(Rayd{{-5, 2.5, 0}, {1, 0, 0}}, t);
  ASSERT_TRUE(outer);
  EXPECT_NEAR(outer->t, 5, 1e-6);
  expectNear(outer->normal, {0, 1, 0}, 1e-6);
  EXPECT_FALSE(testIntersection(Rayd{{-5, 2.5001, 0}, {1, 0, 0}}, t));
  // Starting inside the tube: the exit.
  auto exit = findIntersection(Rayd{{2, 0, 0}, {0, 0, 1}}, t);
  ASSERT_TRUE(exit);
  EXPECT_NEAR(exit->t, 0.5, 1e-14);
  expectNear(exit->normal, {0, 0, 1}, 1e-12);
  // A segment across the whole ring: its first point is the near side of the ring.
  auto diag = findIntersection(Segmentd{{-5, 0, 0}, {5, 0, 0}}, t);
  ASSERT_TRUE(diag);
  EXPECT_NEAR(diag->t, 0.25, 1e-15);
}

TEST(IntersectQuadric, SpindleTorusIgnoresItsInnerSheet) {
  const Torusd t{{0, 0, 0}, {0, 0, 1}, 1, 1.5};  // solid (ρ − 1)² + z² ≤ 2.25, holds the centre
  // Up the axis: boundary where 1 + z² = 2.25, normal −axis there.
  auto axis = findIntersection(Rayd{{0, 0, -5}, {0, 0, 1}}, t);
  ASSERT_TRUE(axis);
  EXPECT_NEAR(axis->t, 5 - std::sqrt(1.25), 1e-12);
  expectNear(axis->normal, {0, 0, -1}, 1e-12);
  // From near the centre outwards: the quartic's inner sheet at ρ = 0.5 is inside the solid and
  // not surface; the first surface point is the outer equator ρ = 2.5.
  auto out = findIntersection(Rayd{{0.1, 0, 0}, {1, 0, 0}}, t);
  ASSERT_TRUE(out);
  EXPECT_NEAR(out->t, 2.4, 1e-12);
  expectNear(out->normal, {1, 0, 0}, 1e-12);
}

TEST(IntersectQuadric, DegenerateInputsGiveNoHit) {
  const Cylinderd cyl{{0, 0, 0}, {0, 0, 1}, 1, 2};
  const Coned cone{{0, 0, 0}, {0, 0, 1}, 1, 1};
  const Torusd tor{{0, 0, 0}, {0, 0, 1}, 2, 0.5};
  for (const Vec3d& d : {Vec3d{0, 0, 0}, Vec3d{kNaN, 0, 1}, Vec3d{kInf, 0, 0}}) {
    EXPECT_FALSE(testIntersection(Rayd{{-5, 0, 0}, d}, cyl));
    EXPECT_FALSE(testIntersection(Rayd{{-5, 0, 0}, d}, cone));
    EXPECT_FALSE(testIntersection(Rayd{{-5, 0, 0}, d}, tor));
  }
  EXPECT_FALSE(testIntersection(Rayd{{kNaN, 0, 0}, {1, 0, 0}}, cyl));
  EXPECT_FALSE(testIntersection(Rayd{{-5, 0, 0}, {1, 0, 0}}, Cylinderd{}));
  EXPECT_FALSE(testIntersection(Rayd{{-5, 0, 0.5}, {1, 0, 0}}, Coned{}));
  EXPECT_FALSE(testIntersection(Rayd{{-5, 0, 0}, {1, 0, 0}}, Torusd{}));
  EXPECT_FALSE(testIntersection(Rayd{{-5, 0, 0}, {1, 0, 0}}, Torusd{{0, 0, 0}, {0, 0, 1}, 0, 1}));
  EXPECT_FALSE(
      testIntersection(LinearT<double>{{-5, 0, 0}, {1, 0, 0}, 1, 0}, cyl));  // empty interval
}

// Rays exactly along a tilted cylinder's axis hit the near cap at the expected parameter.
TEST(IntersectQuadric, RaysAlongTheCylinderAxisHitTheCap) {
  Rng<double> rng(2401);
  int failures = 0;
  for (int i = 0; i < 20000; ++i) {
    Vec3d f[3];
    reference::frameFrom(rng.unit(), rng, f);
    const Cylinderd c{rng.vec(-1, 1), f[0], rng.uni(0.1, 1), rng.uni(0.1, 2)};
    const double off = rng.uni(0, 0.95) * c.radius, gap = rng.uni(0.1, 2);
    const Vec3d o = c.center - c.axis * (c.height / 2 + gap) + f[1] * off;
    const auto hit = findIntersection(Rayd{o, c.axis}, c);
    // Just outside the radius, parallel to the axis: a miss.
    const bool outside =
        !testIntersection(Rayd{c.center + f[1] * (c.radius * 1.05) - c.axis * 5.0, c.axis}, c);
    const bool ok =
        hit && std::abs(hit->t - gap) <= 1e-12 && length(hit->normal + c.axis) <= 1e-12 && outside;
    if (!ok && ++failures <= 5) ADD_FAILURE() << "case " << i;
  }
  EXPECT_EQ(failures, 0);
}

// ---- references --------------------------------------------------------------------------------

// Distance in the plane from p to the segment ab.
double dist2d(double px, double py, double ax, double ay, double bx, double by) {
  const double ux = bx - ax, uy = by - ay, l2 = ux * ux + uy * uy;
  const double s = l2 > 0 ? std::clamp(((px - ax) * ux + (py - ay) * uy) / l2, 0.0, 1.0) : 0.0;
  const double dx = px - ax - s * ux, dy = py - ay - s * uy;
  return std::sqrt(dx * dx + dy * dy);
}

struct Local {
  double w, rho;
  Vec3d perp;
};
Local localOf(const Vec3d& p, const Vec3d& origin, const Vec3d& axis) {
  const Vec3d q = p - origin;
  const double w = dot(axis, q);
  const Vec3d perp = q - axis * w;
  return {w, length(perp), perp};
}

// Each reference: exact signed distance, a bounding sphere, a random surface point with its
// normal, and the candidate normals at a surface point (more than one on rims; at most 4).
struct CylRef {
  Vec3d c, a;
  double r, h;
  double sdf(const Vec3d& p) const {
    const Local l = localOf(p, c, a);
    const double dx = l.rho - r, dy = std::abs(l.w) - h / 2;
    const double ox = std::max(dx, 0.0), oy = std::max(dy, 0.0);
    return std::min(std::max(dx, dy), 0.0) + std::sqrt(ox * ox + oy * oy);
  }
  Vec3d center() const { return c; }
  double bound() const { return std::hypot(r, h / 2); }
  template <typename R>
  std::pair<Vec3d, Vec3d> surfacePoint(R& rng) const {
    Vec3d f[3];
    reference::frameFrom(a, rng, f);
    const double phi = rng.uni(0, 6.283185307179586);
    const Vec3d radial = f[1] * std::cos(phi) + f[2] * std::sin(phi);
    if (rng.chance(0.6)) return {c + a * rng.uni(-h / 2, h / 2) + radial * r, radial};
    const double s = rng.chance(0.5) ? 1 : -1;
    return {c + a * (s * h / 2) + radial * (r * std::sqrt(rng.uni(0, 1))), a * s};
  }
  // Normals of the pieces p is on (within tol).
  int normals(const Vec3d& p, double tol, Vec3d out[4]) const {
    const Local l = localOf(p, c, a);
    int n = 0;
    if (std::abs(l.rho - r) <= tol && std::abs(l.w) <= h / 2 + tol && l.rho > 0)
      out[n++] = l.perp / l.rho;
    if (std::abs(std::abs(l.w) - h / 2) <= tol && l.rho <= r + tol)
      out[n++] = a * (l.w >= 0 ? 1.0 : -1.0);
    if (n == 0 || (std::abs(l.w - h / 2) <= tol && std::abs(l.w + h / 2) <= tol)) {
      out[n++] = a, out[n++] = -a;  // h ≈ 0: a disk, either face
    }
    return n;
  }
};

struct ConeRef {
  Vec3d apex, a;
  double h, r;
  double sdf(const Vec3d& p) const {
    const Local l = localOf(p, apex, a);
    const bool inside = l.w >= 0 && l.w <= h && l.rho * h <= r * l.w;
    const double d = std::min(dist2d(l.rho, l.w, 0, 0, r, h), dist2d(l.rho, l.w, 0, h, r, h));
    return inside ? -d : d;
  }
  Vec3d center() const { return apex + a * (h / 2); }
  double bound() const { return std::hypot(r, h / 2); }
  template <typename R>
  std::pair<Vec3d, Vec3d> surfacePoint(R& rng) const {
    Vec3d f[3];
    reference::frameFrom(a, rng, f);
    const double phi = rng.uni(0, 6.283185307179586), k = r / h;
    const Vec3d radial = f[1] * std::cos(phi) + f[2] * std::sin(phi);
    if (rng.chance(0.6)) {
      const double w = rng.uni(0.05, 1) * h;
      return {apex + a * w + radial * (k * w), normalize(radial - a * k)};
    }
    return {apex + a * h + radial * (r * std::sqrt(rng.uni(0, 1))), a};
  }
  int normals(const Vec3d& p, double tol, Vec3d out[4]) const {
    const Local l = localOf(p, apex, a);
    const double k = r / h;
    int n = 0;
    const double side = dist2d(l.rho, l.w, 0, 0, r, h);
    if (side <= tol) {
      const Vec3d g = l.perp - a * (k * k * l.w);
      if (length(g) > 1e-3 * tol) out[n++] = normalize(g);
    }
    if (std::abs(l.w - h) <= tol && l.rho <= r + tol) out[n++] = a;
    if (length(p - apex) <= 1e3 * tol) out[n++] = -a;  // the apex: −axis by convention
    return n;
  }
};

struct TorusRef {
  Vec3d c, a;
  double R, r;
  double sdf(const Vec3d& p) const {
    const Local l = localOf(p, c, a);
    const double x = l.rho - R;
    return std::sqrt(x * x + l.w * l.w) - r;
  }
  Vec3d center() const { return c; }
  double bound() const { return R + r; }
  template <typename Rn>
  std::pair<Vec3d, Vec3d> surfacePoint(Rn& rng) const {
    Vec3d f[3];
    reference::frameFrom(a, rng, f);
    const double th = rng.uni(0, 6.283185307179586), ps = rng.uni(0, 6.283185307179586);
    const Vec3d radial = f[1] * std::cos(th) + f[2] * std::sin(th);
    const Vec3d n = radial * std::cos(ps) + a * std::sin(ps);
    return {c + radial * R + n * r, n};
  }
  // The normalised gradient of the quartic (|q|² + R² − r²)² − 4R²ρ².
  int normals(const Vec3d& p, double, Vec3d out[4]) const {
    const Local l = localOf(p, c, a);
    const Vec3d q = p - c;
    const double u = dot(q, q) + R * R - r * r;
    const Vec3d g = q * (4 * u) - l.perp * (8 * R * R);
    if (!(length(g) > 1e-9)) {
      out[0] = a, out[1] = -a;
      return 2;
    }
    out[0] = normalize(g);
    return 1;
  }
};

// Rounding to T that the optimiser cannot undo: GCC 12's SLP vectoriser (-O2) was seen to fold
// the double → float → double round trip of a shape's or a component's coordinates to the
// identity, so that the reference (built from the T values read back as double) saw the
// unrounded doubles while the query saw the floats. A volatile store makes the rounded value
// the only one there is.
template <typename T>
T roundTo(double v) {
  volatile T c = static_cast<T>(v);
  return c;
}
template <typename T>
Vec3<T> roundTo(const Vec3d& v) {
  return {roundTo<T>(v.x), roundTo<T>(v.y), roundTo<T>(v.z)};
}

template <typename T>
CylinderT<T> toShape(const CylRef& r) {
  return {roundTo<T>(r.c), roundTo<T>(r.a), roundTo<T>(r.r), roundTo<T>(r.h)};
}
template <typename T>
ConeT<T> toShape(const ConeRef& r) {
  return {roundTo<T>(r.apex), roundTo<T>(r.a), roundTo<T>(r.h), roundTo<T>(r.r)};
}
template <typename T>
TorusT<T> toShape(const TorusRef& r) {
  return {roundTo<T>(r.c), roundTo<T>(r.a), roundTo<T>(r.R), roundTo<T>(r.r)};
}
// The reference of the shape as rounded to T, its axis normalised in double (a float axis is
// unit only to float rounding, which near grazing would move crossings by far more than the
// query's error).
CylRef refOf(const Cylinder& s) {
  return {toD(s.center), normalize(toD(s.axis)), double(s.radius), double(s.height)};
}
CylRef refOf(const Cylinderd& s) {
  return {s.center, normalize(s.axis), s.radius, s.height};
}
ConeRef refOf(const Cone& s) {
  return {toD(s.apex), normalize(toD(s.axis)), double(s.height), double(s.radius)};
}
ConeRef refOf(const Coned& s) {
  return {s.apex, normalize(s.axis), s.height, s.radius};
}
TorusRef refOf(const Torus& s) {
  return {toD(s.center), normalize(toD(s.axis)), double(s.majorRadius), double(s.minorRadius)};
}
TorusRef refOf(const Torusd& s) {
  return {s.center, normalize(s.axis), s.majorRadius, s.minorRadius};
}

struct LinearD {
  Vec3d o, d;
  double tmin, tmax;
  Vec3d at(double t) const { return o + d * t; }
};

struct March {
  std::optional<double> t;  // first surface crossing
  bool clear = false;       // the chord after it goes deeper than the band (and the floor)
  double floor = 0;         // the largest step floor used
};

// Sphere tracing with a floor on the step (see the file comment), on the window where the
// component is inside the bounding sphere. The floor starts at the band and doubles every 400
// steps, which bounds the cost of components running along a flat or ruled piece of the surface
// within the band; a crossing is only "clear" when deeper than the floor in use.
template <typename Ref>
March firstCrossing(const Ref& ref, const LinearD& l, double band) {
  March m;
  m.floor = band;
  const double dl = length(l.d), rb = ref.bound() * 1.01 + band;
  const Vec3d delta = l.o - ref.center();
  const double tc = -dot(l.d, delta) / (dl * dl);
  const double h2 = lengthSquared(delta + l.d * tc);
  if (h2 > rb * rb) return m;
  const double half = std::sqrt(rb * rb - h2) / dl;
  const double a = std::max(l.tmin, tc - half), b = std::min(l.tmax, tc + half);
  if (!(a <= b)) return m;
  auto f = [&](double t) { return ref.sdf(l.at(t)); };
  int steps = 0;
  auto next = [&](double t, double v) {
    if (++steps % 400 == 0) m.floor *= 2;
    return std::min(t + std::max(std::abs(v), m.floor) / dl, b);
  };
  double t = a, v = f(a);
  if (v == 0) {
    m.t = a;
    return m;
  }
  const bool startInside = v < 0;
  while (t < b) {
    const double tn = next(t, v);
    const double vn = f(tn);
    if (startInside ? vn >= 0 : vn <= 0) {
      double lo = t, hi = tn;  // f(lo) on the start side, f(hi) not
      for (int it = 0; it < 80; ++it) {
        const double mid = (lo + hi) / 2;
        const double fm = f(mid);
        ((startInside ? fm < 0 : fm > 0) ? lo : hi) = mid;
      }
      m.t = hi;
      // March on past the crossing: farther than the floor from the surface on the new side
      // before coming back?
      double s = hi, w = f(s);
      while (s < b && (startInside ? w >= 0 : w <= 0) && !m.clear) {
        s = next(s, w);
        w = f(s);
        m.clear = std::abs(w) > m.floor && (startInside ? w > 0 : w < 0);
      }
      return m;
    }
    t = tn, v = vn;
  }
  return m;
}

template <typename T>
struct Tol;
template <>
struct Tol<double> {
  static constexpr double kBand = 1e-5, kSurface = 1e-9, kPos = 1e-7, kNormal = 1e-6;
};
template <>
struct Tol<float> {
  static constexpr double kBand = 1e-4, kSurface = 2e-6, kPos = 2e-6, kNormal = 1e-5;
};

struct Stats {
  int cases = 0, hits = 0, clear = 0, touches = 0, failures = 0;
  double maxPosError = 0;
};

using reference::findVia;
using reference::testVia;

template <typename T, typename MakeRef>
Stats runQuadric(uint64_t seed, int cases, MakeRef makeRef) {
  Rng<double> rng(seed);
  Stats st;
  for (int i = 0; st.cases < cases; ++i) {  // `cases` components that were used
    const auto shape = toShape<T>(makeRef(rng));
    const auto ref = refOf(shape);  // of the shape as rounded to T
    const int kind = i % 3;
    Vec3d o, d;
    const int pick = rng.index(20);
    if (pick < 4) {  // graze: tangent at a surface point, moved off it by a few bands
      const auto [x, n] = ref.surfacePoint(rng);
      Vec3d u = rng.unit();
      u = u - n * dot(u, n);
      if (!(length(u) > 0.1)) continue;
      d = normalize(u) * rng.uni(0.3, 1.5);
      o = x + n * (rng.uni(-3, 3) * Tol<T>::kBand) - d * rng.uni(-0.5, 2);
    } else if (pick == 4) {  // along the axis
      const Vec3d f = refOf(shape).a;
      o = ref.center() + f * rng.uni(-4, 4) + rng.vec(-0.3, 0.3);
      d = f * rng.uni(-1.5, 1.5);
    } else {
      o = rng.vec(-3, 3);
      d = rng.index(10) < 7 ? ref.center() + rng.vec(-1.5, 1.5) - o : rng.unit();
      d = d * rng.uni(0.3, 1.5);
    }
    const Vec3<T> ot = roundTo<T>(o), dt = roundTo<T>(d);
    if (!(lengthSquared(dt) > 0)) continue;
    const LinearT<T> lt = kind == 0   ? toLinear(LineT<T>{ot, dt})
                          : kind == 1 ? toLinear(RayT<T>{ot, dt})
                                      : toLinear(SegmentT<T>{ot, ot + dt});
    const LinearD l{toD(lt.origin), toD(lt.direction), double(lt.tmin), double(lt.tmax)};
    const auto hit = findVia(kind, ot, dt, shape);
    const bool test = testVia(kind, ot, dt, shape);
    ++st.cases;
    auto fail = [&](const char* what, double x) {
      if (++st.failures <= 10)
        ADD_FAILURE() << what << " " << x << ", case " << i << " kind " << kind;
    };
    if (test != hit.has_value()) {
      fail("test/find disagree", 0);
      continue;
    }
    const March m = firstCrossing(ref, l, Tol<T>::kBand);
    const double dl = length(l.d);
    if (m.clear) ++st.clear;
    if (hit) {
      ++st.hits;
      const double t = double(hit->t);
      const Vec3d p = toD(hit->point);
      if (!(t >= l.tmin && t <= l.tmax)) fail("hit outside the interval, t", t);
      if (!(length(p - l.at(t)) <= Tol<T>::kSurface * 10))
        fail("point is not at(t), off by", length(p - l.at(t)));
      const double f = ref.sdf(l.at(t));
      if (!(std::abs(f) <= Tol<T>::kSurface)) fail("hit point off the surface by", f);
      Vec3d cand[4];
      const int nc = ref.normals(l.at(t), 10 * Tol<T>::kSurface, cand);
      double best = kInf;
      for (int k = 0; k < nc; ++k) best = std::min(best, length(toD(hit->normal) - cand[k]));
      if (!(best <= Tol<T>::kNormal)) {
        fail("normal is not the gradient, off by", best);
      }
      if (m.t) {
        const double e = (t - *m.t) * dl;
        if (std::abs(e) <= Tol<T>::kPos)
          st.maxPosError = std::max(st.maxPosError, std::abs(e));
        else if (e < 0 || !m.clear)
          ++st.touches;  // a touch the reference stepped over, or one the hit stepped over
        else
          fail("hit after the first, clear, reference crossing by", e);
      } else {
        ++st.touches;
      }
    } else if (m.t && m.clear) {
      fail("missed a clear crossing at t", *m.t);
    }
  }
  return st;
}

void report(const char* what, const Stats& s) {
  std::printf(
      "[ %s ] %d cases: %d hits, %d clear reference crossings, %d touches within the band; max "
      "first-hit error %.3g\n",
      what, s.cases, s.hits, s.clear, s.touches, s.maxPosError);
}

CylRef randomCylinder(Rng<double>& rng) {
  CylRef c{rng.vec(-1, 1), rng.unit(), rng.uni(0.05, 1.2), rng.uni(0.05, 2.5)};
  if (rng.chance(0.03)) c.h = 0;
  return c;
}
ConeRef randomCone(Rng<double>& rng) {
  return {rng.vec(-1, 1), rng.unit(), rng.uni(0.1, 2.5), rng.uni(0.05, 1.5)};
}
TorusRef randomTorus(Rng<double>& rng) {
  const double R = rng.uni(0.3, 1.5);
  const double r = rng.chance(0.1) ? rng.uni(1, 1.5) * R : rng.uni(0.05, 0.9) * R;
  return {rng.vec(-1, 1), rng.unit(), R, r};
}

TEST(IntersectQuadric, CylinderMatchesMarchingReference) {
  const Stats d = runQuadric<double>(2411, 100000, randomCylinder);
  const Stats f = runQuadric<float>(2412, 30000, randomCylinder);
  report("cylinder double", d);
  report("cylinder float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

TEST(IntersectQuadric, ConeMatchesMarchingReference) {
  const Stats d = runQuadric<double>(2413, 100000, randomCone);
  const Stats f = runQuadric<float>(2414, 30000, randomCone);
  report("cone double", d);
  report("cone float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

TEST(IntersectQuadric, TorusMatchesMarchingReference) {
  const Stats d = runQuadric<double>(2415, 100000, randomTorus);
  const Stats f = runQuadric<float>(2416, 30000, randomTorus);
  report("torus double", d);
  report("torus float", f);
  EXPECT_EQ(d.failures + f.failures, 0);
}

}  // namespace
}  // namespace tessera

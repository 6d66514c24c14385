// Linear components against capped cylinders, capped cones and tori — seed 002 §8 (picking =
// line–object intersection); see intersect_quadric.h for what is found and the degenerate cases.
//
// Cylinder and cone are convex, so along the full line the solid is one chord [t0, t1] and the
// surface points on the line are exactly its two ends: the first surface point of the component
// is t0 if it lies in [tmin, tmax], else t1 if that does (the component started inside), else
// there is none. Each chord is the intersection of two intervals — the side quadric's and the
// slab of the caps — and the one whose bound is active at an end names the surface piece there.
// The torus is not convex and gets a quartic root finder. Each solid has one core routine in
// double; float components and solids are converted exactly on the way in, and the parameter is
// rounded (and clamped into the interval) on the way out, so float input gets double accuracy.
// The axis is renormalised in double: the formulas split x − origin into a·w + x⊥, and near the
// axis (ρ → 0, the torus's R/ρ) a float-normalised axis's 1e−8 error would be amplified.
#include "tessera/geometry/intersect_quadric.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace tessera {
namespace {

template <typename T>
constexpr T kInf = std::numeric_limits<T>::infinity();

// A usable component (LinearT::isUsable) with a direction to follow.
template <typename T>
bool isUsableWithDirection(const LinearT<T>& l) {
  return l.isUsable() && lengthSquared(l.direction) > T(0);
}

// The chord of a convex solid on the line: [max(side0, slab0), min(side1, slab1)].
template <typename T>
struct Chord {
  T side0, side1, slab0, slab1;
};

// The slab lo ≤ w0 + t·dw ≤ hi as a t-interval; nullopt when dw = 0 and w0 is outside.
template <typename T>
std::optional<std::pair<T, T>> slabInterval(T w0, T dw, T lo, T hi) {
  if (dw == 0) {
    if (!(w0 >= lo && w0 <= hi)) return std::nullopt;
    return std::pair<T, T>{-kInf<T>, kInf<T>};
  }
  T a = (lo - w0) / dw, b = (hi - w0) / dw;
  if (a > b) std::swap(a, b);
  return std::pair<T, T>{a, b};
}

// Picks the first surface point of the chord on [tmin, tmax]: (t, entering?).
template <typename T>
std::optional<std::pair<T, bool>> firstEnd(const LinearT<T>& l, const Chord<T>& c) {
  const T t0 = std::max(c.side0, c.slab0), t1 = std::min(c.side1, c.slab1);
  if (!(t0 <= t1)) return std::nullopt;
  if (t0 >= l.tmin && t0 <= l.tmax) return std::pair<T, bool>{t0, true};
  if (t1 >= l.tmin && t1 <= l.tmax) return std::pair<T, bool>{t1, false};
  return std::nullopt;
}

// ---- torus -------------------------------------------------------------------------------------
// Safeguarded Newton for a root of f on [lo, hi] where f(lo) has the sign of `flo` and f(hi) the
// opposite one: a Newton step when it stays inside the bracket, else bisection; every evaluation
// shrinks the bracket. |σ| ≤ 2 here, so an absolute tolerance of a few ulps of 1 is full accuracy.
template <typename F, typename DF>
double bracketedRoot(F f, DF df, double lo, double hi, double flo) {
  constexpr double kTol = 4 * std::numeric_limits<double>::epsilon();
  double x = (lo + hi) / 2;
  for (int it = 0; it < 100; ++it) {
    const double fx = f(x);
    if (fx == 0) return x;
    ((fx < 0) == (flo < 0) ? lo : hi) = x;
    if (hi - lo <= kTol) break;
    double next = x - fx / df(x);
    if (!(next > lo && next < hi)) next = (lo + hi) / 2;
    if (next == x) break;
    x = next;
  }
  return x;
}

// Real roots of a·x² + b·x + c (a ≠ 0) in ascending order, by the cancellation-free pair
// q/a, c/q with q = −(b + sign(b)·√disc); count 0 when disc < 0.
int quadraticRoots(double a, double b, double c, double roots[2]) {
  const double disc = b * b - 4 * a * c;
  if (!(disc >= 0)) return 0;
  const double q = -(b + std::copysign(std::sqrt(disc), b)) / 2;
  if (q == 0) {
    roots[0] = roots[1] = 0;
    return 2;
  }
  roots[0] = q / a;
  roots[1] = c / q;
  if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
  return 2;
}

// ---- cylinder ----------------------------------------------------------------------------------
// With Δ = o − center split into w0 = a·Δ along the axis and Δ⊥ across it (likewise dw and d⊥),
// the side is |Δ⊥ + t·d⊥|² ≤ r², solved from the closest approach tc = −(d⊥·Δ⊥)/|d⊥|² with
// h² = |Δ⊥ + tc·d⊥|²: t = tc ± √((r² − h²)/|d⊥|²) (the sphere's cancellation-free form). d⊥ = 0
// (a direction along the axis) makes the side all or nothing by |Δ⊥| ≤ r; a nearly axial d⊥ is
// the exact answer for a direction tilted by its rounding, whose drift over the cylinder's
// length is of the order of that rounding.
std::optional<SurfaceHit<double>> cylinderHit(const LinearT<double>& l, const Cylinderd& c) {
  using T = double;  // the core precision; see the file comment
  if (!isUsableWithDirection(l) || !(c.radius >= 0 && c.height >= 0) || !isFinite(c.center) ||
      !isFinite(c.axis))
    return std::nullopt;
  const Vec3<T> a = normalize(c.axis);
  if (!(lengthSquared(a) > 0)) return std::nullopt;
  const Vec3<T> delta = l.origin - c.center;
  const T w0 = dot(a, delta), dw = dot(a, l.direction);
  const Vec3<T> op = delta - a * w0, dp = l.direction - a * dw;
  const T half = c.height / 2;
  const auto slab = slabInterval(w0, dw, -half, half);
  if (!slab) return std::nullopt;
  Chord<T> chord{-kInf<T>, kInf<T>, slab->first, slab->second};
  const T qa = dot(dp, dp), r2 = c.radius * c.radius;
  if (qa == 0) {
    if (!(dot(op, op) <= r2)) return std::nullopt;
  } else {
    const T tc = -dot(dp, op) / qa;
    const T h2 = lengthSquared(op + dp * tc);
    if (!(h2 <= r2)) return std::nullopt;
    const T hw = std::sqrt((r2 - h2) / qa);
    chord.side0 = tc - hw;
    chord.side1 = tc + hw;
  }
  const auto end = firstEnd(l, chord);
  if (!end) return std::nullopt;
  const auto [t, entering] = *end;
  const bool side = entering ? chord.side0 >= chord.slab0 : chord.side1 <= chord.slab1;
  // Entering through w = −h/2 (dw > 0) or leaving through it (dw < 0): the −axis cap.
  const Vec3<T> cap = a * (entering == (dw > 0) ? T(-1) : T(1));
  Vec3<T> n = cap;
  if (side) {
    const Vec3<T> radial = op + dp * t;
    if (lengthSquared(radial) > 0)
      n = normalize(radial);
    else if (dw == 0)
      n = -normalize(dp);  // zero radius, crossed sideways: no normal, face the component
  }
  return SurfaceHit<T>{t, l.at(t), n};
}

// ---- cone --------------------------------------------------------------------------------------
// From the apex, w = w0 + t·dw and ρ² = |Δ⊥ + t·d⊥|² as for the cylinder; with k² = (r/h)² the
// double cone ρ² ≤ k²w² is Q(t) = A t² + 2B t + C ≤ 0, A = |d⊥|² − k²dw², B = d⊥·Δ⊥ − k²dw·w0,
// C = |Δ⊥|² − k²w0². On the line the solid double cone is
//   A > 0 (steeper than the generators): [t−, t+] between the roots, inside one nappe;
//   A < 0 (within the cone angle): (−∞, t−] ∪ [t+, ∞), one ray per nappe — the nappe w ≥ 0 is the
//         one the line runs into, [t+, ∞) for dw > 0 and (−∞, t−] for dw < 0;
//   A = 0 (parallel to a generator): the half-line 2Bt + C ≤ 0, or all/none when B = 0.
// The slab 0 ≤ w ≤ h removes the other nappe (of which at most the apex survives) and caps the
// base. The roots use the q/A, C/q pair, which keeps the near root accurate as A → 0.
std::optional<SurfaceHit<double>> coneHit(const LinearT<double>& l, const Coned& c) {
  using T = double;  // the core precision; see the file comment
  if (!isUsableWithDirection(l) || !(c.height > 0 && c.radius >= 0) || !isFinite(c.apex) ||
      !isFinite(c.axis))
    return std::nullopt;
  const Vec3<T> a = normalize(c.axis);
  if (!(lengthSquared(a) > 0)) return std::nullopt;
  const Vec3<T> delta = l.origin - c.apex;
  const T w0 = dot(a, delta), dw = dot(a, l.direction);
  const Vec3<T> op = delta - a * w0, dp = l.direction - a * dw;
  const auto slab = slabInterval(w0, dw, T(0), c.height);
  if (!slab) return std::nullopt;
  Chord<T> chord{-kInf<T>, kInf<T>, slab->first, slab->second};
  const T k = c.radius / c.height, k2 = k * k;
  const T qa = dot(dp, dp) - k2 * dw * dw;
  const T qb = dot(dp, op) - k2 * dw * w0;
  const T qc = dot(op, op) - k2 * w0 * w0;
  if (qa == 0) {
    if (qb == 0) {
      if (!(qc <= 0)) return std::nullopt;
    } else {
      const T root = -qc / (2 * qb);
      (qb > 0 ? chord.side1 : chord.side0) = root;
    }
  } else {
    const T disc = qb * qb - qa * qc;
    if (disc >= 0) {
      const T q = -(qb + std::copysign(std::sqrt(disc), qb));
      T r0 = q == 0 ? T(0) : q / qa, r1 = q == 0 ? T(0) : qc / q;
      if (r0 > r1) std::swap(r0, r1);
      if (qa > 0) {
        chord.side0 = r0;
        chord.side1 = r1;
      } else if (dw > 0) {
        chord.side0 = r1;
      } else {
        chord.side1 = r0;
      }
    } else if (qa > 0) {
      return std::nullopt;
    }  // qa < 0 with no real root: Q < 0 on the whole line (by rounding); the slab decides
  }
  const auto end = firstEnd(l, chord);
  if (!end) return std::nullopt;
  const auto [t, entering] = *end;
  const bool side = entering ? chord.side0 >= chord.slab0 : chord.side1 <= chord.slab1;
  // The slab's w = h plane is the base (+axis); its w = 0 plane meets the solid only at the apex.
  Vec3<T> n = a * (entering == (dw < 0) ? T(1) : T(-1));
  if (side) {
    const Vec3<T> g = (op + dp * t) - a * (k2 * (w0 + dw * t));  // ∇(ρ² − k²w²) / 2
    n = lengthSquared(g) > 0 ? normalize(g) : -a;
  }
  return SurfaceHit<T>{t, l.at(t), n};
}

// ---- torus -------------------------------------------------------------------------------------
// With q the point relative to the centre, w = a·q and ρ² = |q|² − w², the surface is
//     p(q) = (|q|² + R² − r²)² − 4R²ρ² = 0,
// the product of u − 2Rρ and u + 2Rρ with u = |q|² + R² − r²: the first factor is the boundary
// (ρ − R)² + w² = r², the second the mirror sheet (ρ + R)² + w² = r², which is real only for a
// spindle torus (r > R) and lies inside the solid; a root is surface iff u ≥ 0 there.
//
// Conditioning: the line is re-parametrised from its point m closest to the centre, in units of R:
// q/R = m/R + σ·e with e = d/|d|, t = tc + σ·R/|d|, so every coefficient is O(1) and the roots
// that matter lie in the bounding sphere's chord |σ| ≤ 1 + r/R (σ ≤ 2 when r ≤ R). With μ = m·e,
// ee = e·e, α = |e⊥|², β = m⊥·e⊥, γ = |m⊥|², κ = |m|² + 1 − (r/R)² (all scaled by R):
//     u = ee σ² + 2μσ + κ,  ρ² = ασ² + 2βσ + γ,
//     p(σ) = ee² σ⁴ + 4 ee μ σ³ + (4μ² + 2 ee κ − 4α) σ² + (4μκ − 8β) σ + (κ² − 4γ).
// (μ is 0 up to rounding; keeping it makes the quartic exact for the computed m.)
//
// Root isolation: p'' is quadratic, its roots (closed form) split the chord into pieces where p'
// is monotone, so each piece holds at most one root of p' (bracketed Newton); those critical points
// split it into pieces where p is monotone, each with at most one root of p. Walking the pieces in
// order gives the roots in order; the first surface root wins. A local minimum of p that is
// positive but within the rounding bound of its evaluation (32ε times the sum of the absolute
// values of the terms) is a tangent touch. The root is then polished by Newton on the boundary
// function (distance to the centre circle − r) within its piece.
std::optional<SurfaceHit<double>> torusHit(const LinearT<double>& l, const Torusd& tor) {
  using W = double;
  if (!isUsableWithDirection(l) || !(tor.majorRadius > 0 && tor.minorRadius >= 0) ||
      !isFinite(tor.center) || !isFinite(tor.axis) || !std::isfinite(tor.majorRadius) ||
      !std::isfinite(tor.minorRadius))
    return std::nullopt;
  constexpr W kEps = std::numeric_limits<W>::epsilon();
  const Vec3<W>& d = l.direction;
  const Vec3<W> a = normalize(tor.axis);
  if (!(lengthSquared(a) > 0)) return std::nullopt;
  const W R = tor.majorRadius, r = tor.minorRadius;
  const Vec3<W> delta = l.origin - tor.center;
  const W dd = dot(d, d);
  // Bounding sphere, a little wider so that rounding never cuts off a touch of its equator.
  const W rb = (R + r) * (1 + 64 * kEps);
  const W tc = -dot(d, delta) / dd;
  const Vec3<W> m = delta + d * tc;
  const W h2 = dot(m, m);
  if (!(h2 <= rb * rb)) return std::nullopt;
  const W half = std::sqrt((rb * rb - h2) / dd);
  const W ta = std::max(tc - half, l.tmin), tb = std::min(tc + half, l.tmax);
  if (!(ta <= tb)) return std::nullopt;

  const W dl = std::sqrt(dd);
  const Vec3<W> e = d / dl, mp = m / R;
  const W rr = r / R;
  const W ee = dot(e, e), mu = dot(mp, e), mm = dot(mp, mp), mz = dot(mp, a), ez = dot(e, a);
  const W kappa = mm + 1 - rr * rr;
  const W alpha = ee - ez * ez, beta = mu - mz * ez, gamma = mm - mz * mz;
  const W c4 = ee * ee, c3 = 4 * ee * mu, c2 = 4 * mu * mu + 2 * ee * kappa - 4 * alpha;
  const W c1 = 4 * mu * kappa - 8 * beta, c0 = kappa * kappa - 4 * gamma;
  // Magnitudes of the terms before cancellation, for the rounding bound.
  const W m3 = std::abs(c3), m2 = 4 * mu * mu + 2 * ee * std::abs(kappa) + 4 * std::abs(alpha);
  const W m1 = 4 * std::abs(mu * kappa) + 8 * std::abs(beta),
          m0 = kappa * kappa + 4 * std::abs(gamma);
  auto p = [&](W s) { return (((c4 * s + c3) * s + c2) * s + c1) * s + c0; };
  auto p1 = [&](W s) { return ((4 * c4 * s + 3 * c3) * s + 2 * c2) * s + c1; };
  auto p2 = [&](W s) { return (12 * c4 * s + 6 * c3) * s + 2 * c2; };
  auto roundingBound = [&](W s) {
    const W x = std::abs(s);
    return 32 * kEps * ((((c4 * x + m3) * x + m2) * x + m1) * x + m0);
  };
  auto onBoundarySheet = [&](W s) {
    const W u = (ee * s + 2 * mu) * s + kappa;
    return u >= -64 * kEps * (ee * s * s + 2 * std::abs(mu * s) + mm + 1 + rr * rr);
  };

  const W sa = (ta - tc) * dl / R, sb = (tb - tc) * dl / R;
  // Pieces where p' is monotone, then the critical points of p.
  W breaks[4] = {sa, 0, 0, 0};
  int nb = 1;
  W inflections[2];
  if (quadraticRoots(6 * c4, 3 * c3, c2, inflections) == 2)
    for (const W x : inflections)
      if (x > sa && x < sb && x > breaks[nb - 1]) breaks[nb++] = x;
  breaks[nb++] = sb;
  W pieces[5] = {sa, 0, 0, 0, 0};
  int np = 1;
  for (int i = 0; i + 1 < nb; ++i) {
    const W lo = breaks[i], hi = breaks[i + 1];
    const W g0 = p1(lo), g1 = p1(hi);
    W crit;
    if ((g0 < 0 && g1 > 0) || (g0 > 0 && g1 < 0))
      crit = bracketedRoot(p1, p2, lo, hi, g0);
    else if (g1 == 0 && hi < sb)
      crit = hi;
    else
      continue;
    if (crit > pieces[np - 1] && crit < sb) pieces[np++] = crit;
  }
  pieces[np++] = sb;

  // Geometry at parameter t: the distance to the centre circle minus r (the boundary function,
  // Lipschitz and well conditioned at a transversal crossing) and the outward unit normal.
  auto boundaryAt = [&](W t, Vec3<W>& n) {
    const Vec3<W> q = delta + d * t;
    const W w = dot(a, q);
    const Vec3<W> qp = q - a * w;
    const W rho = length(qp);
    n = rho > 0 ? q - qp * (R / rho) : a * (w >= 0 ? W(1) : W(-1));
    const W dist = length(n);
    n = dist > 0 ? n / dist : a;
    return (rho > 0 ? dist : std::hypot(R, w)) - r;
  };
  // The root σ of the piece [s0, s1] as a hit, polished by Newton on the boundary function: the
  // quartic's roots are ill-conditioned where its two sheets meet (the axis points of a spindle
  // torus) and where it is nearly tangent, the boundary function's are not. A step is kept only
  // while it stays in the piece and reduces |g|.
  auto hitAt = [&](W s, W s0, W s1) -> SurfaceHit<W> {
    const W lo = std::max(tc + s0 * R / dl, ta), hi = std::min(tc + s1 * R / dl, tb);
    W tw = std::clamp(tc + s * R / dl, ta, tb);
    Vec3<W> n;
    W g = boundaryAt(tw, n);
    for (int it = 0; it < 4 && g != 0; ++it) {
      const W slope = dot(n, d);
      if (!(std::abs(slope) > 1e-3 * dl)) break;
      const W next = tw - g / slope;
      if (!(next >= lo && next <= hi)) break;
      Vec3<W> nn;
      const W gn = boundaryAt(next, nn);
      if (!(std::abs(gn) < std::abs(g))) break;
      tw = next, g = gn, n = nn;
    }
    return {tw, l.at(tw), n};
  };
  W f0 = p(sa);
  for (int i = 0; i + 1 < np; ++i) {
    const W x0 = pieces[i], x1 = pieces[i + 1];
    const W f1 = p(x1);
    W root = 0;
    bool found = false;
    if (f0 == 0) {
      root = x0, found = true;
    } else if ((f0 < 0 && f1 > 0) || (f0 > 0 && f1 < 0)) {
      root = bracketedRoot(p, p1, x0, x1, f0), found = true;
    } else if (f1 == 0 || (i + 2 < np && f1 > 0 && f1 <= f0 && f1 <= roundingBound(x1))) {
      root = x1, found = true;  // a root at the piece's end, or a tangent touch there
    }
    if (found && onBoundarySheet(root)) return hitAt(root, x0, x1);
    f0 = f1;
  }
  return std::nullopt;
}

// ---- the T interface: one core in double, float converted in and out -------------------------

LinearT<double> toDouble(const LinearT<double>& l) {
  return l;
}
LinearT<double> toDouble(const LinearT<float>& l) {
  return {vecCast<double>(l.origin), vecCast<double>(l.direction), l.tmin, l.tmax};
}
const Cylinderd& toDouble(const Cylinderd& c) {
  return c;
}
Cylinderd toDouble(const Cylinder& c) {
  return {vecCast<double>(c.center), vecCast<double>(c.axis), c.radius, c.height};
}
const Coned& toDouble(const Coned& c) {
  return c;
}
Coned toDouble(const Cone& c) {
  return {vecCast<double>(c.apex), vecCast<double>(c.axis), c.height, c.radius};
}
const Torusd& toDouble(const Torusd& t) {
  return t;
}
Torusd toDouble(const Torus& t) {
  return {vecCast<double>(t.center), vecCast<double>(t.axis), t.majorRadius, t.minorRadius};
}

template <typename T>
std::optional<SurfaceHit<T>> fromDouble(const LinearT<T>& l,
                                        const std::optional<SurfaceHit<double>>& h) {
  if constexpr (std::is_same_v<T, double>) {
    return h;
  } else {
    if (!h) return std::nullopt;
    const T t = std::clamp(T(h->t), l.tmin, l.tmax);
    return SurfaceHit<T>{t, l.at(t), vecCast<T>(h->normal)};
  }
}

}  // namespace

template <typename T>
bool testIntersection(const LinearT<T>& l, const CylinderT<T>& c) {
  return findIntersection(l, c).has_value();
}
template <typename T>
std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>& l, const CylinderT<T>& c) {
  return fromDouble(l, cylinderHit(toDouble(l), toDouble(c)));
}

template <typename T>
bool testIntersection(const LinearT<T>& l, const ConeT<T>& c) {
  return findIntersection(l, c).has_value();
}
template <typename T>
std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>& l, const ConeT<T>& c) {
  return fromDouble(l, coneHit(toDouble(l), toDouble(c)));
}

template <typename T>
bool testIntersection(const LinearT<T>& l, const TorusT<T>& t) {
  return findIntersection(l, t).has_value();
}
template <typename T>
std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>& l, const TorusT<T>& t) {
  return fromDouble(l, torusHit(toDouble(l), toDouble(t)));
}

#define TESSERA_QUADRIC_INSTANTIATE(T)                                                            \
  template bool testIntersection(const LinearT<T>&, const CylinderT<T>&);                         \
  template std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>&, const CylinderT<T>&); \
  template bool testIntersection(const LinearT<T>&, const ConeT<T>&);                             \
  template std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>&, const ConeT<T>&);     \
  template bool testIntersection(const LinearT<T>&, const TorusT<T>&);                            \
  template std::optional<SurfaceHit<T>> findIntersection(const LinearT<T>&, const TorusT<T>&);
TESSERA_QUADRIC_INSTANTIATE(float)
TESSERA_QUADRIC_INSTANTIATE(double)
#undef TESSERA_QUADRIC_INSTANTIATE

}  // namespace tessera

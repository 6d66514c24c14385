// Exact orientation predicates — Shewchuk 1997 (see predicates.h): filter, then expansions.
//
// Floating-point model. u = 2^−53 is the unit roundoff of double with round-to-nearest; for
// every +, − of doubles fl(x ± y) = (x ± y)(1 + δ), |δ| ≤ u (also when the result is subnormal,
// then it is exact), and fl(x·y) = x·y(1 + δ) + η, |δ| ≤ u, |η| ≤ 2^−1075 (η ≠ 0 only on
// underflow). Nothing here may be reassociated or contracted into fused multiply-adds behind our
// back: the project compiles with -ffp-contract=off and without -ffast-math (checked below), and
// the one fused multiply-add we want, in two-product, is std::fma written out. (The filter bounds
// would in fact survive contraction — a fused a·b ± c rounds once instead of twice — but the
// two-sum identities would not survive reassociation.)
//
// Filter. The determinant is evaluated in double from the differences of the inputs. Every
// monomial m of the exact expansion (in the exact differences) reaches the computed value
// through at most k roundings, each a factor (1 + δ): the rounding of each difference it
// contains, of each product, and of each sum on its path to the root. Hence
//     |det^ − det| ≤ ((1 + u)^k − 1)·P + H,    P = Σ |m|  (the permanent),
// H the underflow terms. The permanent is computed by the same tree with absolute values, so
// P^ ≥ (1 − u)^k·P − H'. For orient2d, (a_x − c_x)(b_y − c_y) − (a_y − c_y)(b_x − c_x): k = 4
// (two differences, a product, the subtraction), and the bound is computed as
// fl(fl(c2·P^) + t2), which is ≥ c2(1 − u)²P^ + t2(1 − u) − 2^−1075; it dominates the error when
// c2(1 − u)^6 ≥ (1 + u)^4 − 1, true for c2 = (4 + 64u)u (≈ 4u + 40u² vs 4u + 6u²), and
// t2 = 2^−1000 covers H, H' ≤ 2^−1073 (two products). For orient3d (the cofactor expansion
// below: three differences, two products, the inner subtraction and two outer additions on the
// longest path) k = 8, c3 = (8 + 256u)u satisfies c3(1 − u)^10 ≥ (1 + u)^8 − 1 (≈ 8u + 176u² vs
// 8u + 28u²), and t3 = 2^−700 covers H, H': an underflowed inner product is multiplied by a
// difference of magnitude ≤ 2^301 in the documented range, so H, H' ≤ 2^−770. If |det^| > bound
// then det has the sign of det^ and is not 0. (Shewchuk's constants are slightly smaller — 3u and
// 7u — from a finer count; these are the simple count, still rigorous.) NaN or ∞ inputs make the
// bound NaN or ∞, so they never pass the filter.
//
// Exact path. Each difference a − d is computed exactly as a two-component expansion by
// two-diff (Knuth/Dekker: x = fl(a − b) and y = (a − b) − x are both representable and recovered
// by exact operations). Products of expansions are sums of scale-expansions; sums are repeated
// grow-expansions. With zero elimination every intermediate is a nonoverlapping expansion in
// increasing magnitude (Shewchuk, Theorems 10 and 19), so the sign of the total is the sign of
// its largest (last) component. Two-product x = fl(a·b), y = fma(a, b, −x) is exact when a·b does
// not underflow: in the documented range every component is a multiple of 2^−502 (2D) or 2^−352
// (3D) — sums and roundings of multiples of 2^−g stay multiples of 2^−g — so the error terms of
// the products (of two, resp. three, such factors) are multiples of 2^−1004 resp. 2^−1056 and
// representable, and no magnitude exceeds ~2^906. Sizes: a difference has ≤ 2 components, a
// product of two ≤ 8, a 2 × 2 minor ≤ 16, orient2d ≤ 16, a cofactor term ≤ 64, orient3d ≤ 192.
#include "tessera/geometry/predicates.h"

#include <cfloat>
#include <cmath>
#include <limits>

#if defined(__FAST_MATH__) || defined(__ASSOCIATIVE_MATH__)
#error "predicates.cpp needs IEEE semantics: compile it without -ffast-math / -fassociative-math"
#endif
#if defined(__clang__)
#pragma clang fp contract(off)
#endif

static_assert(std::numeric_limits<double>::is_iec559, "IEEE-754 double required");
static_assert(FLT_EVAL_METHOD == 0, "double arithmetic must round to double (no x87 excess)");

namespace tessera {
namespace {

constexpr double kU = 0x1p-53;
constexpr double kErrBound2 = (4.0 + 64.0 * kU) * kU;
constexpr double kErrBound3 = (8.0 + 256.0 * kU) * kU;
constexpr double kTiny2 = 0x1p-1000;
constexpr double kTiny3 = 0x1p-700;

// ---- error-free transformations ----

// x + y = a + b exactly, x = fl(a + b) (Knuth's two-sum, no precondition on |a|, |b|).
inline void twoSum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bVirtual = x - a;
  const double aVirtual = x - bVirtual;
  y = (a - aVirtual) + (b - bVirtual);
}

// x + y = a − b exactly, x = fl(a − b).
inline void twoDiff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bVirtual = a - x;
  const double aVirtual = x + bVirtual;
  y = (a - aVirtual) + (bVirtual - b);
}

// x + y = a·b exactly (no underflow), x = fl(a·b): the fused multiply-add rounds a·b − x once,
// and that value is representable.
inline void twoProduct(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// ---- expansions: components in increasing magnitude, nonoverlapping, zeros eliminated; a
// zero expansion is the single component 0, so every length is ≥ 1 ----

// a − b as an expansion of 1 or 2 components. h needs room for 2.
int differenceExpansion(double a, double b, double* h) {
  double x, y;
  twoDiff(a, b, x, y);
  if (y != 0.0) {
    h[0] = y;
    h[1] = x;
    return 2;
  }
  h[0] = x;
  return 1;
}

// e += b in place (grow-expansion, Shewchuk Theorem 10: the output is nonoverlapping and
// increasing when e is). e needs room for n + 1 components. Writing h_k in place is safe: the
// output index never passes the input index.
int grow(int n, double* e, double b) {
  double q = b;
  int out = 0;
  for (int i = 0; i < n; ++i) {
    double sum, err;
    twoSum(q, e[i], sum, err);
    q = sum;
    if (err != 0.0) e[out++] = err;
  }
  if (q != 0.0 || out == 0) e[out++] = q;
  return out;
}

// e += f in place, one grow per component of f. e needs room for n + m components.
int add(int n, double* e, int m, const double* f) {
  for (int j = 0; j < m; ++j) n = grow(n, e, f[j]);
  return n;
}

// h = b·e (scale-expansion, Shewchuk Theorem 19; his fast-two-sum step is a two-sum here, which
// returns the same pair whenever fast-two-sum's precondition holds and is exact regardless).
// h needs room for 2n components and must not alias e.
int scale(int n, const double* e, double b, double* h) {
  int out = 0;
  double q, err;
  twoProduct(e[0], b, q, err);
  if (err != 0.0) h[out++] = err;
  for (int i = 1; i < n; ++i) {
    double hi, lo, sum;
    twoProduct(e[i], b, hi, lo);
    twoSum(q, lo, sum, err);
    if (err != 0.0) h[out++] = err;
    twoSum(hi, sum, q, err);
    if (err != 0.0) h[out++] = err;
  }
  if (q != 0.0 || out == 0) h[out++] = q;
  return out;
}

constexpr int kMaxScaled = 16;  // longest e passed to multiply (a 2 × 2 minor)

// h = e·f for a short f (a difference, m ≤ 2): Σ_j f_j·e. h needs room for 2nm components and
// must not alias e or f.
int multiply(int n, const double* e, int m, const double* f, double* h) {
  int len = scale(n, e, f[0], h);
  double scratch[2 * kMaxScaled];
  for (int j = 1; j < m; ++j) {
    const int s = scale(n, e, f[j], scratch);
    len = add(len, h, s, scratch);
  }
  return len;
}

void negate(int n, double* e) {
  for (int i = 0; i < n; ++i) e[i] = -e[i];
}

// h = p·q − r·s for differences p, q, r, s (≤ 2 components each): ≤ 16 components.
int minor2(int np, const double* p, int nq, const double* q, int nr, const double* r, int ns,
           const double* s, double* h) {
  int len = multiply(np, p, nq, q, h);
  double rs[8];
  const int n = multiply(nr, r, ns, s, rs);
  negate(n, rs);
  return add(len, h, n, rs);
}

// A value with the expansion's sign: its components summed in double (close to the exact value)
// unless that rounding lost the sign, then the largest component, whose sign is the expansion's.
double estimate(int n, const double* e) {
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += e[i];
  const double top = e[n - 1];
  return ((sum > 0.0) == (top > 0.0) && (sum < 0.0) == (top < 0.0)) ? sum : top;
}

bool finite(Vec2d p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}
bool finite(Vec3d p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

int signOf(double v) {
  return (v > 0.0) - (v < 0.0);  // NaN → 0
}

// Exact orient2d, same determinant as the filter: (a_x − c_x)(b_y − c_y) − (a_y − c_y)(b_x − c_x).
[[gnu::noinline]] double orient2dExact(Vec2d a, Vec2d b, Vec2d c) {
  if (!finite(a) || !finite(b) || !finite(c)) return std::numeric_limits<double>::quiet_NaN();
  double acx[2], acy[2], bcx[2], bcy[2];
  const int nacx = differenceExpansion(a.x, c.x, acx);
  const int nacy = differenceExpansion(a.y, c.y, acy);
  const int nbcx = differenceExpansion(b.x, c.x, bcx);
  const int nbcy = differenceExpansion(b.y, c.y, bcy);
  double det[16];
  const int n = minor2(nacx, acx, nbcy, bcy, nacy, acy, nbcx, bcx, det);
  return estimate(n, det);
}

// Exact orient3d by cofactors along the z column, A = a − d, B = b − d, C = c − d:
// det = A_z(B_x C_y − B_y C_x) + B_z(C_x A_y − C_y A_x) + C_z(A_x B_y − A_y B_x).
[[gnu::noinline]] double orient3dExact(Vec3d a, Vec3d b, Vec3d c, Vec3d d) {
  if (!finite(a) || !finite(b) || !finite(c) || !finite(d)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  double ax[2], ay[2], az[2], bx[2], by[2], bz[2], cx[2], cy[2], cz[2];
  const int nax = differenceExpansion(a.x, d.x, ax);
  const int nay = differenceExpansion(a.y, d.y, ay);
  const int naz = differenceExpansion(a.z, d.z, az);
  const int nbx = differenceExpansion(b.x, d.x, bx);
  const int nby = differenceExpansion(b.y, d.y, by);
  const int nbz = differenceExpansion(b.z, d.z, bz);
  const int ncx = differenceExpansion(c.x, d.x, cx);
  const int ncy = differenceExpansion(c.y, d.y, cy);
  const int ncz = differenceExpansion(c.z, d.z, cz);

  double m[16], term[64], det[192];
  int nm = minor2(nbx, bx, ncy, cy, nby, by, ncx, cx, m);
  int n = multiply(nm, m, naz, az, det);
  nm = minor2(ncx, cx, nay, ay, ncy, cy, nax, ax, m);
  int nt = multiply(nm, m, nbz, bz, term);
  n = add(n, det, nt, term);
  nm = minor2(nax, ax, nby, by, nay, ay, nbx, bx, m);
  nt = multiply(nm, m, ncz, cz, term);
  n = add(n, det, nt, term);
  return estimate(n, det);
}

}  // namespace

double orient2d(Vec2d a, Vec2d b, Vec2d c) {
  const double acx = a.x - c.x, bcx = b.x - c.x;
  const double acy = a.y - c.y, bcy = b.y - c.y;
  const double left = acx * bcy;
  const double right = acy * bcx;
  const double det = left - right;
  const double bound = kErrBound2 * (std::fabs(left) + std::fabs(right)) + kTiny2;
  if (det > bound || -det > bound) return det;
  return orient2dExact(a, b, c);
}

double orient3d(Vec3d a, Vec3d b, Vec3d c, Vec3d d) {
  const double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  const double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  const double adz = a.z - d.z, bdz = b.z - d.z, cdz = c.z - d.z;
  const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
  const double cdxady = cdx * ady, adxcdy = adx * cdy;
  const double adxbdy = adx * bdy, bdxady = bdx * ady;
  const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
  const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                           (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                           (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
  const double bound = kErrBound3 * permanent + kTiny3;
  if (det > bound || -det > bound) return det;
  return orient3dExact(a, b, c, d);
}

int orient2dSign(Vec2d a, Vec2d b, Vec2d c) {
  return signOf(orient2d(a, b, c));
}

int orient3dSign(Vec3d a, Vec3d b, Vec3d c, Vec3d d) {
  return signOf(orient3d(a, b, c, d));
}

}  // namespace tessera

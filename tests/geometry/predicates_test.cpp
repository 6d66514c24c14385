// Tests of the exact orientation predicates (Shewchuk-style filter + expansions) against exact
// integer arithmetic.
//
// Reference: integer coordinates are exact doubles, and the determinant of their differences is
// computed in __int128 — orient3d with |coordinate| ≤ 2^40: differences ≤ 2^41, 2 × 2 minors
// ≤ 2^83, terms ≤ 2^124, sum < 2^126; orient2d with |coordinate| ≤ 2^53 (differences up to
// 2^54 need 54 bits, so the double differences are sometimes inexact): products ≤ 2^108; orient2d
// "wide" with |coordinate| ≤ 2^61: products ≤ 2^124, their difference < 2^126. The wide orient3d
// reference (|coordinate| ≤ 2^61, inexact differences) multiplies 125-bit minors by 63-bit
// differences into a 256-bit two's-complement integer.
//
// Inputs: random points at random scales, and exact degeneracies — coplanar (collinear) points
// built as integer combinations o + i·u + j·v, collinear triples, and ±1 (±1 ulp) perturbations
// of them. The naive double determinant (the filter's expression without the bound) is wrong on
// many of those; the tests count and require that, so the exact path is proven to run. Every case
// is also checked scaled by 2^k (exact; the sign cannot change; k reaches the documented range
// limits) or translated by an integer vector (exact; the determinant cannot change).
#include "tessera/geometry/predicates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>

namespace tessera {
namespace {

__extension__ typedef __int128 Int128;
__extension__ typedef unsigned __int128 UInt128;

int signOf(Int128 v) {
  return (v > 0) - (v < 0);
}
int signOf(double v) {
  return (v > 0) - (v < 0);
}

struct P2 {
  int64_t x, y;
};
struct P3 {
  int64_t x, y, z;
};

Vec2d toD(P2 p) {
  return {double(p.x), double(p.y)};
}
Vec3d toD(P3 p) {
  return {double(p.x), double(p.y), double(p.z)};
}

int refOrient2d(P2 a, P2 b, P2 c) {
  const Int128 det = Int128(a.x - c.x) * (b.y - c.y) - Int128(a.y - c.y) * (b.x - c.x);
  return signOf(det);
}

int refOrient3d(P3 a, P3 b, P3 c, P3 d) {
  const int64_t ax = a.x - d.x, ay = a.y - d.y, az = a.z - d.z;
  const int64_t bx = b.x - d.x, by = b.y - d.y, bz = b.z - d.z;
  const int64_t cx = c.x - d.x, cy = c.y - d.y, cz = c.z - d.z;
  const Int128 det = (Int128(bx) * cy - Int128(by) * cx) * az +
                     (Int128(cx) * ay - Int128(cy) * ax) * bz +
                     (Int128(ax) * by - Int128(ay) * bx) * cz;
  return signOf(det);
}

// 256-bit two's complement, little-endian limbs: just enough for Σ (125-bit) × (63-bit).
struct Int256 {
  uint64_t w[4] = {0, 0, 0, 0};
};

void negate(Int256& a) {
  uint64_t carry = 1;
  for (uint64_t& limb : a.w) {
    limb = ~limb + carry;
    carry = (carry != 0 && limb == 0) ? 1 : 0;
  }
}

Int256 multiply(Int128 a, int64_t b) {
  const bool negative = (a < 0) != (b < 0);
  const UInt128 ua = a < 0 ? UInt128(-a) : UInt128(a);  // |a| < 2^126
  const uint64_t ub = b < 0 ? uint64_t(0) - uint64_t(b) : uint64_t(b);
  const UInt128 lo = UInt128(uint64_t(ua)) * ub;
  const UInt128 hi = UInt128(uint64_t(ua >> 64)) * ub;
  const UInt128 mid = (lo >> 64) + uint64_t(hi);
  Int256 r;
  r.w[0] = uint64_t(lo);
  r.w[1] = uint64_t(mid);
  r.w[2] = uint64_t(hi >> 64) + uint64_t(mid >> 64);
  if (negative) negate(r);
  return r;
}

Int256 operator+(const Int256& a, const Int256& b) {
  Int256 r;
  UInt128 carry = 0;
  for (int i = 0; i < 4; ++i) {
    const UInt128 s = UInt128(a.w[i]) + b.w[i] + carry;
    r.w[i] = uint64_t(s);
    carry = s >> 64;
  }
  return r;
}

int signOf(const Int256& a) {
  if (a.w[3] >> 63) return -1;
  return (a.w[0] | a.w[1] | a.w[2] | a.w[3]) != 0 ? 1 : 0;
}

// |coordinates| ≤ 2^61: differences fit int64, minors Int128, terms Int256.
int refOrient3dWide(P3 a, P3 b, P3 c, P3 d) {
  const int64_t ax = a.x - d.x, ay = a.y - d.y, az = a.z - d.z;
  const int64_t bx = b.x - d.x, by = b.y - d.y, bz = b.z - d.z;
  const int64_t cx = c.x - d.x, cy = c.y - d.y, cz = c.z - d.z;
  return signOf(multiply(Int128(bx) * cy - Int128(by) * cx, az) +
                multiply(Int128(cx) * ay - Int128(cy) * ax, bz) +
                multiply(Int128(ax) * by - Int128(ay) * bx, cz));
}

// The filter's expression evaluated naively in double.
int naive2d(Vec2d a, Vec2d b, Vec2d c) {
  return signOf((a.x - c.x) * (b.y - c.y) - (a.y - c.y) * (b.x - c.x));
}
int naive3d(Vec3d a, Vec3d b, Vec3d c, Vec3d d) {
  const double adx = a.x - d.x, bdx = b.x - d.x, cdx = c.x - d.x;
  const double ady = a.y - d.y, bdy = b.y - d.y, cdy = c.y - d.y;
  const double adz = a.z - d.z, bdz = b.z - d.z, cdz = c.z - d.z;
  return signOf(adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) +
                cdz * (adx * bdy - bdx * ady));
}

struct Rng {
  std::mt19937_64 gen;
  explicit Rng(uint64_t seed) : gen(seed) {}
  int64_t range(int64_t lo, int64_t hi) {
    return std::uniform_int_distribution<int64_t>(lo, hi)(gen);
  }
  // Uniform in [−2^bits, 2^bits].
  int64_t bits(int b) { return range(-(int64_t(1) << b), int64_t(1) << b); }
  int below(int n) { return int(range(0, n - 1)); }
};

Vec2d scaled(Vec2d p, int k) {
  return {std::ldexp(p.x, k), std::ldexp(p.y, k)};
}
Vec3d scaled(Vec3d p, int k) {
  return {std::ldexp(p.x, k), std::ldexp(p.y, k), std::ldexp(p.z, k)};
}

// ---------------------------------------------------------------- conventions

TEST(Predicates, Orient3dIsPositiveWhenDIsBelowCounterClockwiseABC) {
  const Vec3d a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  EXPECT_EQ(orient3d(a, b, c, {0, 0, -1}), 1.0);  // det[a − d, b − d, c − d]
  EXPECT_EQ(orient3d(a, b, c, {0.25, 0.25, 2}), -2.0);
  EXPECT_EQ(orient3d(a, b, c, {7, -3, 0}), 0.0);
  EXPECT_EQ(orient3dSign(a, b, c, {0, 0, -1}), 1);
  EXPECT_EQ(orient3dSign(b, a, c, {0, 0, -1}), -1);  // swapping two points flips the sign
  EXPECT_EQ(orient3dSign(a, b, c, {5, 5, 0}), 0);
}

TEST(Predicates, Orient2dIsPositiveForCounterClockwise) {
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1.0);
  EXPECT_EQ(orient2dSign({0, 0}, {0, 1}, {1, 0}), -1);
  EXPECT_EQ(orient2dSign({0, 0}, {1, 1}, {3, 3}), 0);
}

// The classroom example (Kettner, Mehlhorn, Pion, Schirra, Yap): points p = (0.5 + i·2^−53,
// 0.5 + j·2^−53) against the line through q = (12, 12), r = (24, 24). Exactly,
// orient2d(p, q, r) = 12·(p_y − p_x), whose sign is sign(j − i).
TEST(Predicates, Orient2dExactNearTheDiagonal) {
  const Vec2d q{12, 12}, r{24, 24};
  int naiveWrong = 0;
  for (int i = 0; i < 256; ++i) {
    for (int j = 0; j < 256; ++j) {
      const Vec2d p{0.5 + std::ldexp(double(i), -53), 0.5 + std::ldexp(double(j), -53)};
      const int expected = (j > i) - (j < i);
      ASSERT_EQ(orient2dSign(p, q, r), expected) << i << " " << j;
      ASSERT_EQ(orient2dSign(q, r, p), expected) << i << " " << j;
      naiveWrong += naive2d(p, q, r) != expected;
    }
  }
  std::printf("[ naive ] classroom grid: %d of 65536 naive signs wrong\n", naiveWrong);
  EXPECT_GT(naiveWrong, 1000);
}

TEST(Predicates, NonFiniteInputGivesNaNAndSignZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {nan, inf, -inf}) {
    for (int slot = 0; slot < 12; ++slot) {
      Vec3d p[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
      p[slot / 3][slot % 3] = bad;
      EXPECT_TRUE(std::isnan(orient3d(p[0], p[1], p[2], p[3]))) << slot << " " << bad;
      EXPECT_EQ(orient3dSign(p[0], p[1], p[2], p[3]), 0) << slot << " " << bad;
    }
    for (int slot = 0; slot < 6; ++slot) {
      Vec2d p[3] = {{0, 0}, {1, 0}, {0, 1}};
      p[slot / 2][slot % 2] = bad;
      EXPECT_TRUE(std::isnan(orient2d(p[0], p[1], p[2]))) << slot << " " << bad;
      EXPECT_EQ(orient2dSign(p[0], p[1], p[2]), 0) << slot << " " << bad;
    }
  }
  // ∞ − ∞ inside the differences, and all-infinite input.
  EXPECT_EQ(orient2dSign({inf, 0}, {inf, 1}, {inf, 2}), 0);
  EXPECT_EQ(orient3dSign({inf, inf, inf}, {inf, 0, 0}, {0, inf, 0}, {0, 0, inf}), 0);
}

// ---------------------------------------------------------------- orient3d vs __int128

// One random configuration of four points, |coordinates| ≤ 2^40.
void makeCase3(Rng& rng, P3 (&p)[4]) {
  const int kind = rng.below(5);
  if (kind == 0) {  // generic, at a random scale (small scales give exact degeneracies too)
    const int b = 1 + rng.below(40);
    for (P3& q : p) q = {rng.bits(b), rng.bits(b), rng.bits(b)};
    return;
  }
  // Coplanar: o + i·u + j·v, |o| ≤ 2^39, |u|, |v| ≤ 2^m, |i|, |j| ≤ 2^(37−m).
  const int m = 1 + rng.below(30);
  const int n = 37 - m;
  const P3 o{rng.bits(39), rng.bits(39), rng.bits(39)};
  const P3 u{rng.bits(m), rng.bits(m), rng.bits(m)};
  const P3 v{rng.bits(m), rng.bits(m), rng.bits(m)};
  for (int k = 0; k < 4; ++k) {
    const int64_t i = rng.bits(n);
    const int64_t j = (kind == 3 && k < 3) ? 0 : rng.bits(n);  // kind 3: three collinear
    p[k] = {o.x + i * u.x + j * v.x, o.y + i * u.y + j * v.y, o.z + i * u.z + j * v.z};
  }
  if (kind >= 2) {  // ±1 on one coordinate of one point
    int64_t* c = &p[rng.below(4)].x + rng.below(3);
    *c += rng.below(2) ? 1 : -1;
  }
}

TEST(Predicates, Orient3dMatchesInt128) {
  Rng rng(20240611);
  constexpr int kCases = 1'000'000;
  int naiveWrong = 0, zeros = 0, translatedZeros = 0;
  for (int n = 0; n < kCases; ++n) {
    P3 p[4];
    makeCase3(rng, p);
    const int expected = refOrient3d(p[0], p[1], p[2], p[3]);
    const Vec3d a = toD(p[0]), b = toD(p[1]), c = toD(p[2]), d = toD(p[3]);
    const double value = orient3d(a, b, c, d);
    ASSERT_EQ(signOf(value), expected) << n;
    ASSERT_EQ(orient3dSign(a, b, c, d), expected) << n;
    naiveWrong += naive3d(a, b, c, d) != expected;
    zeros += expected == 0;
    if (n % 2 == 0) {
      // Scaled by 2^k: every nonzero |coordinate| stays in [2^−300, 2^300].
      const int k = int(rng.range(-300, 260));
      ASSERT_EQ(orient3dSign(scaled(a, k), scaled(b, k), scaled(c, k), scaled(d, k)), expected)
          << n << " k=" << k;
    } else {
      // Translated by an integer vector, |t| ≤ 2^52 − 2^40: still exact integers below 2^53.
      const int64_t lim = (int64_t(1) << 52) - (int64_t(1) << 40);
      const Vec3d t{double(rng.range(-lim, lim)), double(rng.range(-lim, lim)),
                    double(rng.range(-lim, lim))};
      ASSERT_EQ(orient3dSign(a + t, b + t, c + t, d + t), expected) << n;
      translatedZeros += expected == 0;
    }
  }
  std::printf("[ naive ] orient3d: %d of %d naive signs wrong (%d exact zeros)\n", naiveWrong,
              kCases, zeros);
  EXPECT_GT(naiveWrong, 1000);
  EXPECT_GT(zeros, 10000);
  EXPECT_GT(translatedZeros, 1000);
}

// Wide range (Int256 reference): coordinates m·2^e, |m| < 2^24, 0 ≤ e ≤ 36, so differences of
// points at different scales need up to 61 bits and are inexact in double — the two-component
// difference expansions are exercised. Coplanar points lie on the plane z = x + y (x and y with
// exponents within 25 of each other, so z is exact); the perturbation is ±max(1, ulp(z)).
TEST(Predicates, Orient3dWideRangeMatchesInt256) {
  Rng rng(77);
  constexpr int kCases = 200'000;
  int naiveWrong = 0, inexactDifferences = 0, zeros = 0;
  auto coordinate = [&](int e) { return (rng.range(-(1 << 24) + 1, (1 << 24) - 1)) << e; };
  for (int n = 0; n < kCases; ++n) {
    P3 p[4];
    const int kind = rng.below(3);
    for (P3& q : p) {
      const int e = rng.below(37);
      const int e2 = std::max(0, std::min(36, e + int(rng.range(-25, 25))));
      q.x = coordinate(e);
      q.y = coordinate(kind == 0 ? rng.below(37) : e2);
      q.z = kind == 0 ? coordinate(rng.below(37)) : q.x + q.y;
    }
    if (kind == 2) {
      P3& q = p[rng.below(4)];
      const double z = double(q.z);
      const int64_t ulp = z == 0 ? 1 : int64_t(std::max(1.0, std::ldexp(1.0, std::ilogb(z) - 52)));
      q.z += rng.below(2) ? ulp : -ulp;
    }
    const Vec3d a = toD(p[0]), b = toD(p[1]), c = toD(p[2]), d = toD(p[3]);
    ASSERT_EQ(double(p[0].z), a.z);  // inputs are exact
    ASSERT_EQ(int64_t(b.z), p[1].z);
    const int expected = refOrient3dWide(p[0], p[1], p[2], p[3]);
    ASSERT_EQ(orient3dSign(a, b, c, d), expected) << n;
    const int k = int(rng.range(-300, 239));  // |coordinate| < 2^61
    ASSERT_EQ(orient3dSign(scaled(a, k), scaled(b, k), scaled(c, k), scaled(d, k)), expected);
    naiveWrong += naive3d(a, b, c, d) != expected;
    zeros += expected == 0;
    for (int i = 0; i < 3; ++i) {
      inexactDifferences += int64_t(toD(p[i]).x - d.x) != p[i].x - p[3].x;
    }
  }
  std::printf("[ naive ] orient3d wide: %d of %d naive signs wrong, %d inexact differences\n",
              naiveWrong, kCases, inexactDifferences);
  EXPECT_GT(naiveWrong, 1000);
  EXPECT_GT(inexactDifferences, 10000);
  EXPECT_GT(zeros, 10000);
}

// ---------------------------------------------------------------- orient2d vs __int128

// |coordinates| ≤ 2^53 (exact doubles; their differences may be inexact).
void makeCase2(Rng& rng, P2 (&p)[3], int maxBits) {
  const int kind = rng.below(4);
  if (kind == 0) {
    const int b = 1 + rng.below(maxBits);
    for (P2& q : p) q = {rng.bits(b), rng.bits(b)};
    return;
  }
  // Collinear: o + i·u, |o| ≤ 2^(maxBits−1), |i·u| ≤ 2^(maxBits−2).
  const int m = 1 + rng.below(maxBits - 3);
  const P2 o{rng.bits(maxBits - 1), rng.bits(maxBits - 1)};
  const P2 u{rng.bits(m), rng.bits(m)};
  for (P2& q : p) {
    const int64_t i = rng.bits(maxBits - 2 - m);
    q = {o.x + i * u.x, o.y + i * u.y};
  }
  if (kind >= 2) {
    int64_t* c = &p[rng.below(3)].x + rng.below(2);
    *c += rng.below(2) ? 1 : -1;
  }
}

TEST(Predicates, Orient2dMatchesInt128) {
  Rng rng(9001);
  constexpr int kCases = 1'000'000;
  int naiveWrong = 0, zeros = 0;
  for (int n = 0; n < kCases; ++n) {
    P2 p[3];
    const bool big = n % 2 == 0;  // 2^53 coordinates, or 2^40 ones that can be translated
    makeCase2(rng, p, big ? 53 : 40);
    const int expected = refOrient2d(p[0], p[1], p[2]);
    const Vec2d a = toD(p[0]), b = toD(p[1]), c = toD(p[2]);
    ASSERT_EQ(signOf(orient2d(a, b, c)), expected) << n;
    ASSERT_EQ(orient2dSign(a, b, c), expected) << n;
    naiveWrong += naive2d(a, b, c) != expected;
    zeros += expected == 0;
    if (big) {
      const int k = int(rng.range(-450, 397));  // nonzero |coordinate| in [2^−450, 2^450]
      ASSERT_EQ(orient2dSign(scaled(a, k), scaled(b, k), scaled(c, k)), expected) << n;
    } else {
      const int64_t lim = (int64_t(1) << 52) - (int64_t(1) << 40);
      const Vec2d t{double(rng.range(-lim, lim)), double(rng.range(-lim, lim))};
      ASSERT_EQ(orient2dSign(a + t, b + t, c + t), expected) << n;
    }
  }
  std::printf("[ naive ] orient2d: %d of %d naive signs wrong (%d exact zeros)\n", naiveWrong,
              kCases, zeros);
  EXPECT_GT(naiveWrong, 1000);
  EXPECT_GT(zeros, 10000);
}

// Wide range: coordinates m·2^e, |m| < 2^23, 0 ≤ e ≤ 36, collinear on y = ±2^s·x, s ≤ 2
// (exact), and ±max(1, ulp) perturbations; most differences between scales are inexact.
TEST(Predicates, Orient2dWideRangeMatchesInt128) {
  Rng rng(4242);
  constexpr int kCases = 300'000;
  int naiveWrong = 0, zeros = 0;
  for (int n = 0; n < kCases; ++n) {
    const int kind = rng.below(3);
    const int s = rng.below(3);
    const int64_t sign = rng.below(2) ? 1 : -1;
    P2 p[3];
    for (P2& q : p) {
      q.x = rng.range(-(1 << 23) + 1, (1 << 23) - 1) << rng.below(37);
      q.y =
          kind == 0 ? rng.range(-(1 << 23) + 1, (1 << 23) - 1) << rng.below(39) : sign * (q.x << s);
    }
    if (kind == 2) {
      P2& q = p[rng.below(3)];
      const double y = double(q.y);
      const int64_t ulp = y == 0 ? 1 : int64_t(std::max(1.0, std::ldexp(1.0, std::ilogb(y) - 52)));
      q.y += rng.below(2) ? ulp : -ulp;
    }
    const Vec2d a = toD(p[0]), b = toD(p[1]), c = toD(p[2]);
    ASSERT_EQ(int64_t(a.y), p[0].y);
    const int expected = refOrient2d(p[0], p[1], p[2]);
    ASSERT_EQ(orient2dSign(a, b, c), expected) << n;
    const int k = int(rng.range(-450, 389));
    ASSERT_EQ(orient2dSign(scaled(a, k), scaled(b, k), scaled(c, k)), expected) << n;
    naiveWrong += naive2d(a, b, c) != expected;
    zeros += expected == 0;
  }
  std::printf("[ naive ] orient2d wide: %d of %d naive signs wrong\n", naiveWrong, kCases);
  EXPECT_GT(naiveWrong, 1000);
  EXPECT_GT(zeros, 10000);
}

}  // namespace
}  // namespace tessera

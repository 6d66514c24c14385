// Tests for 2D scan conversion — seed 004 slides 1–12 (src/tessera/raster/draw2d.cpp) and its
// JSON input (draw2d_json.cpp). References are independent: Bresenham against the exact
// rational rounding of the ideal line, antialiased coverage against supersampling and the
// line's length, the scanline fill against pointInPolygon at every pixel centre, flood fills
// against a breadth-first search; small fixtures are drawn by hand.
#include "tessera/raster/draw2d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include "tessera/raster/draw2d_json.h"

namespace tessera {
namespace {

using Contours = std::vector<Contour2d>;

int64_t floorDiv(int64_t a, int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// The ideal line's minor coordinate at major coordinate u, rounded half up: floor(v + ½) with
// v = a_minor + Δminor·(u − a_major)/Δmajor, in exact integers.
int64_t idealRounded(Vec2i a, Vec2i b, bool x_major, int64_t u) {
  int64_t am = x_major ? a.y : a.x, aM = x_major ? a.x : a.y;
  int64_t dm = x_major ? int64_t(b.y) - a.y : int64_t(b.x) - a.x;
  int64_t dM = x_major ? int64_t(b.x) - a.x : int64_t(b.y) - a.y;
  if (dM < 0) {
    dm = -dm;
    dM = -dM;
  }
  return am + floorDiv(2 * dm * (u - aM) + dM, 2 * dM);
}

bool xMajor(Vec2i a, Vec2i b) {
  return std::abs(b.x - a.x) >= std::abs(b.y - a.y);
}

std::vector<Vec2i> referenceLine(Vec2i a, Vec2i b) {
  if (a == b) return {a};
  const bool xm = xMajor(a, b);
  const int64_t from = xm ? a.x : a.y, to = xm ? b.x : b.y, step = to >= from ? 1 : -1;
  std::vector<Vec2i> out;
  for (int64_t u = from;; u += step) {
    const int64_t v = idealRounded(a, b, xm, u);
    out.push_back(xm ? Vec2i{int32_t(u), int32_t(v)} : Vec2i{int32_t(v), int32_t(u)});
    if (u == to) break;
  }
  return out;
}

// Consecutive pixels are 8-neighbours, from a to b, one per step of the major axis.
::testing::AssertionResult isEightPath(const std::vector<Vec2i>& p, Vec2i a, Vec2i b) {
  if (p.empty() || p.front() != a || p.back() != b)
    return ::testing::AssertionFailure() << "does not run from a to b";
  const size_t steps = size_t(std::max(std::abs(b.x - a.x), std::abs(b.y - a.y)));
  if (p.size() != steps + 1) return ::testing::AssertionFailure() << p.size() << " pixels";
  for (size_t i = 1; i < p.size(); ++i)
    if (std::max(std::abs(p[i].x - p[i - 1].x), std::abs(p[i].y - p[i - 1].y)) != 1)
      return ::testing::AssertionFailure() << "gap at pixel " << i;
  return ::testing::AssertionSuccess();
}

using PixelSet = std::set<std::pair<int, int>>;

// 8-connectedness of a set by breadth-first search.
bool eightConnected(const PixelSet& s) {
  if (s.empty()) return true;
  PixelSet seen = {*s.begin()};
  std::deque<std::pair<int, int>> q = {*s.begin()};
  while (!q.empty()) {
    auto [x, y] = q.front();
    q.pop_front();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        std::pair<int, int> n{x + dx, y + dy};
        if (s.count(n) && seen.insert(n).second) q.push_back(n);
      }
  }
  return seen.size() == s.size();
}

Image blank(int w, int h, Color8 c = {255, 255, 255, 255}) {
  Image im(w, h, 4);
  const uint8_t v[4] = {c.r, c.g, c.b, c.a};
  im.fill(v);
  return im;
}

bool pixelIs(const Image& im, int x, int y, Color8 c) {
  const uint8_t* p = im.at(x, y);
  return p[0] == c.r && p[1] == c.g && p[2] == c.b && p[3] == c.a;
}

PixelSet paintedPixels(const Image& im, Color8 c) {
  PixelSet s;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (pixelIs(im, x, y, c)) s.insert({x, y});
  return s;
}

constexpr Color8 kBlack{0, 0, 0, 255};
constexpr Color8 kRed{255, 0, 0, 255};

// ---- Lines ----------------------------------------------------------------------------------

TEST(Bresenham, EqualsTheRoundedIdealLineInEveryOctantAndDirection) {
  int lines = 0;
  for (int x0 = -7; x0 <= 7; ++x0)
    for (int y0 = -7; y0 <= 7; ++y0)
      for (int x1 = -7; x1 <= 7; ++x1)
        for (int y1 = -7; y1 <= 7; ++y1) {
          const Vec2i a{x0, y0}, b{x1, y1};
          const auto p = bresenhamPixels(a, b);
          ASSERT_EQ(p, referenceLine(a, b)) << x0 << "," << y0 << " → " << x1 << "," << y1;
          auto back = bresenhamPixels(b, a);
          std::reverse(back.begin(), back.end());
          ASSERT_EQ(back, p);
          ++lines;
        }
  EXPECT_EQ(lines, 15 * 15 * 15 * 15);
}

TEST(Bresenham, LongLinesMatchTheReference) {
  std::mt19937 rng(12111);
  std::uniform_int_distribution<int> c(-100000, 100000);
  for (int k = 0; k < 20; ++k) {
    const Vec2i a{c(rng), c(rng)}, b{c(rng), c(rng)};
    ASSERT_EQ(bresenhamPixels(a, b), referenceLine(a, b)) << k;
  }
}

TEST(Bresenham, ClippedDrawingIsTheLineInsideTheImage) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> cx(-50, 90), cy(-50, 70);
  for (int k = 0; k < 500; ++k) {
    const Vec2i a{cx(rng), cy(rng)}, b{cx(rng), cy(rng)};
    Image im = blank(40, 30);
    drawBresenham(im, a, b, kBlack);
    PixelSet want;
    for (Vec2i p : referenceLine(a, b))
      if (p.x >= 0 && p.y >= 0 && p.x < 40 && p.y < 30) want.insert({p.x, p.y});
    ASSERT_EQ(paintedPixels(im, kBlack), want) << k;
  }
  // Endpoints half a billion pixels away: the closed-form start gives the same pixels as the
  // reference evaluated at the image's columns (or rows).
  const std::pair<Vec2i, Vec2i> far[] = {{{-500000000, -400000000}, {500000000, 400000000}},
                                         {{-3, -400000000}, {60, 400000000}},
                                         {{536870912, 20}, {-536870912, 30}},
                                         {{20, 536870912}, {30, -536870912}}};
  for (const auto& [a, b] : far) {
    Image im = blank(64, 64);
    drawBresenham(im, a, b, kBlack);
    PixelSet want;
    const bool xm = xMajor(a, b);
    for (int64_t u = 0; u < 64; ++u) {
      const int64_t v = idealRounded(a, b, xm, u);
      if (v >= 0 && v < 64) want.insert(xm ? std::pair{int(u), int(v)} : std::pair{int(v), int(u)});
    }
    EXPECT_EQ(paintedPixels(im, kBlack), want) << a.x << "," << a.y;
    EXPECT_FALSE(want.empty());
  }
}

TEST(Lines, EveryAlgorithmGivesAConnectedEightPath) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> c(-300, 300);
  for (int k = 0; k < 1000; ++k) {
    const Vec2i a{c(rng), c(rng)}, b{k % 10 == 0 ? a.x : c(rng), k % 10 == 1 ? a.y : c(rng)};
    const auto eq = lineEquationPixels(a, b);
    const auto dd = ddaPixels(a, b);
    const auto br = bresenhamPixels(a, b);
    ASSERT_TRUE(isEightPath(eq, a, b)) << "equation " << k;
    ASSERT_TRUE(isEightPath(dd, a, b)) << "dda " << k;
    ASSERT_TRUE(isEightPath(br, a, b)) << "bresenham " << k;
    // Each pixel within half a pixel (plus rounding) of the ideal line along the minor axis.
    const bool xm = xMajor(a, b);
    for (const auto* p : {&eq, &dd})
      for (Vec2i q : *p) {
        const double u = xm ? q.x : q.y, v = xm ? q.y : q.x;
        const double am = xm ? a.y : a.x, aM = xm ? a.x : a.y;
        const double dm = xm ? b.y - a.y : b.x - a.x, dM = xm ? b.x - a.x : b.y - a.y;
        const double ideal = dM == 0 ? am : am + dm * (u - aM) / dM;
        ASSERT_LE(std::abs(v - ideal), 0.5 + 1e-9) << k;
      }
    // The antialiased lines' pixels form one 8-connected set holding Bresenham's pixels.
    const Vec2d da{double(a.x), double(a.y)}, db{double(b.x), double(b.y)};
    for (const auto& aa : {areaLinePixels(da, db), wuLinePixels(da, db)}) {
      PixelSet s;
      for (const CoveragePixel& p : aa) s.insert({p.x, p.y});
      ASSERT_TRUE(eightConnected(s)) << k;
      if (a != b) {
        for (Vec2i q : br) ASSERT_TRUE(s.count({q.x, q.y})) << k;
      }
    }
  }
}

// Slide 2's "what's the problem?": stepping x on a steep line skips pixels; stepping the major
// axis (slide 3) does not.
TEST(Lines, LineEquationSteppingXLeavesGapsOnSteepLines) {
  const auto stepped_x = lineEquationPixels({0, 0}, {2, 10}, LineEquationAxis::kAlwaysX);
  EXPECT_EQ(stepped_x, (std::vector<Vec2i>{{0, 0}, {1, 5}, {2, 10}}));
  EXPECT_FALSE(isEightPath(stepped_x, {0, 0}, {2, 10}));
  EXPECT_TRUE(isEightPath(lineEquationPixels({0, 0}, {2, 10}), {0, 0}, {2, 10}));
  // A vertical line has no slope: stepping x gives its first pixel only.
  EXPECT_EQ(lineEquationPixels({3, 1}, {3, 5}, LineEquationAxis::kAlwaysX),
            (std::vector<Vec2i>{{3, 1}}));
  EXPECT_EQ(ddaPixels({4, 4}, {4, 4}), (std::vector<Vec2i>{{4, 4}}));
  EXPECT_EQ(bresenhamPixels({4, 4}, {4, 4}), (std::vector<Vec2i>{{4, 4}}));
}

// The floating-point algorithms round like Bresenham wherever the ideal line is not exactly
// halfway between two pixels.
TEST(Lines, DdaAndLineEquationAgreeWithBresenhamAwayFromTies) {
  int ties = 0;
  for (int x0 = -6; x0 <= 6; ++x0)
    for (int y0 = -6; y0 <= 6; ++y0)
      for (int x1 = -6; x1 <= 6; ++x1)
        for (int y1 = -6; y1 <= 6; ++y1) {
          const Vec2i a{x0, y0}, b{x1, y1};
          const auto br = bresenhamPixels(a, b);
          const auto eq = lineEquationPixels(a, b);
          const auto dd = ddaPixels(a, b);
          const bool xm = xMajor(a, b);
          const int64_t dm = xm ? y1 - y0 : x1 - x0, dM = xm ? x1 - x0 : y1 - y0;
          for (size_t i = 0; i < br.size(); ++i) {
            // A tie: Δminor·i/Δmajor has fractional part exactly ½.
            const bool tie =
                dM != 0 && (2 * std::abs(dm) * int64_t(i)) % (2 * std::abs(dM)) == std::abs(dM);
            ties += tie;
            if (tie) continue;
            ASSERT_EQ(eq[i], br[i]) << x0 << "," << y0 << " → " << x1 << "," << y1;
            ASSERT_EQ(dd[i], br[i]) << x0 << "," << y0 << " → " << x1 << "," << y1;
          }
        }
  EXPECT_GT(ties, 1000);
}

TEST(Lines, ClippedDrawingEqualsTheListInsideTheImage) {
  std::mt19937 rng(9);
  std::uniform_int_distribution<int> cx(-60, 100), cy(-60, 90);
  for (int k = 0; k < 300; ++k) {
    const Vec2i a{cx(rng), cy(rng)}, b{cx(rng), cy(rng)};
    auto inside = [](const std::vector<Vec2i>& p) {
      PixelSet s;
      for (Vec2i q : p)
        if (q.x >= 0 && q.y >= 0 && q.x < 48 && q.y < 32) s.insert({q.x, q.y});
      return s;
    };
    Image im = blank(48, 32);
    drawLineEquation(im, a, b, kBlack);
    ASSERT_EQ(paintedPixels(im, kBlack), inside(lineEquationPixels(a, b))) << k;
    // DDA restarts its sum where a clipped line enters: equal when it starts inside.
    if (a.x >= 0 && a.y >= 0 && a.x < 48 && a.y < 32) {
      Image d = blank(48, 32);
      drawDda(d, a, b, kBlack);
      ASSERT_EQ(paintedPixels(d, kBlack), inside(ddaPixels(a, b))) << k;
    }
  }
}

// ---- Antialiased lines --------------------------------------------------------------------

TEST(AntialiasedLines, AreaCoveragesByHand) {
  // (0,0)–(4,0): the rectangle [0, 4] × [−½, ½] covers the end pixels half.
  auto p = areaLinePixels({0, 0}, {4, 0});
  ASSERT_EQ(p.size(), 5u);
  const double want[5] = {0.5, 1, 1, 1, 0.5};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(p[size_t(i)].x, i);
    EXPECT_EQ(p[size_t(i)].y, 0);
    EXPECT_NEAR(p[size_t(i)].coverage, want[i], 1e-12);
  }
  // Vertical, centred between two columns: four rows of two half-covered pixels... and ends.
  p = areaLinePixels({2.5, 1}, {2.5, 3});
  std::map<std::pair<int, int>, double> cov;
  for (const CoveragePixel& c : p) cov[{c.x, c.y}] = c.coverage;
  const std::map<std::pair<int, int>, double> expect = {
      {{2, 1}, 0.25}, {{3, 1}, 0.25}, {{2, 2}, 0.5}, {{3, 2}, 0.5}, {{2, 3}, 0.25}, {{3, 3}, 0.25}};
  ASSERT_EQ(cov.size(), expect.size());
  for (const auto& [k, v] : expect) EXPECT_NEAR(cov[k], v, 1e-12);
  EXPECT_TRUE(areaLinePixels({3, 3}, {3, 3}).empty());  // no length, no area
}

TEST(AntialiasedLines, AreaCoveragesSumToTheLength) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> c(-40, 40);
  for (int k = 0; k < 500; ++k) {
    const Vec2d a{c(rng), c(rng)}, b{c(rng), c(rng)};
    double sum = 0;
    for (const CoveragePixel& p : areaLinePixels(a, b)) {
      ASSERT_GT(p.coverage, 0);
      ASSERT_LE(p.coverage, 1);
      sum += p.coverage;
    }
    ASSERT_NEAR(sum, length(b - a), 1e-9 * (1 + length(b - a))) << k;
  }
}

// Coverage against 96×96 point samples of each pixel tested against the rectangle.
TEST(AntialiasedLines, AreaCoverageMatchesSupersampling) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> c(0, 8);
  for (int k = 0; k < 40; ++k) {
    const Vec2d a{c(rng), c(rng)}, b{c(rng), c(rng)};
    const double len = length(b - a);
    if (len < 0.5) continue;
    const Vec2d dir = (b - a) / len;
    std::map<std::pair<int, int>, double> cov;
    for (const CoveragePixel& p : areaLinePixels(a, b)) cov[{p.x, p.y}] = p.coverage;
    const int n = 96;
    for (int py = -2; py <= 10; ++py)
      for (int px = -2; px <= 10; ++px) {
        int in = 0;
        for (int sy = 0; sy < n; ++sy)
          for (int sx = 0; sx < n; ++sx) {
            const Vec2d s{px - 0.5 + (sx + 0.5) / n, py - 0.5 + (sy + 0.5) / n};
            const double along = dot(s - a, dir), across = cross(dir, s - a);
            in += along >= 0 && along <= len && std::abs(across) <= 0.5;
          }
        const double ref = double(in) / (n * n);
        const double got = cov.count({px, py}) ? cov[{px, py}] : 0.0;
        ASSERT_NEAR(got, ref, 0.035) << k << " pixel " << px << "," << py;
      }
  }
}

TEST(AntialiasedLines, WuByHand) {
  // (0,0)–(4,1): y = 0, ¼, ½, ¾, 1 at the columns; the end columns count half.
  const auto p = wuLinePixels({0, 0}, {4, 1});
  std::map<std::pair<int, int>, double> cov;
  for (const CoveragePixel& c : p) cov[{c.x, c.y}] = c.coverage;
  const std::map<std::pair<int, int>, double> expect = {
      {{0, 0}, 0.5}, {{1, 0}, 0.75}, {{1, 1}, 0.25}, {{2, 0}, 0.5},
      {{2, 1}, 0.5}, {{3, 0}, 0.25}, {{3, 1}, 0.75}, {{4, 1}, 0.5}};
  ASSERT_EQ(cov.size(), expect.size());
  for (const auto& [k, v] : expect) EXPECT_NEAR(cov[k], v, 1e-12) << k.first << "," << k.second;
}

// Wu's column weights are the parts of the columns the segment spans: the sum is the extent
// along the major axis, length · cos θ.
TEST(AntialiasedLines, WuCoveragesSumToTheMajorExtent) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> c(-40, 40);
  for (int k = 0; k < 500; ++k) {
    const Vec2d a{c(rng), c(rng)}, b{c(rng), c(rng)};
    double sum = 0;
    for (const CoveragePixel& p : wuLinePixels(a, b)) {
      ASSERT_GT(p.coverage, 0);
      ASSERT_LE(p.coverage, 1 + 1e-12);
      sum += p.coverage;
    }
    const double extent = std::max(std::abs(b.x - a.x), std::abs(b.y - a.y));
    ASSERT_NEAR(sum, extent, 1e-9 * (1 + extent)) << k;
  }
}

TEST(AntialiasedLines, DrawingBlendsByCoverageAndClips) {
  Image im = blank(4, 3);
  drawAreaLine(im, {0, 1}, {6, 1}, kBlack);  // leaves the image on the right
  // Pixel (0,1) is half covered: 255 + (0 − 255)·½ = 127.5 → 128; (1..3, 1) fully.
  EXPECT_EQ(im.at(0, 1)[0], 128);
  EXPECT_EQ(im.at(1, 1)[0], 0);
  EXPECT_EQ(im.at(3, 1)[0], 0);
  EXPECT_EQ(im.at(1, 0)[0], 255);
  EXPECT_EQ(im.at(1, 0)[3], 255);
  Image w = blank(4, 3);
  drawWuLine(w, {-10, 1.25}, {10, 1.25}, kBlack);
  EXPECT_EQ(w.at(2, 1)[0], 64);   // 255·¼ = 63.75
  EXPECT_EQ(w.at(2, 2)[0], 191);  // 255·¾ = 191.25
  // Half-transparent colour: alpha = coverage · a/255.
  Image t = blank(4, 3);
  drawAreaLine(t, {-1, 1}, {5, 1}, Color8{0, 0, 0, 51});
  EXPECT_EQ(t.at(2, 1)[0], 204);  // 255·(1 − 0.2)
}

// ---- Scanline polygon fill ----------------------------------------------------------------

std::vector<std::string> mask(const std::vector<PixelSpan>& spans, int w, int h) {
  std::vector<std::string> rows(size_t(h), std::string(size_t(w), '.'));
  for (const PixelSpan& s : spans)
    for (int x = s.x0; x < s.x1; ++x) rows[size_t(s.y)][size_t(x)] = '#';
  return rows;
}

std::vector<std::string> referenceMask(const Contours& poly, FillRule rule, int w, int h) {
  std::vector<std::string> rows(size_t(h), std::string(size_t(w), '.'));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (pointInPolygon(poly, {x + 0.5, y + 0.5}, rule)) rows[size_t(y)][size_t(x)] = '#';
  return rows;
}

TEST(ScanlineFill, FixturesByHand) {
  // The square [1, 5) × [1, 4): pixels whose centres it holds.
  EXPECT_EQ(mask(polygonSpans(Contours{{{1, 1}, {5, 1}, {5, 4}, {1, 4}}}, FillRule::kEvenOdd, 6, 5),
                 6, 5),
            (std::vector<std::string>{"......", ".####.", ".####.", ".####.", "......"}));
  // The triangle (0,0), (8,0), (0,8): centres with x + y + 1 < 8; those on the hypotenuse (a
  // right edge) are out.
  EXPECT_EQ(mask(polygonSpans(Contours{{{0, 0}, {8, 0}, {0, 8}}}, FillRule::kNonZero, 8, 8), 8, 8),
            (std::vector<std::string>{"#######.", "######..", "#####...", "####....", "###.....",
                                      "##......", "#.......", "........"}));
  // Slide 11's star: the centre has winding 2, filled by non-zero only.
  Contour2d star;
  for (int k = 0; k < 5; ++k) {
    const double a = std::numbers::pi / 2 + k * 4 * std::numbers::pi / 5;
    star.push_back({5.5 + 5.5 * std::cos(a), 5.5 - 5.5 * std::sin(a)});
  }
  const auto odd = mask(polygonSpans(Contours{star}, FillRule::kEvenOdd, 11, 11), 11, 11);
  const auto nonzero = mask(polygonSpans(Contours{star}, FillRule::kNonZero, 11, 11), 11, 11);
  EXPECT_EQ(odd[5][5], '.');
  EXPECT_EQ(nonzero[5][5], '#');
  for (int y = 0; y < 11; ++y)
    for (int x = 0; x < 11; ++x)
      if (odd[size_t(y)][size_t(x)] == '#') {
        EXPECT_EQ(nonzero[size_t(y)][size_t(x)], '#');
      }
}

Contour2d randomContour(std::mt19937& rng, int n, double lo_x, double hi_x, double lo_y,
                        double hi_y, bool half_integers) {
  std::uniform_real_distribution<double> ux(lo_x, hi_x), uy(lo_y, hi_y);
  Contour2d c;
  for (int i = 0; i < n; ++i) {
    Vec2d p{ux(rng), uy(rng)};
    if (half_integers) p = {std::round(2 * p.x) / 2, std::round(2 * p.y) / 2};
    c.push_back(p);
  }
  return c;
}

// The fill rule test of the issue: every pixel of the scanline fill is exactly the point test
// at its centre, for random polygons that self-intersect, have several contours and leave the
// image; half-integer vertices put vertices and edges exactly on pixel centres.
TEST(ScanlineFill, FillRulesEqualPointInPolygonOnRandomPolygons) {
  std::mt19937 rng(12111);
  const int w = 64, h = 48;
  for (int trial = 0; trial < 400; ++trial) {
    const bool half = trial % 2 == 1;
    Contours poly;
    for (int c = 0; c < 1 + trial % 3; ++c)
      poly.push_back(randomContour(rng, 3 + (trial * 7) % 20, -10, 74, -10, 58, half));
    for (FillRule rule : {FillRule::kEvenOdd, FillRule::kNonZero}) {
      const auto spans = polygonSpans(poly, rule, w, h);
      for (const PixelSpan& s : spans) {
        ASSERT_TRUE(s.y >= 0 && s.y < h && s.x0 >= 0 && s.x0 < s.x1 && s.x1 <= w);
      }
      ASSERT_EQ(mask(spans, w, h), referenceMask(poly, rule, w, h)) << "trial " << trial;
      Image im = blank(w, h);
      fillPolygon(im, poly, rule, kRed);
      PixelSet from_spans;
      for (const PixelSpan& s : spans)
        for (int x = s.x0; x < s.x1; ++x) from_spans.insert({x, s.y});
      ASSERT_EQ(paintedPixels(im, kRed), from_spans);
    }
  }
}

// Two polygons that share an edge cover each pixel near it exactly once (the half-open rule).
TEST(ScanlineFill, PolygonsSharingAnEdgeCoverEveryPixelOnce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 32);
  for (int trial = 0; trial < 100; ++trial) {
    // The square [0, 32]² cut by a random segment from its bottom side to its top side.
    const Vec2d p{u(rng), 0}, q{u(rng), 32};
    const Contours left = {{{0, 0}, p, q, {0, 32}}};
    const Contours right = {{p, {32, 0}, {32, 32}, q}};
    std::vector<int> count(32 * 32, 0);
    for (const Contours* poly : {&left, &right})
      for (const PixelSpan& s : polygonSpans(*poly, FillRule::kNonZero, 32, 32))
        for (int x = s.x0; x < s.x1; ++x) ++count[size_t(s.y * 32 + x)];
    for (int c : count) ASSERT_EQ(c, 1) << trial;
  }
}

TEST(ScanlineFill, ClipsToTheImage) {
  const Contours huge = {{{-5e8, -5e8}, {5e8, -5e8}, {5e8, 5e8}, {-5e8, 5e8}}};
  const auto all = polygonSpans(huge, FillRule::kEvenOdd, 7, 5);
  ASSERT_EQ(all.size(), 5u);
  for (int y = 0; y < 5; ++y) EXPECT_EQ(all[size_t(y)], (PixelSpan{y, 0, 7}));
  EXPECT_TRUE(
      polygonSpans(Contours{{{10, 10}, {20, 10}, {20, 20}}}, FillRule::kEvenOdd, 7, 5).empty());
  EXPECT_TRUE(polygonSpans(huge, FillRule::kEvenOdd, 0, 5).empty());
}

// ---- Flood fill -----------------------------------------------------------------------------

// Breadth-first search over pixels equal to the seed's colour.
PixelSet referenceRegion(const Image& im, Vec2i seed, Connectivity conn) {
  auto same = [&](int x, int y) {
    return std::equal(im.at(x, y), im.at(x, y) + 4, im.at(seed.x, seed.y));
  };
  PixelSet seen = {{seed.x, seed.y}};
  std::deque<Vec2i> q = {seed};
  while (!q.empty()) {
    const Vec2i p = q.front();
    q.pop_front();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || (conn == Connectivity::k4 && dx != 0 && dy != 0)) continue;
        const int x = p.x + dx, y = p.y + dy;
        if (x < 0 || y < 0 || x >= im.width || y >= im.height || !same(x, y)) continue;
        if (seen.insert({x, y}).second) q.push_back({x, y});
      }
  }
  return seen;
}

TEST(FloodFill, MatchesBreadthFirstSearchOnRandomImages) {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 200; ++trial) {
    Image im = blank(40, 30);
    std::bernoulli_distribution wall(0.3 + 0.01 * (trial % 30));
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        if (wall(rng)) std::fill(im.at(x, y), im.at(x, y) + 3, uint8_t(0));
    const Vec2i seed{int(rng() % 40), int(rng() % 30)};
    const Connectivity conn = trial % 2 ? Connectivity::k8 : Connectivity::k4;
    const PixelSet want = referenceRegion(im, seed, conn);
    const size_t painted = floodFill(im, seed, kRed, conn);
    EXPECT_EQ(painted, want.size());
    ASSERT_EQ(paintedPixels(im, kRed), want) << trial;
  }
}

// Slide 9's fill stops at pixels of the boundary colour. A Bresenham outline is 8-connected, so
// a 4-connected fill stays inside it and an 8-connected one leaks through its diagonal steps.
//
//   ..........     4-connected from (4,4): the 13 pixels inside.
//   ....#.....     8-connected: everything but the 12 outline pixels (90 − 12 = 78).
//   ...#.#....
//   ..#...#...
//   .#.....#..
//   ..#...#...
//   ...#.#....
//   ....#.....
//   ..........
TEST(FloodFill, BoundaryFillIsTheSlidesFillAndLeaksDiagonallyWhenEightConnected) {
  auto outline = [] {
    Image im = blank(10, 9);
    const Vec2i v[4] = {{4, 1}, {7, 4}, {4, 7}, {1, 4}};
    for (int i = 0; i < 4; ++i) drawBresenham(im, v[i], v[(i + 1) % 4], kBlack);
    return im;
  };
  Image im = outline();
  EXPECT_EQ(paintedPixels(im, kBlack).size(), 12u);
  EXPECT_EQ(boundaryFill(im, {4, 4}, kBlack, kBlack, Connectivity::k4), 13u);
  const PixelSet inside = {{4, 2}, {3, 3}, {4, 3}, {5, 3}, {2, 4}, {3, 4}, {4, 4},
                           {5, 4}, {6, 4}, {3, 5}, {4, 5}, {5, 5}, {4, 6}};
  PixelSet black = paintedPixels(im, kBlack);
  for (const auto& p : inside) EXPECT_TRUE(black.count(p));
  EXPECT_EQ(black.size(), 25u);
  Image leak = outline();
  EXPECT_EQ(boundaryFill(leak, {4, 4}, kRed, kBlack, Connectivity::k8), 78u);
  // Filling with a colour already in place paints nothing; a seed outside the image neither.
  Image same = outline();
  EXPECT_EQ(floodFill(same, {4, 4}, Color8{255, 255, 255, 255}, Connectivity::k4), 0u);
  EXPECT_EQ(floodFill(same, {-1, 4}, kRed, Connectivity::k4), 0u);
  EXPECT_EQ(floodFill(same, {4, 9}, kRed, Connectivity::k4), 0u);
  EXPECT_EQ(boundaryFill(same, {4, 1}, kRed, kBlack, Connectivity::k4), 0u);  // on the boundary
}

// A recursive fill (slide 9) would nest millions of calls deep here.
TEST(FloodFill, LargeRegionsNeedNoRecursion) {
  const int n = 4000;
  Image im = blank(n, n);
  EXPECT_EQ(floodFill(im, {1234, 3210}, kRed, Connectivity::k4), size_t(n) * n);
  // A serpentine: walls on the odd rows with a gap at alternating ends, one path through all
  // 2000 even rows and the 2000 gaps (the last one a dead end on the bottom row).
  Image maze = blank(n, n);
  for (int y = 1; y < n; y += 2) {
    const int gap = (y / 2) % 2 == 0 ? n - 1 : 0;
    for (int x = 0; x < n; ++x)
      if (x != gap) std::fill(maze.at(x, y), maze.at(x, y) + 3, uint8_t(0));
  }
  const size_t path = size_t(n / 2) * n + n / 2;
  EXPECT_EQ(floodFill(maze, {0, 0}, kRed, Connectivity::k4), path);
  EXPECT_TRUE(pixelIs(maze, 0, n - 2, kRed));
  EXPECT_TRUE(pixelIs(maze, n - 1, 1, kRed));
  EXPECT_TRUE(pixelIs(maze, 0, n - 1, kRed));
  EXPECT_FALSE(pixelIs(maze, n - 1, n - 1, kRed));
}

// ---- JSON input -----------------------------------------------------------------------------

std::string errorOf(const std::string& text, const Draw2dLimits& limits = {}) {
  auto d = parseDrawing2d(text, "shapes.json", limits);
  return d ? std::string("(parsed)") : d.error();
}

TEST(Draw2dJson, ShapesDrawLikeTheCalls) {
  const std::string doc = R"({
    "size": [32, 24], "background": [10, 20, 30],
    "shapes": [
      {"line": [0, 0, 31, 23]},
      {"line": [0, 23, 31, 0], "algorithm": "dda", "color": [255, 0, 0]},
      {"line": [2, 20, 30, 21], "algorithm": "equation", "color": [0, 255, 0, 200]},
      {"line": [1.5, 3.25, 29.5, 9.75], "algorithm": "wu", "color": [0, 0, 255]},
      {"line": [1.5, 5.25, 29.5, 12.75], "algorithm": "area", "color": [9, 9, 9, 128]},
      {"polygon": [[4, 4], [20, 6], [8, 18]], "rule": "nonzero", "color": [1, 2, 3]},
      {"polygon": [[[0, 0], [12, 0], [12, 12], [0, 12]], [[3, 3], [9, 3], [9, 9], [3, 9]]],
       "color": [4, 5, 6]},
      {"fill": [16, 12], "color": [7, 8, 9], "connectivity": 8},
      {"fill": [30, 2], "color": [70, 80, 90], "boundary": [255, 0, 0]},
      {"tessellate": [[20, 2], [30, 2], [22, 10], [25, 0], [28, 10]], "rule": "nonzero",
       "color": [100, 110, 120], "edges": true, "edge_color": [1, 1, 1]}
    ]})";
  auto d = parseDrawing2d(doc, "shapes.json");
  ASSERT_TRUE(d.hasValue()) << d.error();
  ASSERT_EQ(d->shapes.size(), 10u);
  EXPECT_EQ(d->paths[3], "/shapes/3");
  ASSERT_TRUE(d->size.has_value());
  EXPECT_EQ(*d->size, (Vec2i{32, 24}));
  EXPECT_EQ(*d->background, (Color8{10, 20, 30, 255}));
  Image got = blank(32, 24, *d->background);
  ASSERT_TRUE(renderDrawing2d(got, *d, "shapes.json").isOk());

  Image want = blank(32, 24, Color8{10, 20, 30, 255});
  drawBresenham(want, {0, 0}, {31, 23}, kBlack);
  drawDda(want, {0, 23}, {31, 0}, kRed);
  drawLineEquation(want, {2, 20}, {30, 21}, Color8{0, 255, 0, 200});
  drawWuLine(want, {1.5, 3.25}, {29.5, 9.75}, Color8{0, 0, 255, 255});
  drawAreaLine(want, {1.5, 5.25}, {29.5, 12.75}, Color8{9, 9, 9, 128});
  fillPolygon(want, Contours{{{4, 4}, {20, 6}, {8, 18}}}, FillRule::kNonZero, Color8{1, 2, 3, 255});
  fillPolygon(want,
              Contours{{{0, 0}, {12, 0}, {12, 12}, {0, 12}}, {{3, 3}, {9, 3}, {9, 9}, {3, 9}}},
              FillRule::kEvenOdd, Color8{4, 5, 6, 255});
  floodFill(want, {16, 12}, Color8{7, 8, 9, 255}, Connectivity::k8);
  boundaryFill(want, {30, 2}, Color8{70, 80, 90, 255}, kRed, Connectivity::k4);
  const Contours star = {{{20, 2}, {30, 2}, {22, 10}, {25, 0}, {28, 10}}};
  const auto tris = tessellate(star, FillRule::kNonZero);
  Contours pieces;
  for (const Triangle2d& t : tris) pieces.push_back({t.a, t.b, t.c});
  fillPolygon(want, pieces, FillRule::kNonZero, Color8{100, 110, 120, 255});
  for (const Triangle2d& t : tris) {
    const Vec2d c[3] = {t.a, t.b, t.c};
    for (int i = 0; i < 3; ++i) {
      const Vec2d p = c[i], q = c[(i + 1) % 3];
      drawBresenham(want, {int(std::floor(p.x)), int(std::floor(p.y))},
                    {int(std::floor(q.x)), int(std::floor(q.y))}, Color8{1, 1, 1, 255});
    }
  }
  EXPECT_TRUE(got == want);
  // A bare array is a document too.
  auto bare = parseDrawing2d(R"([{"fill": [0, 0]}])", "a.json");
  ASSERT_TRUE(bare.hasValue()) << bare.error();
  EXPECT_EQ(bare->paths[0], "/0");
  EXPECT_FALSE(bare->size.has_value());
}

TEST(Draw2dJson, ErrorsNameTheFileAndTheJsonPath) {
  const std::pair<const char*, const char*> cases[] = {
      {"[", "shapes.json: invalid JSON: parse error at line 1"},
      {"[1e999]", "shapes.json: invalid JSON"},
      {"42", "shapes.json: /: expected an array of shapes or an object"},
      {R"({"shapes": 3})", "shapes.json: /shapes: expected an array of shapes, got 3"},
      {R"({"size": [10, 10]})", "shapes.json: /: expected a \"shapes\" array"},
      {R"({"shapes": [], "colour": 1})", "shapes.json: /colour: unknown field"},
      {R"({"size": [100000, 10], "shapes": []})",
       "shapes.json: /size/0: expected an integer in 1..16384, got 100000"},
      {R"({"size": [10], "shapes": []})", "shapes.json: /size: expected [width, height]"},
      {R"({"background": [1, 2], "shapes": []})", "shapes.json: /background: expected a colour"},
      {R"([{"line": [0, 0, 1, 1]}, 7])", "shapes.json: /1: expected a shape object, got 7"},
      {R"([{"rule": "evenodd"}])", "shapes.json: /0: expected exactly one of the keys"},
      {R"([{"line": [0, 0, 1, 1], "fill": [0, 0]}])", "/0: expected exactly one of the keys"},
      {R"([{"line": [0, 0, "x", 1]}])", "shapes.json: /0/line/2: expected an integer"},
      {R"([{"line": [0, 0, 1.5, 1]}])", "shapes.json: /0/line/2: expected an integer in"},
      {R"([{"line": [0, 0, 1e12, 1], "algorithm": "wu"}])",
       "shapes.json: /0/line/2: expected a finite number in"},
      {R"([{"line": [0, 0, 1]}])", "shapes.json: /0/line: expected [x0, y0, x1, y1]"},
      {R"([{"line": [0, 0, 1, 1], "algorithm": "xiaolin"}])",
       "shapes.json: /0/algorithm: expected one of \"bresenham\", \"dda\", \"equation\""},
      {R"([{"line": [0, 0, 1, 1], "colour": [1, 2, 3]}])",
       "shapes.json: /0/colour: unknown field (expected one of: line, algorithm, color)"},
      {R"([{"line": [0, 0, 1, 1], "color": [1, 2, 300]}])",
       "shapes.json: /0/color/2: expected an integer in 0..255, got 300"},
      {R"([{"line": [0, 0, 1, 1], "color": "red"}])", "shapes.json: /0/color: expected a colour"},
      {R"([{"polygon": [[0, 0], [1, 0]]}])",
       "shapes.json: /0/polygon: expected a contour of at least 3 points"},
      {R"([{"polygon": []}])", "shapes.json: /0/polygon: expected a contour"},
      {R"([{"polygon": [[[0, 0], [1, 0], [1, 1]], [[0, 0], [1, "a"], [2, 2]]]}])",
       "shapes.json: /0/polygon/1/1/1: expected a number, got \"a\""},
      {R"([{"polygon": [[0, 0], [1, 0], [1]]}])", "shapes.json: /0/polygon/2: expected a point"},
      {R"([{"polygon": [[0, 0], [1, 0], [1, 1]], "rule": "odd"}])",
       "shapes.json: /0/rule: expected one of \"evenodd\", \"nonzero\", got \"odd\""},
      {R"([{"fill": [1, 2], "connectivity": 6}])",
       "shapes.json: /0/connectivity: expected 4 or 8, got 6"},
      {R"([{"fill": [1]}])", "shapes.json: /0/fill: expected [x, y]"},
      {R"([{"fill": [1, 2.5]}])", "shapes.json: /0/fill/1: expected an integer"},
      {R"([{"fill": [1, 2], "boundary": [1]}])", "shapes.json: /0/boundary: expected a colour"},
      {R"([{"tessellate": [[0, 0], [1, 0], [1, 1]], "edges": 1}])",
       "shapes.json: /0/edges: expected true or false, got 1"},
      {R"([{"tessellate": [[0, 0], [1, 0], [1, 1]], "edge_color": [0, 0, -1]}])",
       "shapes.json: /0/edge_color/2: expected an integer in 0..255, got -1"},
      {R"([{"tessellate": [[0, 0], [1, 0], [1, 1]], "line": 1}])",
       "/0: expected exactly one of the keys"},
      {R"([{"line": [0, 0, 1, 1], "a/b~": 1}])", "shapes.json: /0/a~1b~0: unknown field"},
  };
  for (const auto& [text, want] : cases) {
    const std::string got = errorOf(text);
    EXPECT_NE(got.find(want), std::string::npos) << text << "\n  gave: " << got;
  }
  // A million levels of nesting is reported, not recursed into.
  const std::string deep = std::string(1000000, '[') + std::string(1000000, ']');
  EXPECT_NE(errorOf(deep).find("/0: expected a shape object, got an array of 1 elements"),
            std::string::npos);
}

TEST(Draw2dJson, LimitsKeepBadInputSmall) {
  Draw2dLimits small;
  small.max_vertices = 5;
  EXPECT_NE(errorOf(R"([{"polygon": [[0, 0], [1, 0], [1, 1]]},
                        {"polygon": [[0, 0], [1, 0], [1, 1]]}])",
                    small)
                .find("shapes.json: /1/polygon: more than 5 vertices"),
            std::string::npos);
  small.max_shapes = 1;
  EXPECT_NE(errorOf(R"([{"fill": [0, 0]}, {"fill": [0, 0]}])", small).find("more than 1 shapes"),
            std::string::npos);
  // The work budget is checked before a shape is drawn and names it.
  Draw2dLimits work;
  work.max_work = 5000;
  auto d = parseDrawing2d(R"([{"line": [0, 0, 10, 10]},
                              {"polygon": [[0, 0], [100, 0], [100, 100], [0, 100]]}])",
                          "w.json", work);
  ASSERT_TRUE(d.hasValue()) << d.error();
  Image im = blank(100, 100);
  const Status s = renderDrawing2d(im, *d, "w.json", work);
  ASSERT_FALSE(s.isOk());
  EXPECT_NE(s.message().find("w.json: /1: the drawing needs more than 5000 operations"),
            std::string::npos)
      << s.message();
  EXPECT_TRUE(pixelIs(im, 5, 5, kBlack));  // the line before it was drawn
  // A tessellation with too many crossings stops inside the sweep.
  std::string zigzag = R"([{"tessellate": [)";
  std::mt19937 rng(1);
  for (int i = 0; i < 300; ++i)
    zigzag += (i ? "," : "") + std::string("[") + std::to_string(rng() % 100) + "," +
              std::to_string(rng() % 100) + "]";
  zigzag += "]}]";
  auto z = parseDrawing2d(zigzag, "z.json", work);
  ASSERT_TRUE(z.hasValue()) << z.error();
  const Status zs = renderDrawing2d(im, *z, "z.json", work);
  ASSERT_FALSE(zs.isOk());
  EXPECT_NE(zs.message().find("z.json: /0: tessellation needs more than"), std::string::npos)
      << zs.message();
}

}  // namespace
}  // namespace tessera

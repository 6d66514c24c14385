// 2D scan conversion: lines (equation, DDA, Bresenham, area averaging, Wu), scanline polygon fill
// with the even-odd and non-zero rules, span flood fill — seed 004 slides 1–12. See draw2d.h.
//
// Each algorithm is one template over a plot callback and an optional clip image: the pixel
// lists run it unclipped into a vector, the drawing functions run it clipped into the image.
#include "tessera/raster/draw2d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <utility>

#include "tessera/core/assert.h"

namespace tessera {
namespace {

// A line in major/minor axis terms: the major axis is the one of larger |Δ| (x on ties).
struct Axes {
  bool x_major;
  int64_t a_major, a_minor, d_major, d_minor;
};

Axes axesOf(Vec2i a, Vec2i b, bool force_x) {
  const int64_t dx = int64_t(b.x) - a.x, dy = int64_t(b.y) - a.y;
  const bool x_major = force_x || std::abs(dx) >= std::abs(dy);
  return x_major ? Axes{true, a.x, a.y, dx, dy} : Axes{false, a.y, a.x, dy, dx};
}

Vec2i toXY(bool x_major, int64_t major, int64_t minor) {
  return x_major ? Vec2i{int32_t(major), int32_t(minor)} : Vec2i{int32_t(minor), int32_t(major)};
}

// Steps i ∈ [0, length] of a line whose major coordinate is start + sign·i, narrowed to those
// where it lies in [0, extent) when clip is set. False when none are left.
bool stepRange(int64_t start, int sign, int64_t length, int64_t extent, bool clip, int64_t& i0,
               int64_t& i1) {
  i0 = 0;
  i1 = length;
  if (!clip) return true;
  const int64_t lo = sign > 0 ? -start : start - (extent - 1);
  const int64_t hi = sign > 0 ? extent - 1 - start : start;
  i0 = std::max<int64_t>(i0, lo);
  i1 = std::min<int64_t>(i1, hi);
  return i0 <= i1;
}

int64_t majorExtent(const Image* clip, bool x_major) {
  return clip ? (x_major ? clip->width : clip->height) : 0;
}

// Round half up, the rounding every line algorithm here shares with Bresenham.
int64_t roundHalfUp(double v) {
  return int64_t(std::floor(v + 0.5));
}

// Slide 2: y = m·x + b, evaluated per step of the major axis (or of x, as the slide does).
template <typename Plot>
void lineEquation(Vec2i a, Vec2i b, LineEquationAxis axis, const Image* clip, Plot&& plot) {
  const Axes ax = axesOf(a, b, axis == LineEquationAxis::kAlwaysX);
  if (ax.d_major == 0) {  // a single point (or, stepping x, a vertical line: its first pixel)
    plot(a);
    return;
  }
  const int sign = ax.d_major > 0 ? 1 : -1;
  int64_t i0, i1;
  if (!stepRange(ax.a_major, sign, std::abs(ax.d_major), majorExtent(clip, ax.x_major), clip, i0,
                 i1))
    return;
  const double m = double(ax.d_minor) / double(ax.d_major);
  const double c = double(ax.a_minor) - m * double(ax.a_major);
  for (int64_t i = i0; i <= i1; ++i) {
    const int64_t u = ax.a_major + sign * i;
    plot(toXY(ax.x_major, u, roundHalfUp(m * double(u) + c)));
  }
}

// Slide 3: the minor coordinate accumulated by Δminor/Δmajor per step.
template <typename Plot>
void dda(Vec2i a, Vec2i b, const Image* clip, Plot&& plot) {
  const Axes ax = axesOf(a, b, false);
  const int64_t length = std::abs(ax.d_major);
  if (length == 0) {
    plot(a);
    return;
  }
  const int sign = ax.d_major > 0 ? 1 : -1;
  int64_t i0, i1;
  if (!stepRange(ax.a_major, sign, length, majorExtent(clip, ax.x_major), clip, i0, i1)) return;
  const double step = double(ax.d_minor) / double(length);
  double v = double(ax.a_minor) + double(i0) * step;  // i0 = 0 unless clipped
  for (int64_t i = i0; i <= i1; ++i, v += step)
    plot(toXY(ax.x_major, ax.a_major + sign * i, roundHalfUp(v)));
}

// Slides 4–6, every octant: after i steps and k minor steps, d = 2m(i + 1) − M(2k + 1) is the
// midpoint decision F(M_i) scaled by 2M (M = |Δmajor|, m = |Δminor|); take a minor step when
// d ≥ tie. With tie = 0 the midpoint rounds up, with tie = 1 down: tie = 1 when the minor
// coordinate decreases, so ties always round towards +∞. Closed form for the first step:
// k_i = floor((2m·i + M − tie) / 2M).
template <typename Plot>
void bresenham(Vec2i a, Vec2i b, const Image* clip, Plot&& plot) {
  const Axes ax = axesOf(a, b, false);
  const int64_t big = std::abs(ax.d_major), small = std::abs(ax.d_minor);
  if (big == 0) {
    plot(a);
    return;
  }
  const int sign_major = ax.d_major > 0 ? 1 : -1;
  const int sign_minor = ax.d_minor >= 0 ? 1 : -1;
  const int64_t tie = ax.d_minor < 0 ? 1 : 0;
  int64_t i0, i1;
  if (!stepRange(ax.a_major, sign_major, big, majorExtent(clip, ax.x_major), clip, i0, i1)) return;
  int64_t k = (2 * small * i0 + big - tie) / (2 * big);  // numerator ≥ 0
  int64_t d = 2 * small * (i0 + 1) - big * (2 * k + 1);
  const int64_t incr_minor = 2 * small - 2 * big;  // slide 6: incrNE
  const int64_t incr_major = 2 * small;            // incrE
  for (int64_t i = i0; i <= i1; ++i) {
    plot(toXY(ax.x_major, ax.a_major + sign_major * i, ax.a_minor + sign_minor * k));
    if (d >= tie) {
      ++k;
      d += incr_minor;
    } else {
      d += incr_major;
    }
  }
}

// A convex polygon of at most 12 vertices in (major, minor) coordinates.
struct SmallPolygon {
  std::array<Vec2d, 12> v;
  int n = 0;
};

// Sutherland–Hodgman against one axis-aligned half-plane: keep sign·(p[axis] − k) ≥ 0.
SmallPolygon clipHalfPlane(const SmallPolygon& in, int axis, double k, double sign) {
  SmallPolygon out;
  for (int i = 0; i < in.n; ++i) {
    const Vec2d p = in.v[size_t(i)];
    const Vec2d q = in.v[size_t(i + 1 == in.n ? 0 : i + 1)];
    const double sp = sign * (p[axis] - k), sq = sign * (q[axis] - k);
    if (sp >= 0) out.v[size_t(out.n++)] = p;
    if ((sp >= 0) != (sq >= 0)) {
      const double t = sp / (sp - sq);
      Vec2d r = p + (q - p) * t;
      r[axis] = k;
      out.v[size_t(out.n++)] = r;
    }
  }
  return out;
}

SmallPolygon clipSlab(const SmallPolygon& in, int axis, double lo, double hi) {
  return clipHalfPlane(clipHalfPlane(in, axis, lo, 1.0), axis, hi, -1.0);
}

double absArea(const SmallPolygon& p) {
  double twice = 0;
  for (int i = 0; i < p.n; ++i)
    twice += cross(p.v[size_t(i)], p.v[size_t(i + 1 == p.n ? 0 : i + 1)]);
  return 0.5 * std::abs(twice);
}

// (major, minor) coordinates of a point, with the major axis the one of larger |Δ|.
Vec2d toAxes(bool x_major, Vec2d p) {
  return x_major ? p : Vec2d{p.y, p.x};
}

// Slide 8: coverage = area of the pixel's square inside the width-1 rectangle around a–b.
// Column by column of the major axis (the rectangle meets at most four pixels of a column), the
// rectangle is clipped to the column, then to each row the clipped piece spans.
template <typename Plot>
void areaLine(Vec2d a, Vec2d b, const Image* clip, Plot&& plot) {
  const Vec2d d = b - a;
  const double length = tessera::length(d);
  if (!(length > 0)) return;
  const bool x_major = std::abs(d.x) >= std::abs(d.y);
  Vec2d p = toAxes(x_major, a), q = toAxes(x_major, b);
  if (q.x < p.x) std::swap(p, q);
  const Vec2d dir = (q - p) / length;
  const Vec2d half_normal{-0.5 * dir.y, 0.5 * dir.x};
  SmallPolygon rect;
  rect.n = 4;
  rect.v = {p - half_normal, q - half_normal, q + half_normal, p + half_normal};
  double umin = rect.v[0].x, umax = rect.v[0].x;
  for (int i = 1; i < 4; ++i) {
    umin = std::min(umin, rect.v[size_t(i)].x);
    umax = std::max(umax, rect.v[size_t(i)].x);
  }
  // Columns c whose [c − ½, c + ½] overlaps [umin, umax]; rows likewise.
  int64_t c0 = int64_t(std::floor(umin - 0.5)) + 1, c1 = int64_t(std::ceil(umax + 0.5)) - 1;
  if (clip) {
    c0 = std::max<int64_t>(c0, 0);
    c1 = std::min<int64_t>(c1, (x_major ? clip->width : clip->height) - 1);
  }
  const int64_t minor_extent = clip ? (x_major ? clip->height : clip->width) : 0;
  for (int64_t c = c0; c <= c1; ++c) {
    const SmallPolygon column = clipSlab(rect, 0, double(c) - 0.5, double(c) + 0.5);
    if (column.n < 3) continue;
    double vmin = column.v[0].y, vmax = column.v[0].y;
    for (int i = 1; i < column.n; ++i) {
      vmin = std::min(vmin, column.v[size_t(i)].y);
      vmax = std::max(vmax, column.v[size_t(i)].y);
    }
    int64_t r0 = int64_t(std::floor(vmin - 0.5)) + 1, r1 = int64_t(std::ceil(vmax + 0.5)) - 1;
    if (clip) {
      r0 = std::max<int64_t>(r0, 0);
      r1 = std::min<int64_t>(r1, minor_extent - 1);
    }
    for (int64_t r = r0; r <= r1; ++r) {
      const double area = absArea(clipSlab(column, 1, double(r) - 0.5, double(r) + 0.5));
      if (area > 0) plot(toXY(x_major, c, r), std::min(area, 1.0));
    }
  }
}

// Wu: per column c, the ideal height y(c) shared between rows floor(y) and floor(y) + 1,
// weighted by the part of [c − ½, c + ½) between the endpoints.
template <typename Plot>
void wuLine(Vec2d a, Vec2d b, const Image* clip, Plot&& plot) {
  const Vec2d d = b - a;
  const bool x_major = std::abs(d.x) >= std::abs(d.y);
  Vec2d p = toAxes(x_major, a), q = toAxes(x_major, b);
  if (q.x < p.x) std::swap(p, q);
  const double du = q.x - p.x;
  if (!(du > 0)) return;  // a point: no extent, nothing to draw
  const double gradient = (q.y - p.y) / du;
  int64_t c0 = int64_t(std::floor(p.x + 0.5)), c1 = int64_t(std::floor(q.x + 0.5));
  if (clip) {
    c0 = std::max<int64_t>(c0, 0);
    c1 = std::min<int64_t>(c1, (x_major ? clip->width : clip->height) - 1);
  }
  for (int64_t c = c0; c <= c1; ++c) {
    const double w = std::min(q.x, double(c) + 0.5) - std::max(p.x, double(c) - 0.5);
    if (!(w > 0)) continue;
    const double y = p.y + gradient * (double(c) - p.x);
    const double row = std::floor(y);
    const double frac = y - row;
    const int64_t r = int64_t(row);
    if ((1 - frac) * w > 0) plot(toXY(x_major, c, r), (1 - frac) * w);
    if (frac * w > 0) plot(toXY(x_major, c, r + 1), frac * w);
  }
}

bool inImage(const Image& image, Vec2i p) {
  return p.x >= 0 && p.y >= 0 && p.x < image.width && p.y < image.height;
}

void put(Image& image, int x, int y, Color8 c) {
  uint8_t* px = image.at(x, y);
  px[0] = c.r;
  px[1] = c.g;
  px[2] = c.b;
  px[3] = c.a;
}

// Colour over the pixel with alpha = coverage · c.a / 255.
void blend(Image& image, Vec2i p, Color8 c, double coverage) {
  const double alpha = std::clamp(coverage, 0.0, 1.0) * double(c.a) / 255.0;
  uint8_t* px = image.at(p.x, p.y);
  auto mix = [&](uint8_t dst, double src) {
    return uint8_t(std::lround(double(dst) + (src - double(dst)) * alpha));
  };
  px[0] = mix(px[0], c.r);
  px[1] = mix(px[1], c.g);
  px[2] = mix(px[2], c.b);
  px[3] = mix(px[3], 255.0);
}

void checkImage(const Image& image) {
  TESSERA_ASSERT(image.channels == 4, "draw2d draws into RGBA images");
  TESSERA_ASSERT(image.pixels.size() == size_t(image.width) * size_t(image.height) * 4,
                 "image pixel count does not match its size");
}

// First pixel p ∈ [0, limit] whose centre p + ½ is ≥ v (limit when none in [0, limit) is).
// Exact: centres are exactly representable, and the estimate from ceil is corrected.
int32_t firstCenterAtOrAfter(double v, int32_t limit) {
  if (!(v > 0.5)) return 0;  // NaN too: only reachable from non-finite input
  if (v > double(limit) - 0.5) return limit;
  int32_t p = int32_t(std::ceil(v - 0.5));
  while (p > 0 && double(p - 1) + 0.5 >= v) --p;
  while (double(p) + 0.5 < v) ++p;
  return p;
}

struct FillEdge {
  Vec2d lo, hi;
  int32_t row_end;  // last active row + 1
  int dir;
};

// Edge table + active edge table (see draw2d.h). Calls emit(y, x0, x1) per span.
template <typename Emit>
void scanlineFill(std::span<const Contour2d> contours, FillRule rule, int32_t width, int32_t height,
                  Emit&& emit) {
  if (width <= 0 || height <= 0) return;
  std::vector<FillEdge> edges;
  std::vector<int32_t> first_row;
  for (const Contour2d& c : contours) {
    const size_t n = c.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2d a = c[i];
      const Vec2d b = c[i + 1 == n ? 0 : i + 1];
      if (!(a.y != b.y)) continue;  // horizontal (or NaN): never crosses a scanline
      const bool up = b.y > a.y;
      FillEdge e{up ? a : b, up ? b : a, 0, up ? 1 : -1};
      // Active on row y when lo.y ≤ y + ½ < hi.y: the half-open rule of the point tests.
      const int32_t r0 = firstCenterAtOrAfter(e.lo.y, height);
      e.row_end = firstCenterAtOrAfter(e.hi.y, height);
      if (r0 >= e.row_end) continue;
      edges.push_back(e);
      first_row.push_back(r0);
    }
  }
  if (edges.empty()) return;
  // Edge table: edges bucketed by first row (a counting sort).
  std::vector<uint32_t> bucket_start(size_t(height) + 1, 0), table(edges.size());
  for (int32_t r : first_row) ++bucket_start[size_t(r) + 1];
  for (size_t r = 0; r < size_t(height); ++r) bucket_start[r + 1] += bucket_start[r];
  {
    std::vector<uint32_t> fill_at(bucket_start.begin(), bucket_start.end() - 1);
    for (uint32_t e = 0; e < edges.size(); ++e) table[fill_at[size_t(first_row[e])]++] = e;
  }
  std::vector<uint32_t> active;
  std::vector<std::pair<double, int>> crossings;
  for (int32_t y = 0; y < height; ++y) {
    std::erase_if(active, [&](uint32_t e) { return edges[e].row_end <= y; });
    for (uint32_t k = bucket_start[size_t(y)]; k < bucket_start[size_t(y) + 1]; ++k)
      active.push_back(table[k]);
    if (active.empty()) continue;
    const double yc = double(y) + 0.5;
    crossings.clear();
    for (uint32_t e : active)
      crossings.emplace_back(edgeCrossingX(edges[e].lo, edges[e].hi, yc), edges[e].dir);
    std::sort(crossings.begin(), crossings.end(),
              [](const auto& p, const auto& q) { return p.first < q.first; });
    // A centre x + ½ is inside when the crossings at or left of it put it inside: the count
    // right of it has the same parity, and the winding right of it is minus the winding left.
    int64_t w = 0;
    bool inside = false;
    int32_t start = 0;
    for (const auto& [x, dir] : crossings) {
      w += rule == FillRule::kEvenOdd ? 1 : dir;
      const bool now = rule == FillRule::kEvenOdd ? (w & 1) != 0 : w != 0;
      if (now == inside) continue;
      const int32_t px = firstCenterAtOrAfter(x, width);
      if (now) {
        start = px;
      } else if (px > start) {
        emit(y, start, px);
      }
      inside = now;
    }
    TESSERA_ASSERT(!inside, "scanline fill: unbalanced crossings on a row");
  }
}

uint32_t loadPixel(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

uint32_t packColor(Color8 c) {
  const uint8_t bytes[4] = {c.r, c.g, c.b, c.a};
  return loadPixel(bytes);
}

// Span fill: pixels where inside(value) holds, connected to the seed, are painted with color;
// painting must make inside false (both callers' predicates do).
template <typename Inside>
size_t spanFill(Image& image, Vec2i seed, Color8 color, Connectivity connectivity,
                Inside&& inside) {
  checkImage(image);
  if (!inImage(image, seed)) return 0;
  const int32_t w = image.width, h = image.height;
  auto in = [&](int32_t x, int32_t y) { return inside(loadPixel(image.at(x, y))); };
  const int32_t widen = connectivity == Connectivity::k8 ? 1 : 0;
  std::vector<Vec2i> stack;
  stack.push_back(seed);
  size_t painted = 0;
  while (!stack.empty()) {
    const Vec2i s = stack.back();
    stack.pop_back();
    if (!in(s.x, s.y)) continue;  // painted since it was pushed
    int32_t l = s.x, r = s.x;
    while (l > 0 && in(l - 1, s.y)) --l;
    while (r + 1 < w && in(r + 1, s.y)) ++r;
    for (int32_t x = l; x <= r; ++x) put(image, x, s.y, color);
    painted += size_t(r - l + 1);
    for (int32_t ny : {s.y - 1, s.y + 1}) {
      if (ny < 0 || ny >= h) continue;
      const int32_t x0 = std::max(0, l - widen), x1 = std::min(w - 1, r + widen);
      bool in_run = false;
      for (int32_t x = x0; x <= x1; ++x) {
        const bool here = in(x, ny);
        if (here && !in_run) stack.push_back({x, ny});
        in_run = here;
      }
    }
  }
  return painted;
}

}  // namespace

std::vector<Vec2i> lineEquationPixels(Vec2i a, Vec2i b, LineEquationAxis axis) {
  std::vector<Vec2i> out;
  lineEquation(a, b, axis, nullptr, [&](Vec2i p) { out.push_back(p); });
  return out;
}

std::vector<Vec2i> ddaPixels(Vec2i a, Vec2i b) {
  std::vector<Vec2i> out;
  dda(a, b, nullptr, [&](Vec2i p) { out.push_back(p); });
  return out;
}

std::vector<Vec2i> bresenhamPixels(Vec2i a, Vec2i b) {
  std::vector<Vec2i> out;
  bresenham(a, b, nullptr, [&](Vec2i p) { out.push_back(p); });
  return out;
}

std::vector<CoveragePixel> areaLinePixels(Vec2d a, Vec2d b) {
  std::vector<CoveragePixel> out;
  areaLine(a, b, nullptr, [&](Vec2i p, double c) { out.push_back({p.x, p.y, c}); });
  return out;
}

std::vector<CoveragePixel> wuLinePixels(Vec2d a, Vec2d b) {
  std::vector<CoveragePixel> out;
  wuLine(a, b, nullptr, [&](Vec2i p, double c) { out.push_back({p.x, p.y, c}); });
  return out;
}

std::vector<PixelSpan> polygonSpans(std::span<const Contour2d> contours, FillRule rule, int width,
                                    int height) {
  std::vector<PixelSpan> out;
  scanlineFill(contours, rule, width, height, [&](int32_t y, int32_t x0, int32_t x1) {
    out.push_back({y, x0, x1});
  });
  return out;
}

void drawLineEquation(Image& image, Vec2i a, Vec2i b, Color8 color, LineEquationAxis axis) {
  checkImage(image);
  lineEquation(a, b, axis, &image, [&](Vec2i p) {
    if (inImage(image, p)) put(image, p.x, p.y, color);
  });
}

void drawDda(Image& image, Vec2i a, Vec2i b, Color8 color) {
  checkImage(image);
  dda(a, b, &image, [&](Vec2i p) {
    if (inImage(image, p)) put(image, p.x, p.y, color);
  });
}

void drawBresenham(Image& image, Vec2i a, Vec2i b, Color8 color) {
  checkImage(image);
  bresenham(a, b, &image, [&](Vec2i p) {
    if (inImage(image, p)) put(image, p.x, p.y, color);
  });
}

void drawAreaLine(Image& image, Vec2d a, Vec2d b, Color8 color) {
  checkImage(image);
  areaLine(a, b, &image, [&](Vec2i p, double c) {
    if (inImage(image, p)) blend(image, p, color, c);
  });
}

void drawWuLine(Image& image, Vec2d a, Vec2d b, Color8 color) {
  checkImage(image);
  wuLine(a, b, &image, [&](Vec2i p, double c) {
    if (inImage(image, p)) blend(image, p, color, c);
  });
}

void drawLine(Image& image, Vec2d a, Vec2d b, LineAlgorithm algorithm, Color8 color) {
  const double limit = kMaxLineCoordinate;
  TESSERA_ASSERT(isFinite(a) && isFinite(b), "drawLine: endpoints must be finite");
  auto pixel = [&](Vec2d p) {
    return Vec2i{int32_t(std::clamp(std::round(p.x), -limit, limit)),
                 int32_t(std::clamp(std::round(p.y), -limit, limit))};
  };
  switch (algorithm) {
    case LineAlgorithm::kEquation:
      drawLineEquation(image, pixel(a), pixel(b), color);
      break;
    case LineAlgorithm::kDda:
      drawDda(image, pixel(a), pixel(b), color);
      break;
    case LineAlgorithm::kBresenham:
      drawBresenham(image, pixel(a), pixel(b), color);
      break;
    case LineAlgorithm::kArea:
      drawAreaLine(image, a, b, color);
      break;
    case LineAlgorithm::kWu:
      drawWuLine(image, a, b, color);
      break;
  }
}

void fillPolygon(Image& image, std::span<const Contour2d> contours, FillRule rule, Color8 color) {
  checkImage(image);
  scanlineFill(contours, rule, image.width, image.height, [&](int32_t y, int32_t x0, int32_t x1) {
    for (int32_t x = x0; x < x1; ++x) put(image, x, y, color);
  });
}

size_t floodFill(Image& image, Vec2i seed, Color8 color, Connectivity connectivity) {
  checkImage(image);
  if (!inImage(image, seed)) return 0;
  const uint32_t target = loadPixel(image.at(seed.x, seed.y));
  if (target == packColor(color)) return 0;
  return spanFill(image, seed, color, connectivity, [&](uint32_t v) { return v == target; });
}

size_t boundaryFill(Image& image, Vec2i seed, Color8 color, Color8 boundary,
                    Connectivity connectivity) {
  const uint32_t fill = packColor(color), stop = packColor(boundary);
  return spanFill(image, seed, color, connectivity,
                  [&](uint32_t v) { return v != stop && v != fill; });
}

}  // namespace tessera

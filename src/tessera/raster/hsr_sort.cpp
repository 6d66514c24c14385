// Painter's (Newell–Newell–Sancha), BSP and list-priority hidden-surface methods — seed 004
// slides 22 (painter's), 30–31 (list priority, face priority), 32–35 (BSP construction and
// display), 42–47 (the analysis table), and seed 000 "Optimization structures" (BSP in
// Painter's Algorithm). See hsr_sort.h for the methods and their limits.
#include "tessera/raster/hsr_sort.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <span>

namespace tessera {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

template <typename T>
uint64_t bytesOf(const std::vector<T>& v) {
  return uint64_t(v.capacity()) * sizeof(T);
}

// FNV-1a over raw bytes: the fingerprint a cache is keyed by.
struct Fingerprint {
  uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const uint8_t*>(data);
    for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
  }
  template <typename T>
  void add(const T& v) {
    add(&v, sizeof(T));
  }
};

// ---- Drawing whole triangles and pieces of them --------------------------------------------

// A plane that cut a triangle, as the triangle's pixels see it: at the pixel centre the value
// Σ_k c_k e_k, with e_k the unbiased edge function opposite corner k (hsrDepthAt's, ∝ the screen
// barycentric λ_k) and c_k = (1/w_k) d_k sign(area), has the sign of the plane at the
// triangle's point there (hsr_sort.h). The piece keeps the pixels where (value > 0) == front.
struct PieceCut {
  double c[3];
  bool front;
};

PieceCut makeCut(const HsrTriangle& t, const double d[3], bool front) {
  const int64_t area = (int64_t(t.fx[1]) - t.fx[0]) * (int64_t(t.fy[2]) - t.fy[0]) -
                       (int64_t(t.fy[1]) - t.fy[0]) * (int64_t(t.fx[2]) - t.fx[0]);
  const double s = area < 0 ? -1.0 : 1.0;
  PieceCut c;
  for (int k = 0; k < 3; ++k) c.c[k] = double(t.iw[k]) * d[k] * s;
  c.front = front;
  return c;
}

struct PixelBox {
  int x0, y0, x1, y1;  // inclusive
};

// The pixels whose centres may lie in the convex hull of `pts` (screen positions), with a
// pixel of margin for the snapping of the triangle's corners.
PixelBox boxOf(std::span<const Vec2d> pts) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Vec2d& p : pts) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  const auto lo = [](double v) { return int(std::clamp(std::floor(v - 0.5) - 1, -1.0, 1e6)); };
  const auto hi = [](double v) { return int(std::clamp(std::ceil(v - 0.5) + 1, -1.0, 1e6)); };
  return {lo(x0), lo(y0), hi(x1), hi(y1)};
}

// The frame-buffer writes every method shares: blend, and record the last opaque triangle.
struct Canvas {
  const HsrScene& scene;
  HsrResult& r;

  void write(uint32_t tri, int x, int y) {
    const HsrTriangle& t = scene.triangles[tri];
    hsrBlendPixel(r.image, x, y, t.color);
    if (t.color.w >= 1) r.visible[size_t(y) * scene.width + x] = tri;
    ++r.stats.pixels_written;
  }

  void drawTriangle(uint32_t tri) {
    hsrForEachPixel(scene.triangles[tri], scene.width, scene.height,
                    [&](int x, int y) { write(tri, x, y); });
  }

  // The pixels of triangle `tri` inside `box` on the kept side of every cut. The loop is
  // hsrForEachPixel's (same set-up, same edge tests), restricted to the box.
  void drawPiece(uint32_t tri, std::span<const PieceCut> cuts, const PixelBox& box) {
    if (cuts.empty()) return drawTriangle(tri);
    const HsrTriangle& t = scene.triangles[tri];
    detail::HsrEdgeSetup s;
    if (!detail::hsrEdgeSetup(t, scene.width, scene.height, s)) return;
    const int x0 = std::max(s.x0, box.x0), x1 = std::min(s.x1, box.x1);
    const int y0 = std::max(s.y0, box.y0), y1 = std::min(s.y1, box.y1);
    constexpr int64_t kOne = int64_t(1) << kSubpixelBits, kHalf = kOne / 2;
    for (int y = y0; y <= y1; ++y) {
      const int64_t ry = int64_t(y - s.y0) * kOne;
      int64_t e[3];
      for (int k = 0; k < 3; ++k) e[k] = s.e0[k] + s.dx[k] * ry;
      const int64_t cy = int64_t(y) * kOne + kHalf;
      for (int x = x0; x <= x1; ++x) {
        const int64_t rx = int64_t(x - s.x0) * kOne;
        if (e[0] - s.dy[0] * rx < 0 || e[1] - s.dy[1] * rx < 0 || e[2] - s.dy[2] * rx < 0) continue;
        const int64_t cx = int64_t(x) * kOne + kHalf;
        double u[3];
        for (int k = 0; k < 3; ++k) {
          const int a = (k + 1) % 3, b = (k + 2) % 3;
          u[k] = double((int64_t(t.fx[b]) - t.fx[a]) * (cy - t.fy[a]) -
                        (int64_t(t.fy[b]) - t.fy[a]) * (cx - t.fx[a]));
        }
        bool in = true;
        for (const PieceCut& c : cuts) {
          const double v = c.c[0] * u[0] + c.c[1] * u[1] + c.c[2] * u[2];
          if ((v > 0) != c.front) {
            in = false;
            break;
          }
        }
        if (in) write(tri, x, y);
      }
    }
  }
};

// Screen position of the point with world (or camera-space) barycentrics b in triangle t:
// λ_k ∝ b_k w_k (hsr_sort.h).
Vec2d screenOf(const HsrTriangle& t, const double b[3]) {
  double l[3], sum = 0;
  for (int k = 0; k < 3; ++k) sum += l[k] = b[k] / double(t.iw[k]);
  Vec2d s{0, 0};
  for (int k = 0; k < 3; ++k)
    s += Vec2d{double(t.screen[k].x), double(t.screen[k].y)} * (l[k] / sum);
  return s;
}

// Barycentrics of p (in the plane of a, b, c) with respect to a, b, c.
void barycentric(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& p, double out[3]) {
  const Vec3d n = cross(b - a, c - a);
  const double nn = dot(n, n);
  if (nn == 0) {
    out[0] = 1, out[1] = out[2] = 0;
    return;
  }
  out[0] = dot(cross(b - p, c - p), n) / nn;
  out[1] = dot(cross(c - p, a - p), n) / nn;
  out[2] = 1 - out[0] - out[1];
}

Vec3d toD(const Vec3f& v) {
  return vecCast<double>(v);
}

double sceneScale(const HsrScene& scene, bool view) {
  double s = 0;
  for (const HsrTriangle& t : scene.triangles)
    for (int k = 0; k < 3; ++k) {
      const Vec3f& p = view ? t.view[k] : t.world[k];
      s = std::max({s, std::fabs(double(p.x)), std::fabs(double(p.y)), std::fabs(double(p.z))});
    }
  return std::max(s, 1e-30);
}

// Separating-axis test of two convex screen polygons (either winding): true if they overlap by
// more than `margin` along every edge normal of both (touching is not overlapping).
bool convexOverlap(std::span<const Vec2d> a, std::span<const Vec2d> b, double margin) {
  for (int side = 0; side < 2; ++side) {
    const std::span<const Vec2d> q = side == 0 ? a : b;
    for (size_t k = 0; k < q.size(); ++k) {
      const Vec2d e = q[(k + 1) % q.size()] - q[k];
      const double len = length(e);
      if (len == 0) continue;
      const Vec2d axis{-e.y / len, e.x / len};
      double a0 = INFINITY, a1 = -INFINITY, b0 = INFINITY, b1 = -INFINITY;
      for (const Vec2d& p : a) a0 = std::min(a0, dot(axis, p)), a1 = std::max(a1, dot(axis, p));
      for (const Vec2d& p : b) b0 = std::min(b0, dot(axis, p)), b1 = std::max(b1, dot(axis, p));
      if (a1 - b0 <= margin || b1 - a0 <= margin) return false;
    }
  }
  return true;
}

// ---- Painter's algorithm (Newell–Newell–Sancha) ---------------------------------------------

struct PVert {
  Vec3d view;
  Vec2d screen;
  double w;  // clip w (1/iw): the weight of screen interpolation
};

struct PPoly {
  uint32_t tri, cut;      // source triangle; last cut of its history (kBspNone: whole)
  uint32_t first, count;  // Painter::verts_
  double zmin, zmax;
  Vec2d lo, hi;  // screen bounding box
};

struct PCut {
  uint32_t parent;  // earlier cut, or kBspNone
  uint32_t plane;   // the scene triangle whose plane cut
  bool front;
};

struct TriPlane {
  Vec3d n;  // camera space, unit
  double d;
  int eye;  // side of the eye: +1, −1, or 0 (the eye in the plane: the polygon is edge-on)
};

class Painter {
 public:
  Painter(const HsrScene& scene, Canvas& canvas) : scene_(scene), canvas_(canvas) {
    eps_ = 1e-9 * sceneScale(scene, true);
    const size_t n = scene.triangles.size();
    planes_.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const HsrTriangle& t = scene.triangles[i];
      const Vec3d a = toD(t.view[0]), b = toD(t.view[1]), c = toD(t.view[2]);
      TriPlane& p = planes_[i];
      p.n = normalize(cross(b - a, c - a));
      p.d = dot(p.n, a);
      // Perspective: the eye is the origin, f(0) = −d. Orthographic: the eye is at z = −∞.
      const double fe = scene.perspective ? -p.d : -p.n.z;
      const double tol = scene.perspective ? eps_ : 1e-12;
      p.eye = fe > tol ? 1 : fe < -tol ? -1 : 0;
      PPoly poly{uint32_t(i), kBspNone, uint32_t(verts_.size()), 3, 0, 0, {}, {}};
      for (int k = 0; k < 3; ++k)
        verts_.push_back({toD(t.view[k]),
                          {double(t.screen[k].x), double(t.screen[k].y)},
                          scene.perspective ? 1.0 / double(t.iw[k]) : 1.0});
      bound(poly);
      polys_.push_back(poly);
    }
  }

  void run() {
    const size_t n = polys_.size();
    const uint64_t max_splits = 8 * uint64_t(n) + 64;
    std::vector<uint32_t>& rem = rem_;  // pending, ascending farthest depth: farthest at back
    rem.resize(n);
    std::iota(rem.begin(), rem.end(), 0u);
    std::sort(rem.begin(), rem.end(), [&](uint32_t a, uint32_t b) { return less(a, b); });
    std::vector<uint32_t> stack;  // polygons moved in front of the one they had to precede
    mark_.assign(n, 0);
    uint32_t gen = 1;
    while (!stack.empty() || !rem.empty()) {
      const bool from_stack = !stack.empty();
      const uint32_t p = from_stack ? stack.back() : rem.back();
      uint32_t q = kBspNone;
      for (size_t k = 0; k + 1 < stack.size() && q == kBspNone; ++k)
        if (polys_[stack[k]].zmax > polys_[p].zmin && mayHide(p, stack[k])) q = stack[k];
      if (q == kBspNone) {
        for (size_t k = rem.size() - (from_stack ? 0 : 1); k-- > 0;) {
          const uint32_t c = rem[k];
          if (!(polys_[c].zmax > polys_[p].zmin)) break;  // wholly nearer, and so are the rest
          if (mayHide(p, c)) {
            q = c;
            break;
          }
        }
      }
      if (q == kBspNone) {  // nothing P could hide: paint it
        draw(p, from_stack ? stack : rem);
        ++gen;
        continue;
      }
      const bool q_first = behind(q, p) || inFront(p, q);
      if (q_first && mark_[q] != gen) {  // Q goes first: move it in front of P
        mark_[q] = gen;
        if (!erase(stack, q)) erase(rem, q);
        stack.push_back(q);
        continue;
      }
      // A cycle (Q must move a second time) or interpenetration: split.
      bool done = false;
      if (splits_ < max_splits) {
        if (!q_first) {
          done = trySplit(q, p, stack) || trySplit(p, q, stack);
        } else {
          std::vector<uint32_t> chain(stack);
          if (!rem.empty()) chain.push_back(rem.back());
          done = trySplit(q, p, stack) || trySplit(p, q, stack);
          for (size_t a = 0; a < chain.size() && !done; ++a)
            for (size_t b = 0; b < chain.size() && !done; ++b)
              if (a != b) done = trySplit(chain[a], chain[b], stack);
        }
      }
      if (!done) {  // no split possible: paint P as it is
        draw(p, from_stack ? stack : rem);
        ++gen;
        continue;
      }
      // The moves were relative to polygons that no longer exist: start the chain afresh.
      for (uint32_t s : stack) insertSorted(s);
      stack.clear();
      ++gen;
    }
  }

  uint64_t splits() const { return splits_; }
  uint64_t memoryBytes() const {
    return bytesOf(verts_) + bytesOf(polys_) + bytesOf(cuts_) + bytesOf(planes_) + bytesOf(rem_) +
           bytesOf(mark_);
  }

 private:
  std::span<const PVert> verts(const PPoly& p) const { return {verts_.data() + p.first, p.count}; }

  double f(const TriPlane& pl, const Vec3d& v) const { return dot(pl.n, v) - pl.d; }

  bool less(uint32_t a, uint32_t b) const {
    const double za = polys_[a].zmax, zb = polys_[b].zmax;
    return za != zb ? za < zb : a > b;  // ties: the lower index is farther (drawn first)
  }

  void bound(PPoly& p) const {
    p.zmin = INFINITY, p.zmax = -INFINITY;
    p.lo = {INFINITY, INFINITY}, p.hi = {-INFINITY, -INFINITY};
    for (const PVert& v : verts(p)) {
      p.zmin = std::min(p.zmin, v.view.z), p.zmax = std::max(p.zmax, v.view.z);
      p.lo = min(p.lo, v.screen), p.hi = max(p.hi, v.screen);
    }
  }

  // X wholly on the far side of Y's plane, as the eye sees it (or on the plane).
  bool behind(uint32_t x, uint32_t y) const {
    const TriPlane& pl = planes_[polys_[y].tri];
    if (pl.eye == 0) return true;
    for (const PVert& v : verts(polys_[x]))
      if (pl.eye * f(pl, v.view) > eps_) return false;
    return true;
  }
  // X wholly on the eye's side of Y's plane (or on the plane).
  bool inFront(uint32_t x, uint32_t y) const {
    const TriPlane& pl = planes_[polys_[y].tri];
    if (pl.eye == 0) return true;
    for (const PVert& v : verts(polys_[x]))
      if (pl.eye * f(pl, v.view) < -eps_) return false;
    return true;
  }

  // P, drawn before Q, could be painted over a part of Q it should hide: none of the
  // Newell–Newell–Sancha tests shows otherwise.
  bool mayHide(uint32_t p, uint32_t q) const {
    const PPoly& a = polys_[p];
    const PPoly& b = polys_[q];
    constexpr double kPix = 1e-9;
    if (a.hi.x <= b.lo.x + kPix || b.hi.x <= a.lo.x + kPix || a.hi.y <= b.lo.y + kPix ||
        b.hi.y <= a.lo.y + kPix)
      return false;
    if (behind(p, q) || inFront(q, p)) return false;
    Vec2d sa[16], sb[16];
    const auto screen = [&](const PPoly& x, Vec2d* out) {
      const size_t m = std::min<size_t>(x.count, 16);
      for (size_t k = 0; k < m; ++k) out[k] = verts_[x.first + k].screen;
      return std::span<const Vec2d>(out, m);
    };
    return convexOverlap(screen(a, sa), screen(b, sb), kPix);
  }

  static bool erase(std::vector<uint32_t>& v, uint32_t x) {
    const auto it = std::find(v.begin(), v.end(), x);
    if (it == v.end()) return false;
    v.erase(it);
    return true;
  }

  void insertSorted(uint32_t x) {
    rem_.insert(std::upper_bound(rem_.begin(), rem_.end(), x,
                                 [&](uint32_t a, uint32_t b) { return less(a, b); }),
                x);
  }

  void draw(uint32_t p, std::vector<uint32_t>& from) {
    from.pop_back();
    const PPoly& poly = polys_[p];
    if (poly.cut == kBspNone) return canvas_.drawTriangle(poly.tri);
    const HsrTriangle& t = scene_.triangles[poly.tri];
    cut_scratch_.clear();
    for (uint32_t c = poly.cut; c != kBspNone; c = cuts_[c].parent) {
      const TriPlane& pl = planes_[cuts_[c].plane];
      double d[3];
      for (int k = 0; k < 3; ++k) d[k] = f(pl, toD(t.view[k]));
      cut_scratch_.push_back(makeCut(t, d, cuts_[c].front));
    }
    Vec2d pts[16];
    const size_t m = std::min<size_t>(poly.count, 16);
    for (size_t k = 0; k < m; ++k) pts[k] = verts_[poly.first + k].screen;
    canvas_.drawPiece(poly.tri, cut_scratch_, boxOf({pts, m}));
  }

  // Splits polygon x by the plane of polygon y's triangle, replacing x (in the stack or the
  // pending list) by its two pieces. False if the plane does not cut x properly.
  bool trySplit(uint32_t x, uint32_t y, std::vector<uint32_t>& stack) {
    const uint32_t plane = polys_[y].tri;
    if (polys_[x].tri == plane || polys_[x].count >= 16) return false;
    const TriPlane& pl = planes_[plane];
    const PPoly src = polys_[x];
    double fv[16];
    bool pos = false, neg = false;
    for (uint32_t k = 0; k < src.count; ++k) {
      fv[k] = f(pl, verts_[src.first + k].view);
      pos = pos || fv[k] > eps_;
      neg = neg || fv[k] < -eps_;
    }
    if (!pos || !neg) return false;
    std::vector<PVert> front, back;
    for (uint32_t k = 0; k < src.count; ++k) {
      const uint32_t k1 = (k + 1) % src.count;
      const PVert& a = verts_[src.first + k];
      const PVert& b = verts_[src.first + k1];
      const int sa = fv[k] > eps_ ? 1 : fv[k] < -eps_ ? -1 : 0;
      const int sb = fv[k1] > eps_ ? 1 : fv[k1] < -eps_ ? -1 : 0;
      if (sa >= 0) front.push_back(a);
      if (sa <= 0) back.push_back(a);
      if (sa * sb < 0) {
        const double t = fv[k] / (fv[k] - fv[k1]);
        PVert v;
        v.view = a.view + (b.view - a.view) * t;
        v.w = a.w + (b.w - a.w) * t;
        v.screen = (a.screen * (a.w * (1 - t)) + b.screen * (b.w * t)) / v.w;
        front.push_back(v);
        back.push_back(v);
      }
    }
    const auto area = [](const std::vector<PVert>& v) {
      Vec3d s{0, 0, 0};
      for (size_t k = 1; k + 1 < v.size(); ++k)
        s += cross(v[k].view - v[0].view, v[k + 1].view - v[0].view);
      return length(s);
    };
    const double af = area(front), ab = area(back);
    if (std::min(af, ab) <= 1e-9 * (af + ab)) return false;
    if (!erase(stack, x)) erase(rem_, x);
    for (int s = 0; s < 2; ++s) {
      const std::vector<PVert>& v = s == 0 ? front : back;
      cuts_.push_back({src.cut, plane, s == 0});
      PPoly piece{src.tri,
                  uint32_t(cuts_.size() - 1),
                  uint32_t(verts_.size()),
                  uint32_t(v.size()),
                  0,
                  0,
                  {},
                  {}};
      verts_.insert(verts_.end(), v.begin(), v.end());
      bound(piece);
      polys_.push_back(piece);
      mark_.push_back(0);
      insertSorted(uint32_t(polys_.size() - 1));
    }
    ++splits_;
    return true;
  }

  const HsrScene& scene_;
  Canvas& canvas_;
  double eps_ = 0;
  std::vector<PVert> verts_;
  std::vector<PPoly> polys_;
  std::vector<PCut> cuts_;
  std::vector<TriPlane> planes_;
  std::vector<uint32_t> rem_, mark_;
  std::vector<PieceCut> cut_scratch_;
  uint64_t splits_ = 0;
};

// ---- BSP ------------------------------------------------------------------------------------

uint64_t bspKey(const HsrScene& scene) {
  Fingerprint fp;
  fp.add(scene.triangles.size());
  for (const HsrTriangle& t : scene.triangles) fp.add(t.world);
  return fp.h;
}

void buildBspCache(const HsrScene& scene, HsrBspCache& cache) {
  const size_t n = scene.triangles.size();
  std::vector<Vec3f> v(3 * n);
  std::vector<uint32_t> offsets(n + 1);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = scene.triangles[i].world[k];
    offsets[i + 1] = uint32_t(3 * (i + 1));
  }
  Expected<BspTree> tree = buildBsp(std::span<const Vec3f>(v), offsets);
  // Float coordinates are always in the predicates' range; buildHsrScene keeps finite ones.
  TESSERA_ASSERT(tree.hasValue(), "BSP of an HsrScene failed");
  cache.tree = std::move(tree).value();
}

// ---- List priority ---------------------------------------------------------------------------

// Tarjan's strongly connected components, iterative. Components are numbered in the order they
// complete, which is a reverse topological order of the condensation: every component an edge
// leads to has a smaller number. Returns the count.
uint32_t stronglyConnected(uint32_t n, const std::vector<uint32_t>& off,
                           const std::vector<uint32_t>& tgt, std::vector<uint32_t>& comp) {
  constexpr uint32_t kUnseen = UINT32_MAX;
  std::vector<uint32_t> index(n, kUnseen), low(n, 0), stack;
  std::vector<uint8_t> on(n, 0);
  std::vector<std::pair<uint32_t, uint32_t>> call;  // (vertex, next edge)
  comp.assign(n, 0);
  uint32_t counter = 0, count = 0;
  for (uint32_t root = 0; root < n; ++root) {
    if (index[root] != kUnseen) continue;
    index[root] = low[root] = counter++;
    stack.push_back(root), on[root] = 1;
    call.push_back({root, off[root]});
    while (!call.empty()) {
      auto& [v, pos] = call.back();
      if (pos < off[v + 1]) {
        const uint32_t w = tgt[pos++];
        if (index[w] == kUnseen) {
          index[w] = low[w] = counter++;
          stack.push_back(w), on[w] = 1;
          call.push_back({w, off[w]});
        } else if (on[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const uint32_t done = v;
      call.pop_back();
      if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[done]);
      if (low[done] == index[done]) {
        uint32_t x;
        do {
          x = stack.back();
          stack.pop_back();
          on[x] = 0;
          comp[x] = count;
        } while (x != done);
        ++count;
      }
    }
  }
  return count;
}

struct ListPriorityInputs {
  int sigma = 1;
  std::vector<uint32_t> cluster_of;   // per triangle
  std::vector<uint32_t> objects;      // per cluster
  std::vector<uint8_t> double_sided;  // per cluster
};

ListPriorityInputs listPriorityInputs(const HsrScene& scene) {
  ListPriorityInputs in;
  // The winding convention: which side of (w1 − w0) × (w2 − w0) a front-facing triangle is seen
  // from. A property of the camera (and of mirroring transforms, already in the world corners),
  // taken by majority so that edge-on triangles do not decide it.
  int64_t votes = 0;
  for (const HsrTriangle& t : scene.triangles) {
    const Vec3d a = toD(t.world[0]);
    const Vec3d n = cross(toD(t.world[1]) - a, toD(t.world[2]) - a);
    const double s = scene.perspective ? dot(n, toD(scene.eye) - a) : -dot(n, toD(scene.view_dir));
    if (s == 0) continue;
    votes += ((s > 0) == t.front_facing) ? 1 : -1;
  }
  in.sigma = votes >= 0 ? 1 : -1;
  in.cluster_of.resize(scene.triangles.size());
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    const HsrTriangle& t = scene.triangles[i];
    const auto it = std::find(in.objects.begin(), in.objects.end(), t.object);
    const uint32_t c = uint32_t(it - in.objects.begin());
    if (it == in.objects.end()) in.objects.push_back(t.object), in.double_sided.push_back(0);
    in.cluster_of[i] = c;
    if (!t.front_facing) in.double_sided[c] = 1;
  }
  return in;
}

uint64_t listPriorityKey(const HsrScene& scene, const ListPriorityInputs& in) {
  Fingerprint fp;
  fp.add(scene.triangles.size());
  fp.add(in.sigma);
  for (const HsrTriangle& t : scene.triangles) fp.add(t.world), fp.add(t.object);
  for (uint8_t d : in.double_sided) fp.add(d);
  return fp.h;
}

// Some vertex of face b strictly behind face a's plane and some vertex of a strictly in front
// of b's: the condition for a to be able to obscure b (hsr_sort.h).
bool canObscure(const HsrListPriorityCache& c, const HsrScene& scene, uint32_t a, uint32_t b,
                double eps) {
  const Planed& pa = c.face_plane[a];
  const Planed& pb = c.face_plane[b];
  const HsrTriangle& ta = scene.triangles[c.face_triangle[a]];
  const HsrTriangle& tb = scene.triangles[c.face_triangle[b]];
  bool b_behind = false, a_front = false;
  for (int k = 0; k < 3 && !b_behind; ++k) b_behind = pa.signedDistance(toD(tb.world[k])) < -eps;
  if (!b_behind) return false;
  for (int k = 0; k < 3 && !a_front; ++k) a_front = pb.signedDistance(toD(ta.world[k])) > eps;
  return a_front;
}

void buildListPriority(const HsrScene& scene, const ListPriorityInputs& in,
                       HsrListPriorityCache& c) {
  const double eps = 1e-6 * sceneScale(scene, false);
  const uint32_t clusters = uint32_t(in.objects.size());
  c.winding_sign = in.sigma;
  c.face_triangle.clear(), c.face_side.clear(), c.face_plane.clear();
  std::vector<std::vector<uint32_t>> members(clusters);
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    const HsrTriangle& t = scene.triangles[i];
    const Vec3d a = toD(t.world[0]);
    const Vec3d n = normalize(cross(toD(t.world[1]) - a, toD(t.world[2]) - a)) * double(in.sigma);
    const uint32_t cl = in.cluster_of[i];
    for (int side = 1; side >= -1; side -= 2) {
      if (side < 0 && !in.double_sided[cl]) break;
      members[cl].push_back(uint32_t(c.face_triangle.size()));
      c.face_triangle.push_back(uint32_t(i));
      c.face_side.push_back(int8_t(side));
      c.face_plane.push_back(Planed::fromPointNormal(a, n * double(side)));
      if (!(lengthSquared(n) > 0)) c.face_plane.back() = Planed{{0, 0, 0}, 0};
    }
  }
  const uint32_t faces = uint32_t(c.face_triangle.size());
  c.face_priority.assign(faces, 1);
  c.face_component.assign(faces, kNoTriangle);
  c.cyclic_offsets.assign(faces + 1, 0);
  c.cyclic_targets.clear();
  c.cluster_object = in.objects;
  c.cluster_offsets.assign(1, 0);
  c.cluster_faces.clear();
  c.cluster_levels.assign(clusters, 1);
  std::vector<std::vector<uint32_t>> cyclic_edges(faces);
  uint32_t component_base = 0;
  for (uint32_t cl = 0; cl < clusters; ++cl) {
    const std::vector<uint32_t>& m = members[cl];
    const uint32_t k = uint32_t(m.size());
    // The "can obscure" graph of the cluster, local indices, O(k²) plane tests.
    std::vector<uint32_t> off(k + 1, 0), tgt;
    for (uint32_t a = 0; a < k; ++a) {
      for (uint32_t b = 0; b < k; ++b)
        if (a != b && canObscure(c, scene, m[a], m[b], eps)) tgt.push_back(b);
      off[a + 1] = uint32_t(tgt.size());
    }
    std::vector<uint32_t> comp;
    const uint32_t ncomp = stronglyConnected(k, off, tgt, comp);
    std::vector<uint32_t> size(ncomp, 0), height(ncomp, 0);
    for (uint32_t a = 0; a < k; ++a) ++size[comp[a]];
    // Components in completion order: an edge always leads to a smaller number.
    std::vector<std::vector<uint32_t>> by_comp(ncomp);
    for (uint32_t a = 0; a < k; ++a) by_comp[comp[a]].push_back(a);
    uint32_t levels = 1;
    for (uint32_t cc = 0; cc < ncomp; ++cc) {
      for (uint32_t a : by_comp[cc])
        for (uint32_t e = off[a]; e < off[a + 1]; ++e)
          if (comp[tgt[e]] != cc) height[cc] = std::max(height[cc], height[comp[tgt[e]]] + 1);
      levels = std::max(levels, height[cc] + 1);
    }
    c.cluster_levels[cl] = levels;
    for (uint32_t a = 0; a < k; ++a) {
      const uint32_t f = m[a];
      c.face_priority[f] = levels - height[comp[a]];
      if (size[comp[a]] > 1) {
        c.face_component[f] = component_base + comp[a];
        for (uint32_t e = off[a]; e < off[a + 1]; ++e)
          if (comp[tgt[e]] == comp[a]) cyclic_edges[f].push_back(m[tgt[e]]);
      }
    }
    component_base += ncomp;
    // Draw order: lower height first (higher priority number), a component's faces together.
    std::vector<uint32_t> order(k);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      if (height[comp[a]] != height[comp[b]]) return height[comp[a]] < height[comp[b]];
      return comp[a] < comp[b];
    });
    for (uint32_t a : order) c.cluster_faces.push_back(m[a]);
    c.cluster_offsets.push_back(uint32_t(c.cluster_faces.size()));
  }
  for (uint32_t f = 0; f < faces; ++f) {
    c.cyclic_targets.insert(c.cyclic_targets.end(), cyclic_edges[f].begin(), cyclic_edges[f].end());
    c.cyclic_offsets[f + 1] = uint32_t(c.cyclic_targets.size());
  }

  // Separating planes between clusters, i on the negative side and j on the positive one.
  std::vector<std::vector<Vec3d>> pts(clusters);
  std::vector<Vec3d> lo(clusters, Vec3d{INFINITY, INFINITY, INFINITY});
  std::vector<Vec3d> hi(clusters, Vec3d{-INFINITY, -INFINITY, -INFINITY});
  for (size_t i = 0; i < scene.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      const uint32_t cl = in.cluster_of[i];
      const Vec3d p = toD(scene.triangles[i].world[k]);
      pts[cl].push_back(p);
      lo[cl] = min(lo[cl], p), hi[cl] = max(hi[cl], p);
    }
  c.pair_separable.assign(size_t(clusters) * clusters, 0);
  c.pair_plane.assign(size_t(clusters) * clusters, Planed{});
  const auto separates = [&](const Planed& pl, uint32_t i, uint32_t j) {
    for (const Vec3d& p : pts[j])
      if (pl.signedDistance(p) < -eps) return false;
    for (const Vec3d& p : pts[i])
      if (pl.signedDistance(p) > eps) return false;
    return true;
  };
  for (uint32_t i = 0; i < clusters; ++i)
    for (uint32_t j = i + 1; j < clusters; ++j) {
      std::vector<Planed> cand;
      for (int ax = 0; ax < 3; ++ax) {
        Vec3d n{0, 0, 0};
        n[ax] = 1;
        if (hi[i][ax] <= lo[j][ax] + eps) cand.push_back({n, 0.5 * (hi[i][ax] + lo[j][ax])});
        if (hi[j][ax] <= lo[i][ax] + eps) cand.push_back({-n, -0.5 * (hi[j][ax] + lo[i][ax])});
      }
      const Vec3d ci = (lo[i] + hi[i]) * 0.5, cj = (lo[j] + hi[j]) * 0.5;
      if (lengthSquared(cj - ci) > 0) {
        const Vec3d n = normalize(cj - ci);
        double imax = -INFINITY, jmin = INFINITY;
        for (const Vec3d& p : pts[i]) imax = std::max(imax, dot(n, p));
        for (const Vec3d& p : pts[j]) jmin = std::min(jmin, dot(n, p));
        if (imax <= jmin + eps) cand.push_back({n, 0.5 * (imax + jmin)});
      }
      bool found = false;
      Planed plane;
      for (const Planed& pl : cand)
        if (!found && separates(pl, i, j)) found = true, plane = pl;
      // Face planes: of i with j in front, or of j with i in front (flipped).
      for (int who = 0; who < 2 && !found; ++who) {
        const uint32_t own = who == 0 ? i : j;
        for (uint32_t e = c.cluster_offsets[own]; e < c.cluster_offsets[own + 1] && !found; ++e) {
          const Planed& fp = c.face_plane[c.cluster_faces[e]];
          if (!(lengthSquared(fp.normal) > 0)) continue;
          const Planed pl = who == 0 ? fp : Planed{-fp.normal, -fp.d};
          if (separates(pl, i, j)) found = true, plane = pl;
        }
      }
      c.pair_separable[size_t(i) * clusters + j] = found;
      c.pair_plane[size_t(i) * clusters + j] = plane;
    }
}

// Per view: the order of a cyclic component's drawn faces — the "can obscure" pairs with
// overlapping screen boxes, sorted topologically, a remaining cycle broken by the farthest face.
// `where` maps a face to its index in the group (kNoTriangle elsewhere; restored on return).
// O(m² + edges) for m faces.
void orderCyclic(const HsrScene& scene, const HsrListPriorityCache& c,
                 std::span<const uint32_t> group, const std::vector<double>& zmax,
                 std::vector<uint32_t>& where, std::vector<uint32_t>& out) {
  const size_t m = group.size();
  for (size_t a = 0; a < m; ++a) where[group[a]] = uint32_t(a);
  std::vector<std::vector<uint32_t>> waiting_on_me(m);  // faces that must wait for this one
  std::vector<uint32_t> pending(m, 0);
  const auto boxes = [&](uint32_t a, uint32_t b) {
    const HsrTriangle& ta = scene.triangles[c.face_triangle[a]];
    const HsrTriangle& tb = scene.triangles[c.face_triangle[b]];
    const auto lo = [](const int32_t* v) { return std::min({v[0], v[1], v[2]}); };
    const auto hi = [](const int32_t* v) { return std::max({v[0], v[1], v[2]}); };
    return lo(ta.fx) < hi(tb.fx) && lo(tb.fx) < hi(ta.fx) && lo(ta.fy) < hi(tb.fy) &&
           lo(tb.fy) < hi(ta.fy);
  };
  for (size_t a = 0; a < m; ++a) {
    const uint32_t fa = group[a];
    for (uint32_t e = c.cyclic_offsets[fa]; e < c.cyclic_offsets[fa + 1]; ++e) {
      const uint32_t b = where[c.cyclic_targets[e]];
      if (b == kNoTriangle || !boxes(fa, group[b])) continue;
      // fa can obscure fb: fb is drawn first.
      waiting_on_me[b].push_back(uint32_t(a));
      ++pending[a];
    }
  }
  std::vector<uint8_t> done(m, 0);
  for (size_t drawn = 0; drawn < m; ++drawn) {
    size_t pick = m;
    for (size_t a = 0; a < m; ++a)  // the farthest ready face; else the farthest of all
      if (!done[a] && pending[a] == 0 && (pick == m || zmax[a] > zmax[pick])) pick = a;
    if (pick == m)
      for (size_t a = 0; a < m; ++a)
        if (!done[a] && (pick == m || zmax[a] > zmax[pick])) pick = a;
    done[pick] = 1;
    out.push_back(group[pick]);
    for (uint32_t w : waiting_on_me[pick])
      if (pending[w] > 0) --pending[w];
  }
  for (uint32_t f : group) where[f] = kNoTriangle;
}

}  // namespace

HsrResult hsrPainter(const HsrScene& scene) {
  HsrResult r = hsrBlankResult(scene);
  const Clock::time_point t0 = Clock::now();
  Canvas canvas{scene, r};
  Painter painter(scene, canvas);
  painter.run();
  r.stats.draw_ms = msSince(t0);
  r.stats.splits = painter.splits();
  r.stats.memory_bytes =
      painter.memoryBytes() + r.visible.size() * sizeof(uint32_t) + r.image.pixels.size();
  return r;
}

HsrResult hsrBsp(const HsrScene& scene, HsrBspCache* cache) {
  HsrResult r = hsrBlankResult(scene);
  HsrBspCache local;
  HsrBspCache& c = cache ? *cache : local;
  const uint64_t key = bspKey(scene);
  if (!c.built || c.key != key) {
    const Clock::time_point t0 = Clock::now();
    buildBspCache(scene, c);
    c.key = key;
    c.built = true;
    c.build_ms = msSince(t0);
    r.stats.preprocess_ms = c.build_ms;
  }
  const Clock::time_point t1 = Clock::now();
  const BspTree& tree = c.tree;
  const BspViewer viewer =
      scene.perspective ? BspViewer::at(toD(scene.eye)) : BspViewer::along(toD(scene.view_dir));
  std::vector<uint32_t> order(tree.fragments.size());
  bspTraverse(tree, viewer, BspOrder::kBackToFront, order);
  Canvas canvas{scene, r};
  std::vector<PieceCut> cuts;
  std::vector<Vec2d> pts;
  for (uint32_t fi : order) {
    const BspFragment& f = tree.fragments[fi];
    if (f.cut == kBspNone) {
      canvas.drawTriangle(f.id);
      continue;
    }
    const HsrTriangle& t = scene.triangles[f.id];
    const Vec3d w0 = toD(t.world[0]), w1 = toD(t.world[1]), w2 = toD(t.world[2]);
    cuts.clear();
    for (uint32_t k = f.cut; k != kBspNone; k = tree.cuts[k].parent) {
      const Planed& pl = tree.nodes[tree.cuts[k].node].plane;
      const double d[3] = {pl.signedDistance(w0), pl.signedDistance(w1), pl.signedDistance(w2)};
      cuts.push_back(makeCut(t, d, tree.cuts[k].side > 0));
    }
    pts.clear();
    for (const Vec3d& p : tree.fragmentVertices(f)) {
      double b[3];
      barycentric(w0, w1, w2, p, b);
      pts.push_back(screenOf(t, b));
    }
    canvas.drawPiece(f.id, cuts, boxOf(pts));
  }
  r.stats.draw_ms = msSince(t1);
  r.stats.splits = tree.stats.splits;
  r.stats.memory_bytes = bytesOf(tree.nodes) + bytesOf(tree.fragments) + bytesOf(tree.vertices) +
                         bytesOf(tree.cuts) + bytesOf(tree.reference) + bytesOf(order) +
                         r.visible.size() * sizeof(uint32_t) + r.image.pixels.size();
  return r;
}

HsrResult hsrListPriority(const HsrScene& scene, HsrListPriorityCache* cache) {
  HsrResult r = hsrBlankResult(scene);
  HsrListPriorityCache local;
  HsrListPriorityCache& c = cache ? *cache : local;
  // The inputs and the fingerprint are per-view work (draw_ms); building the cache is not.
  const Clock::time_point t1 = Clock::now();
  const ListPriorityInputs in = listPriorityInputs(scene);
  const uint64_t key = listPriorityKey(scene, in);
  if (!c.built || c.key != key) {
    const Clock::time_point t0 = Clock::now();
    buildListPriority(scene, in, c);
    c.key = key;
    c.built = true;
    c.build_ms = msSince(t0);
    r.stats.preprocess_ms = c.build_ms;
  }
  const uint32_t clusters = uint32_t(c.cluster_object.size());
  const double eps = 1e-6 * sceneScale(scene, false);

  // The farthest depth of each cluster and face in this view.
  std::vector<double> cluster_z(clusters, -INFINITY);
  std::vector<double> face_z(c.face_triangle.size());
  for (size_t f = 0; f < c.face_triangle.size(); ++f) {
    const HsrTriangle& t = scene.triangles[c.face_triangle[f]];
    face_z[f] = std::max({t.view[0].z, t.view[1].z, t.view[2].z});
    const uint32_t cl = in.cluster_of[c.face_triangle[f]];
    cluster_z[cl] = std::max(cluster_z[cl], face_z[f]);
  }
  // Cluster order: i before j when a separating plane has j on the eye's side; the rest by
  // farthest depth (Kahn's algorithm, the farthest ready cluster first).
  std::vector<std::vector<uint32_t>> after(clusters);
  std::vector<uint32_t> pending(clusters, 0);
  for (uint32_t i = 0; i < clusters; ++i)
    for (uint32_t j = i + 1; j < clusters; ++j) {
      if (!c.pair_separable[size_t(i) * clusters + j]) continue;
      const Planed& pl = c.pair_plane[size_t(i) * clusters + j];
      const double fe = scene.perspective ? pl.signedDistance(toD(scene.eye))
                                          : -dot(pl.normal, toD(scene.view_dir));
      if (fe > eps) after[i].push_back(j), ++pending[j];
      if (fe < -eps) after[j].push_back(i), ++pending[i];
    }
  std::vector<uint32_t> cluster_order;
  std::vector<uint8_t> placed(clusters, 0);
  for (uint32_t n = 0; n < clusters; ++n) {
    uint32_t pick = clusters;
    for (uint32_t a = 0; a < clusters; ++a)
      if (!placed[a] && pending[a] == 0 && (pick == clusters || cluster_z[a] > cluster_z[pick]))
        pick = a;
    if (pick == clusters)  // a cycle of separating planes: the farthest first
      for (uint32_t a = 0; a < clusters; ++a)
        if (!placed[a] && (pick == clusters || cluster_z[a] > cluster_z[pick])) pick = a;
    placed[pick] = 1;
    cluster_order.push_back(pick);
    for (uint32_t j : after[pick])
      if (pending[j] > 0) --pending[j];
  }

  // Faces by inverse priority within each cluster, back faces culled.
  Canvas canvas{scene, r};
  const auto drawn = [&](uint32_t f) {
    return (c.face_side[f] > 0) == scene.triangles[c.face_triangle[f]].front_facing;
  };
  std::vector<uint32_t> group, sorted, where(c.face_triangle.size(), kNoTriangle);
  std::vector<double> group_z;
  for (uint32_t cl : cluster_order) {
    const uint32_t e0 = c.cluster_offsets[cl], e1 = c.cluster_offsets[cl + 1];
    for (uint32_t e = e0; e < e1;) {
      const uint32_t f = c.cluster_faces[e];
      const uint32_t comp = c.face_component[f];
      if (comp == kNoTriangle) {
        if (drawn(f)) canvas.drawTriangle(c.face_triangle[f]);
        ++e;
        continue;
      }
      group.clear(), group_z.clear(), sorted.clear();
      for (; e < e1 && c.face_component[c.cluster_faces[e]] == comp; ++e)
        if (drawn(c.cluster_faces[e]))
          group.push_back(c.cluster_faces[e]), group_z.push_back(face_z[c.cluster_faces[e]]);
      orderCyclic(scene, c, group, group_z, where, sorted);
      for (uint32_t g : sorted) canvas.drawTriangle(c.face_triangle[g]);
    }
  }
  r.stats.draw_ms = msSince(t1) - r.stats.preprocess_ms;
  r.stats.memory_bytes = bytesOf(c.face_triangle) + bytesOf(c.face_side) + bytesOf(c.face_plane) +
                         bytesOf(c.face_priority) + bytesOf(c.face_component) +
                         bytesOf(c.cyclic_offsets) + bytesOf(c.cyclic_targets) +
                         bytesOf(c.cluster_faces) + bytesOf(c.pair_plane) + bytesOf(face_z) +
                         r.visible.size() * sizeof(uint32_t) + r.image.pixels.size();
  return r;
}

}  // namespace tessera

// Appel's visible-line algorithm by quantitative invisibility — seed 004 slides 36–37 (contour
// lines, QI seeded by brute force, propagated along edges and recomputed at vertices), the
// object-space entry of slides 42–47. See hidden_line.h.
#include "tessera/raster/hidden_line.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <numbers>
#include <tuple>

namespace tessera {

namespace {

using Clock = std::chrono::steady_clock;

struct Vertex {
  Vec2d p;   // screen
  double q;  // depth proxy, larger is nearer
};

double cross2(Vec2d a, Vec2d b) {
  return a.x * b.y - a.y * b.x;
}
Vec2d sub(Vec2d a, Vec2d b) {
  return {a.x - b.x, a.y - b.y};
}

// A contour edge as the crossing test reads it.
struct Contour {
  Vec2d c0, c1;
  double q0, q1;
  double xmin, xmax, ymin, ymax;
  uint32_t v0, v1;
  int net;  // Σ over adjacent occluders of the side of their third corner: ±1 on a contour
};

// An occluder as the piercing test reads it: its plane q = qa·x + qb·y + qc over the screen
// (a plane of the world is a plane of (x, y, q) too, since q is affine over it on the screen).
struct Face {
  Vec2d p[3];
  double qa, qb, qc;
  double xmin, xmax, ymin, ymax, qmin, qmax;
  uint32_t v[3];
};

// Items (contours, occluders) bucketed by the cells of the image their bounding boxes overlap,
// counts → offsets → data; items wholly outside the image are left out, since only crossings
// inside it are wanted. A query visits the cells of a box and meets an item once per cell:
// `stamp` keeps it from being tested twice.
class ScreenGrid {
 public:
  // Cells of about two items' share of the image each, 4 to 64 pixels wide.
  template <typename Box>
  void build(size_t n, int width, int height, Box&& box) {
    cell_ = std::clamp(2 * std::sqrt(double(width) * height / double(std::max<size_t>(n, 1))), 4.0,
                       64.0);
    nx_ = std::max(1, int(std::ceil(width / cell_)));
    ny_ = std::max(1, int(std::ceil(height / cell_)));
    width_ = width, height_ = height;
    start_.assign(size_t(nx_) * ny_ + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<uint32_t> fill;
      if (pass == 1) {
        for (size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
        items_.resize(start_.back());
        fill.assign(start_.begin(), start_.end() - 1);
      }
      for (size_t i = 0; i < n; ++i) {
        double x0, y0, x1, y1;
        box(i, x0, y0, x1, y1);
        int cx0, cy0, cx1, cy1;
        if (!cells(x0, y0, x1, y1, cx0, cy0, cx1, cy1)) continue;
        for (int cy = cy0; cy <= cy1; ++cy)
          for (int cx = cx0; cx <= cx1; ++cx) {
            const size_t c = size_t(cy) * nx_ + cx;
            if (pass == 0)
              ++start_[c + 1];
            else
              items_[fill[c]++] = uint32_t(i);
          }
      }
    }
    stamp_.assign(n, UINT32_MAX);
  }

  // Calls f(item) once for each item in a cell the box overlaps; `query` must differ between
  // consecutive calls.
  template <typename F>
  void visit(double x0, double y0, double x1, double y1, uint32_t query, F&& f) {
    int cx0, cy0, cx1, cy1;
    if (!cells(x0, y0, x1, y1, cx0, cy0, cx1, cy1)) return;
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) {
        const size_t c = size_t(cy) * nx_ + cx;
        for (uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
          const uint32_t i = items_[k];
          if (stamp_[i] == query) continue;
          stamp_[i] = query;
          f(i);
        }
      }
  }

  size_t bytes() const {
    return (start_.size() + items_.size() + stamp_.size()) * sizeof(uint32_t);
  }

 private:
  bool cells(double x0, double y0, double x1, double y1, int& cx0, int& cy0, int& cx1,
             int& cy1) const {
    if (!(x1 >= 0 && y1 >= 0 && x0 <= width_ && y0 <= height_)) return false;
    cx0 = std::clamp(int(std::floor(x0 / cell_)), 0, nx_ - 1);
    cx1 = std::clamp(int(std::floor(x1 / cell_)), 0, nx_ - 1);
    cy0 = std::clamp(int(std::floor(y0 / cell_)), 0, ny_ - 1);
    cy1 = std::clamp(int(std::floor(y1 / cell_)), 0, ny_ - 1);
    return true;
  }

  int nx_ = 1, ny_ = 1;
  double cell_ = 16, width_ = 0, height_ = 0;
  std::vector<uint32_t> start_, items_, stamp_;
};

class Appel {
 public:
  Appel(const HsrScene& scene, const HiddenLineOptions& options) : scene_(scene), opt_(options) {}

  HiddenLineResult run();

 private:
  void weld();
  void buildEdges(HiddenLineResult& out);
  // Occluders containing screen point p strictly and nearer than q there, except those having
  // vertex a (b = kNoTriangle: a point at vertex a) or both a and b (a point on edge ab).
  int bruteForceQi(Vec2d p, double q, uint32_t a, uint32_t b) const;
  int bruteForceQi(uint32_t v) const {
    return bruteForceQi(verts_[v].p, verts_[v].q, v, kNoTriangle);
  }
  int localCover(uint32_t v, uint32_t w) const;
  // QI changes along edge e (from v0 to v1), sorted by t: (t, σ·net) behind contour edges,
  // (t, ±1) where it pierces an occluder.
  // Only the part lo < t < hi (inside the image) is searched.
  void crossings(uint32_t ei, const HiddenLineEdge& e, double lo, double hi,
                 std::vector<std::pair<double, int>>& out);
  bool onScreen(const HiddenLineEdge& e, double& lo, double& hi) const;
  bool nearer(double q_front, double q_back) const {
    return q_front - q_back > opt_.depth_tolerance * std::max(std::abs(q_front), std::abs(q_back));
  }

  const HsrScene& scene_;
  const HiddenLineOptions& opt_;
  std::vector<uint32_t> vid_;  // per triangle corner (3 t + k): welded vertex
  std::vector<Vertex> verts_;
  std::vector<Vec3f> vworld_;
  std::vector<uint32_t> vtri_start_, vtri_;    // vertex → incident triangles (CSR)
  std::vector<uint32_t> vedge_start_, vedge_;  // vertex → incident edges (CSR)
  std::vector<Contour> contours_;
  std::vector<Face> faces_;  // the occluders
  ScreenGrid contour_grid_, face_grid_;
  std::vector<uint8_t> occluder_;  // per triangle: front-facing, or any with two_sided
};

void Appel::weld() {
  const auto& tris = scene_.triangles;
  const size_t corners = 3 * tris.size();
  std::vector<uint32_t> order(corners);
  for (size_t i = 0; i < corners; ++i) order[i] = uint32_t(i);
  auto key = [&](uint32_t c) {
    const HsrTriangle& t = tris[c / 3];
    const Vec3f& w = t.world[c % 3];
    return std::tuple(t.object, w.x, w.y, w.z);
  };
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const auto ka = key(a), kb = key(b);
    return ka != kb ? ka < kb : a < b;
  });
  vid_.assign(corners, 0);
  for (size_t i = 0; i < corners; ++i) {
    const uint32_t c = order[i];
    if (i == 0 || key(order[i - 1]) != key(c)) {
      const HsrTriangle& t = tris[c / 3];
      const int k = int(c % 3);
      const double q = scene_.perspective ? 1.0 / double(t.view[k].z) : -double(t.view[k].z);
      verts_.push_back({{double(t.screen[k].x), double(t.screen[k].y)}, q});
      vworld_.push_back(t.world[k]);
    }
    vid_[c] = uint32_t(verts_.size() - 1);
  }
  // Vertex → triangles.
  vtri_start_.assign(verts_.size() + 1, 0);
  for (uint32_t v : vid_) ++vtri_start_[v + 1];
  for (size_t v = 0; v < verts_.size(); ++v) vtri_start_[v + 1] += vtri_start_[v];
  vtri_.resize(corners);
  std::vector<uint32_t> fill(vtri_start_.begin(), vtri_start_.end() - 1);
  for (size_t c = 0; c < corners; ++c) vtri_[fill[vid_[c]]++] = uint32_t(c / 3);
}

void Appel::buildEdges(HiddenLineResult& out) {
  const auto& tris = scene_.triangles;
  struct Half {
    uint32_t lo, hi, tri;
  };
  std::vector<Half> halves;
  halves.reserve(3 * tris.size());
  for (size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t a = vid_[3 * t + k], b = vid_[3 * t + (k + 1) % 3];
      if (a != b) halves.push_back({std::min(a, b), std::max(a, b), uint32_t(t)});
    }
  std::sort(halves.begin(), halves.end(), [](const Half& a, const Half& b) {
    return a.lo != b.lo ? a.lo < b.lo : a.hi != b.hi ? a.hi < b.hi : a.tri < b.tri;
  });
  const double cos_crease = std::cos(double(opt_.crease_degrees) * std::numbers::pi / 180.0);
  auto normal = [&](uint32_t t) {
    const Vec3f* w = tris[t].world;
    const Vec3d a{double(w[1].x - w[0].x), double(w[1].y - w[0].y), double(w[1].z - w[0].z)};
    const Vec3d b{double(w[2].x - w[0].x), double(w[2].y - w[0].y), double(w[2].z - w[0].z)};
    return normalize(cross(a, b));
  };
  for (size_t i = 0; i < halves.size();) {
    size_t j = i;
    int occluders = 0, others = 0;
    while (j < halves.size() && halves[j].lo == halves[i].lo && halves[j].hi == halves[i].hi) {
      const bool o = occluder_[halves[j].tri];
      occluders += o;
      others += !o;
      ++j;
    }
    HiddenLineEdge e;
    e.v0 = halves[i].lo;
    e.v1 = halves[i].hi;
    e.tri0 = halves[i].tri;
    e.tri1 = j - i >= 2 ? halves[i + 1].tri : kNoTriangle;
    e.object = tris[e.tri0].object;
    e.a = {float(verts_[e.v0].p.x), float(verts_[e.v0].p.y)};
    e.b = {float(verts_[e.v1].p.x), float(verts_[e.v1].p.y)};
    e.world_a = vworld_[e.v0];
    e.world_b = vworld_[e.v1];
    // The occluding triangles on each side of the edge on the screen: crossing behind it onto
    // side σ changes QI by (occluders on σ) − (occluders on −σ) = σ · net.
    Contour c;
    c.v0 = e.v0, c.v1 = e.v1;
    c.c0 = verts_[e.v0].p, c.c1 = verts_[e.v1].p;
    c.net = 0;
    for (size_t k = i; k < j; ++k) {
      if (!occluder_[halves[k].tri]) continue;
      const uint32_t* tv = &vid_[3 * size_t(halves[k].tri)];
      const uint32_t third = tv[0] != e.v0 && tv[0] != e.v1   ? tv[0]
                             : tv[1] != e.v0 && tv[1] != e.v1 ? tv[1]
                                                              : tv[2];
      const double side = cross2(sub(c.c1, c.c0), sub(verts_[third].p, c.c0));
      c.net += side > 0 ? 1 : side < 0 ? -1 : 0;
    }
    e.contour = c.net != 0;
    const bool flat = j - i == 2 && tris[e.tri0].front_facing == tris[e.tri1].front_facing &&
                      dot(normal(e.tri0), normal(e.tri1)) > cos_crease;
    e.drawn = !flat && (occluders > 0 || (opt_.back_edges && others > 0));
    if (e.contour) {
      c.q0 = verts_[e.v0].q, c.q1 = verts_[e.v1].q;
      c.xmin = std::min(c.c0.x, c.c1.x), c.xmax = std::max(c.c0.x, c.c1.x);
      c.ymin = std::min(c.c0.y, c.c1.y), c.ymax = std::max(c.c0.y, c.c1.y);
      contours_.push_back(c);
    }
    out.stats.contour_edges += e.contour;
    out.stats.drawn_edges += e.drawn;
    out.edges.push_back(e);
    i = j;
  }
  for (size_t t = 0; t < tris.size(); ++t) {
    if (!occluder_[t]) continue;
    Face f;
    double q[3];
    for (int k = 0; k < 3; ++k) {
      f.v[k] = vid_[3 * t + k];
      f.p[k] = verts_[f.v[k]].p;
      q[k] = verts_[f.v[k]].q;
    }
    const Vec2d e1 = sub(f.p[1], f.p[0]), e2 = sub(f.p[2], f.p[0]);
    const double den = cross2(e1, e2);
    if (den == 0) continue;
    // Solve q = q0 + qa (x − x0) + qb (y − y0) through the other two corners.
    const double d1 = q[1] - q[0], d2 = q[2] - q[0];
    f.qa = (d1 * e2.y - d2 * e1.y) / den;
    f.qb = (d2 * e1.x - d1 * e2.x) / den;
    f.qc = q[0] - f.qa * f.p[0].x - f.qb * f.p[0].y;
    f.xmin = std::min({f.p[0].x, f.p[1].x, f.p[2].x});
    f.xmax = std::max({f.p[0].x, f.p[1].x, f.p[2].x});
    f.ymin = std::min({f.p[0].y, f.p[1].y, f.p[2].y});
    f.ymax = std::max({f.p[0].y, f.p[1].y, f.p[2].y});
    f.qmin = std::min({q[0], q[1], q[2]});
    f.qmax = std::max({q[0], q[1], q[2]});
    faces_.push_back(f);
  }
  contour_grid_.build(contours_.size(), scene_.width, scene_.height,
                      [&](size_t i, double& x0, double& y0, double& x1, double& y1) {
                        const Contour& c = contours_[i];
                        x0 = c.xmin, y0 = c.ymin, x1 = c.xmax, y1 = c.ymax;
                      });
  face_grid_.build(faces_.size(), scene_.width, scene_.height,
                   [&](size_t i, double& x0, double& y0, double& x1, double& y1) {
                     const Face& f = faces_[i];
                     x0 = f.xmin, y0 = f.ymin, x1 = f.xmax, y1 = f.ymax;
                   });
  // Vertex → edges.
  vedge_start_.assign(verts_.size() + 1, 0);
  for (const HiddenLineEdge& e : out.edges) ++vedge_start_[e.v0 + 1], ++vedge_start_[e.v1 + 1];
  for (size_t v = 0; v < verts_.size(); ++v) vedge_start_[v + 1] += vedge_start_[v];
  vedge_.resize(2 * out.edges.size());
  std::vector<uint32_t> fill(vedge_start_.begin(), vedge_start_.end() - 1);
  for (size_t k = 0; k < out.edges.size(); ++k) {
    vedge_[fill[out.edges[k].v0]++] = uint32_t(k);
    vedge_[fill[out.edges[k].v1]++] = uint32_t(k);
  }
}

// Brute force over all occluders. q over a projected triangle is affine in screen space:
// barycentric weights.
int Appel::bruteForceQi(Vec2d pp, double pq, uint32_t ea, uint32_t eb) const {
  const Vertex p{pp, pq};
  int qi = 0;
  for (size_t t = 0; t < scene_.triangles.size(); ++t) {
    if (!occluder_[t]) continue;
    const uint32_t* tv = &vid_[3 * t];
    const bool has_a = tv[0] == ea || tv[1] == ea || tv[2] == ea;
    const bool has_b = eb == kNoTriangle || tv[0] == eb || tv[1] == eb || tv[2] == eb;
    if (has_a && has_b) continue;
    const Vertex& a = verts_[vid_[3 * t]];
    const Vertex& b = verts_[vid_[3 * t + 1]];
    const Vertex& c = verts_[vid_[3 * t + 2]];
    const double area = cross2(sub(b.p, a.p), sub(c.p, a.p));
    if (area == 0) continue;
    const double l0 = cross2(sub(b.p, p.p), sub(c.p, p.p)) / area;
    const double l1 = cross2(sub(c.p, p.p), sub(a.p, p.p)) / area;
    const double l2 = 1 - l0 - l1;
    if (!(l0 > 0 && l1 > 0 && l2 > 0)) continue;
    qi += nearer(l0 * a.q + l1 * b.q + l2 * c.q, p.q);
  }
  return qi;
}

// The occluders incident to v, not containing the edge (v, w), that hide the edge just after
// v: its direction d = w − v lies strictly inside the face's corner at v, d = α u₁ + β u₂ with
// α, β > 0 over the corner's sides u₁, u₂, and q grows faster along d on the face than on the
// edge (both are at v's q at v).
int Appel::localCover(uint32_t v, uint32_t w) const {
  const Vertex& pv = verts_[v];
  const Vec2d d = sub(verts_[w].p, pv.p);
  const double dq_edge = verts_[w].q - pv.q;
  int n = 0;
  for (uint32_t k = vtri_start_[v]; k < vtri_start_[v + 1]; ++k) {
    const uint32_t t = vtri_[k];
    if (!occluder_[t]) continue;
    const uint32_t* c = &vid_[3 * size_t(t)];
    if (c[0] == w || c[1] == w || c[2] == w) continue;
    const int kv = c[0] == v ? 0 : c[1] == v ? 1 : 2;
    const Vertex& a = verts_[c[(kv + 1) % 3]];
    const Vertex& b = verts_[c[(kv + 2) % 3]];
    const Vec2d u1 = sub(a.p, pv.p), u2 = sub(b.p, pv.p);
    const double den = cross2(u1, u2);
    if (den == 0) continue;
    const double alpha = cross2(d, u2) / den, beta = cross2(u1, d) / den;
    if (!(alpha > 0 && beta > 0)) continue;
    const double dq_face = alpha * (a.q - pv.q) + beta * (b.q - pv.q);
    n +=
        dq_face - dq_edge > opt_.depth_tolerance * (std::abs(dq_face) + std::abs(dq_edge)) + 1e-300;
  }
  return n;
}

void Appel::crossings(uint32_t ei, const HiddenLineEdge& e, double lo, double hi,
                      std::vector<std::pair<double, int>>& out) {
  out.clear();
  const Vec2d p0 = verts_[e.v0].p, p1 = verts_[e.v1].p;
  const double q0 = verts_[e.v0].q, q1 = verts_[e.v1].q;
  const Vec2d dp = sub(p1, p0);
  const Vec2d a{p0.x + lo * dp.x, p0.y + lo * dp.y}, b{p0.x + hi * dp.x, p0.y + hi * dp.y};
  const double xmin = std::min(a.x, b.x), xmax = std::max(a.x, b.x);
  const double ymin = std::min(a.y, b.y), ymax = std::max(a.y, b.y);
  contour_grid_.visit(xmin, ymin, xmax, ymax, ei, [&](uint32_t ci) {
    const Contour& c = contours_[ci];
    if (c.xmax < xmin || c.xmin > xmax || c.ymax < ymin || c.ymin > ymax) return;
    if (c.v0 == e.v0 || c.v0 == e.v1 || c.v1 == e.v0 || c.v1 == e.v1) return;
    const Vec2d dc = sub(c.c1, c.c0);
    const double den = cross2(dp, dc);
    if (den == 0) return;  // parallel: no single crossing point
    const Vec2d r = sub(c.c0, p0);
    const double s = cross2(r, dc) / den;  // on the edge
    const double u = cross2(r, dp) / den;  // on the contour, half-open
    if (!(s > lo && s < hi && u >= 0 && u < 1)) return;
    if (!nearer(c.q0 + u * (c.q1 - c.q0), q0 + s * (q1 - q0))) return;
    const int towards = cross2(dc, dp) > 0 ? 1 : -1;  // side of c the edge moves to
    out.push_back({s, towards * c.net});
  });
  // Piercings: where the edge passes through an occluder (interpenetrating objects) it goes
  // behind that face or comes out in front of it without crossing a contour. The event must be
  // the change of the very predicate bruteForceQi counts at the vertices, nearer(a, b) with
  // a = q_face(p(s)) and b = q_edge(s), tolerance and all: else an end lying in the face's plane
  // (an object resting on the ground), where a − b is rounding noise of either sign, would be
  // given a piercing that the brute force at that vertex does not see, and every edge QI is
  // propagated to from there would be off by one. For a ≥ b, max(|a|, |b|) = max(a, −b), and
  // for a < b neither side holds, so
  //   a − b > τ·max(|a|, |b|)  ⟺  min(h₊, h₋) > 0,  h₊ = (1 − τ)·a − b,  h₋ = a − (1 − τ)·b,
  // both linear in s (a and b are affine on the screen). q has one sign over the view volume
  // (1/z > 0, or −z < 0 for a positive near distance), where one of the two decides alone: the
  // state changes at most once along the edge, at the zero of that one; an end within the
  // tolerance of the plane counts as in front, as at the vertex. +1 where the edge goes behind.
  const double k = 1 - opt_.depth_tolerance;
  const double qmin = std::min(q0, q1), qmax = std::max(q0, q1);
  face_grid_.visit(xmin, ymin, xmax, ymax, ei, [&](uint32_t fi) {
    const Face& f = faces_[fi];
    if (f.xmax < xmin || f.xmin > xmax || f.ymax < ymin || f.ymin > ymax) return;
    // A change inside the face has a ∈ [qmin, qmax] of the face, b in the edge's range, and
    // min(h₊, h₋) = 0 there; none if the face is wholly farther, or wholly nearer beyond the
    // tolerance (the predicate grows with a and falls with b).
    if (f.qmax < qmin || nearer(f.qmin, qmax)) return;
    bool shares = false;
    for (uint32_t v : f.v) shares = shares || v == e.v0 || v == e.v1;
    if (shares) return;
    const double a0 = f.qa * p0.x + f.qb * p0.y + f.qc, a1 = f.qa * p1.x + f.qb * p1.y + f.qc;
    const double hp0 = k * a0 - q0, hp1 = k * a1 - q1;  // h₊ at the ends
    const double hm0 = a0 - k * q0, hm1 = a1 - k * q1;  // h₋
    const bool behind0 = std::min(hp0, hm0) > 0, behind1 = std::min(hp1, hm1) > 0;
    if (behind0 == behind1) return;
    // The zero of whichever of h₊, h₋ changes sign; of both (mixed signs of q) the first one
    // going out, the last one going in.
    double s = behind0 ? 1 : 0;
    for (const auto& [h0, h1] : {std::pair(hp0, hp1), std::pair(hm0, hm1)}) {
      if ((h0 > 0) == (h1 > 0)) continue;
      const double z = h0 / (h0 - h1);
      s = behind0 ? std::min(s, z) : std::max(s, z);
    }
    if (!(s > lo && s < hi)) return;
    const Vec2d p{p0.x + s * dp.x, p0.y + s * dp.y};
    const double w0 = cross2(sub(f.p[1], p), sub(f.p[2], p));
    const double w1 = cross2(sub(f.p[2], p), sub(f.p[0], p));
    const double w2 = cross2(sub(f.p[0], p), sub(f.p[1], p));
    if (!((w0 > 0 && w1 > 0 && w2 > 0) || (w0 < 0 && w1 < 0 && w2 < 0))) return;
    out.push_back({s, behind0 ? -1 : 1});
  });
  std::sort(out.begin(), out.end());
}

// The part s ∈ [lo, hi] of the edge inside the image [0, W] × [0, H] (Liang–Barsky); false if
// the edge misses it. QI is only needed there, and only propagated through there: outside the
// image the scene lacks the triangles buildHsrScene dropped, whose neighbours' edges would
// pass for contours.
bool Appel::onScreen(const HiddenLineEdge& e, double& lo, double& hi) const {
  const Vec2d p0 = verts_[e.v0].p, d = sub(verts_[e.v1].p, p0);
  lo = 0, hi = 1;
  const double p[4] = {-d.x, d.x, -d.y, d.y};
  const double q[4] = {p0.x, double(scene_.width) - p0.x, p0.y, double(scene_.height) - p0.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
      continue;
    }
    const double r = q[k] / p[k];
    if (p[k] < 0)
      lo = std::max(lo, r);
    else
      hi = std::min(hi, r);
  }
  return lo < hi;
}

HiddenLineResult Appel::run() {
  const Clock::time_point t0 = Clock::now();
  HiddenLineResult out;
  occluder_.resize(scene_.triangles.size());
  for (size_t t = 0; t < occluder_.size(); ++t)
    occluder_[t] = opt_.two_sided || scene_.triangles[t].front_facing;
  weld();
  buildEdges(out);
  const size_t nv = verts_.size(), ne = out.edges.size();
  out.stats.vertices = nv;
  out.stats.edges = ne;

  std::vector<double> lo(ne), hi(ne);
  std::vector<uint8_t> active(ne), inside(nv), edge_done(ne, 0), seen(nv, 0);
  for (size_t k = 0; k < ne; ++k) active[k] = onScreen(out.edges[k], lo[k], hi[k]);
  for (size_t v = 0; v < nv; ++v) {
    const Vec2d p = verts_[v].p;
    inside[v] = p.x >= 0 && p.x <= scene_.width && p.y >= 0 && p.y <= scene_.height;
  }
  // Edges between two vertices inside the image carry QI from vertex to vertex.
  auto linking = [&](uint32_t ei) {
    return active[ei] && inside[out.edges[ei].v0] && inside[out.edges[ei].v1];
  };

  constexpr int kUnknown = INT32_MIN;
  std::vector<int> qi(nv, kUnknown);
  std::vector<std::vector<HiddenLineSegment>> edge_pieces(ne);
  std::vector<uint32_t> component, queue;
  std::vector<std::pair<double, int>> xs;
  auto changeWithin = [&](double a, double b) {
    int c = 0;
    for (const auto& x : xs) c += x.first > a && x.first < b ? x.second : 0;
    return c;
  };
  // The pieces of edge ei on [lo, hi] from QI q_lo at lo, cut at the crossings in between.
  auto emit = [&](uint32_t ei, int q_lo) {
    const HiddenLineEdge& e = out.edges[ei];
    if (!e.drawn) return;
    std::vector<HiddenLineSegment>& pieces = edge_pieces[ei];
    double t = lo[ei];
    int q = q_lo;
    auto piece = [&](double t1) {
      if (t1 <= t) return;
      HiddenLineSegment sg;
      sg.a = {float(e.a.x + (e.b.x - e.a.x) * t), float(e.a.y + (e.b.y - e.a.y) * t)};
      sg.b = {float(e.a.x + (e.b.x - e.a.x) * t1), float(e.a.y + (e.b.y - e.a.y) * t1)};
      sg.t0 = float(t), sg.t1 = float(t1);
      sg.edge = ei;
      sg.qi = q;
      pieces.push_back(sg);
    };
    for (const auto& x : xs) {
      if (x.first <= lo[ei] || x.first >= hi[ei]) continue;
      piece(x.first);
      t = x.first;
      q += x.second;
    }
    piece(hi[ei]);
  };

  for (uint32_t start = 0; start < nv; ++start) {
    if (seen[start] || !inside[start]) continue;
    // The component of `start` over linking edges, and its nearest vertex as the seed.
    component.assign(1, start);
    seen[start] = 1;
    for (size_t k = 0; k < component.size(); ++k) {
      const uint32_t v = component[k];
      for (uint32_t j = vedge_start_[v]; j < vedge_start_[v + 1]; ++j) {
        if (!linking(vedge_[j])) continue;
        const HiddenLineEdge& e = out.edges[vedge_[j]];
        const uint32_t w = e.v0 == v ? e.v1 : e.v0;
        if (!seen[w]) seen[w] = 1, component.push_back(w);
      }
    }
    uint32_t seed = start;
    for (uint32_t v : component)
      if (verts_[v].q > verts_[seed].q) seed = v;
    qi[seed] = bruteForceQi(seed);
    ++out.stats.seeds;

    // Breadth-first propagation along the edges.
    queue.assign(1, seed);
    for (size_t k = 0; k < queue.size(); ++k) {
      const uint32_t v = queue[k];
      for (uint32_t j = vedge_start_[v]; j < vedge_start_[v + 1]; ++j) {
        const uint32_t ei = vedge_[j];
        if (edge_done[ei] || !active[ei]) continue;
        edge_done[ei] = 1;
        const HiddenLineEdge& e = out.edges[ei];
        crossings(ei, e, lo[ei], hi[ei], xs);
        // QI at lo along the edge, from whichever end is known (lo = 0 at an inside v0).
        const int q_lo = v == e.v0 ? qi[v] + localCover(e.v0, e.v1)
                                   : qi[v] + localCover(e.v1, e.v0) - changeWithin(lo[ei], 1);
        emit(ei, q_lo);
        out.stats.crossings += uint64_t(std::count_if(xs.begin(), xs.end(), [&](const auto& x) {
          return x.first > lo[ei] && x.first < hi[ei];
        }));
        if (!linking(ei)) continue;
        const uint32_t w = v == e.v0 ? e.v1 : e.v0;
        const int w_qi = v == e.v0 ? q_lo + changeWithin(0, 1) - localCover(e.v1, e.v0)
                                   : q_lo - localCover(e.v0, e.v1);
        if (qi[w] == kUnknown) {
          qi[w] = w_qi;
          if (w_qi < 0) {  // impossible: an error upstream; recompute by brute force
            qi[w] = bruteForceQi(w);
            ++out.stats.seeds;
            ++out.stats.inconsistencies;
          }
          queue.push_back(w);
        } else if (qi[w] != w_qi) {
          ++out.stats.inconsistencies;
        }
      }
    }
  }
  // Edges crossing the image with both ends outside it: seeded by brute force at the middle of
  // their part inside.
  for (uint32_t ei = 0; ei < ne; ++ei) {
    if (edge_done[ei] || !active[ei]) continue;
    edge_done[ei] = 1;
    const HiddenLineEdge& e = out.edges[ei];
    crossings(ei, e, lo[ei], hi[ei], xs);
    const double mid = 0.5 * (lo[ei] + hi[ei]);
    const Vec2d p0 = verts_[e.v0].p, p1 = verts_[e.v1].p;
    const Vec2d pm{p0.x + mid * (p1.x - p0.x), p0.y + mid * (p1.y - p0.y)};
    const double qm = verts_[e.v0].q + mid * (verts_[e.v1].q - verts_[e.v0].q);
    const int q_mid = bruteForceQi(pm, qm, e.v0, e.v1);
    ++out.stats.seeds;
    emit(ei, q_mid - changeWithin(lo[ei], mid));
    out.stats.crossings += uint64_t(std::count_if(
        xs.begin(), xs.end(), [&](const auto& x) { return x.first > lo[ei] && x.first < hi[ei]; }));
  }

  for (const auto& pieces : edge_pieces) {
    const size_t first_visible = out.visible.size();
    for (const HiddenLineSegment& sg : pieces) {
      out.pieces.push_back(sg);
      if (sg.qi != 0) continue;
      if (out.visible.size() > first_visible && out.visible.back().t1 == sg.t0) {
        out.visible.back().b = sg.b;
        out.visible.back().t1 = sg.t1;
      } else {
        out.visible.push_back(sg);
      }
    }
  }
  out.stats.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

}  // namespace

HiddenLineResult appelHiddenLines(const HsrScene& scene, const HiddenLineOptions& options) {
  return Appel(scene, options).run();
}

Image drawHiddenLines(const HiddenLineResult& lines, int width, int height,
                      const HiddenLineDrawOptions& options) {
  Image image(width, height, 4);
  const uint8_t bg[4] = {options.background.r, options.background.g, options.background.b,
                         options.background.a};
  image.fill(bg);
  auto draw = [&](const HiddenLineSegment& s, Color8 color) {
    drawLine(image, {double(s.a.x) - 0.5, double(s.a.y) - 0.5},
             {double(s.b.x) - 0.5, double(s.b.y) - 0.5}, options.algorithm, color);
  };
  if (options.show_hidden)
    for (const HiddenLineSegment& s : lines.pieces)
      if (s.qi > 0) draw(s, options.hidden);
  for (const HiddenLineSegment& s : lines.visible) draw(s, options.visible);
  return image;
}

std::string hiddenLinesSvg(const HiddenLineResult& lines, int width, int height,
                           const HiddenLineDrawOptions& options) {
  std::string out;
  auto it = std::back_inserter(out);
  auto rgb = [](Color8 c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); };
  fmt::format_to(it,
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
                 "viewBox=\"0 0 {} {}\">\n<rect width=\"100%\" height=\"100%\" fill=\"{}\"/>\n",
                 width, height, width, height, rgb(options.background));
  auto path = [&](bool hidden, Color8 color) {
    fmt::format_to(it,
                   "<path fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" "
                   "stroke-linecap=\"round\"{} d=\"",
                   rgb(color), options.stroke_width, hidden ? " stroke-dasharray=\"4 3\"" : "");
    const auto& list = hidden ? lines.pieces : lines.visible;
    for (const HiddenLineSegment& s : list)
      if (!hidden || s.qi > 0)
        fmt::format_to(it, "M{:.2f} {:.2f}L{:.2f} {:.2f}", s.a.x, s.a.y, s.b.x, s.b.y);
    out += "\"/>\n";
  };
  if (options.show_hidden) path(true, options.hidden);
  path(false, options.visible);
  out += "</svg>\n";
  return out;
}

}  // namespace tessera

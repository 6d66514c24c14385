// 2D polygons: crossing and winding tests, trapezoidal tessellation under a winding rule —
// seed 004 slides 10–12. See polygon2d.h for the rules and the method.
#include "tessera/geometry/polygon2d.h"

#include <algorithm>
#include <cmath>

#include "tessera/core/assert.h"

namespace tessera {

double signedArea(std::span<const Vec2d> contour) {
  const size_t n = contour.size();
  double twice = 0;
  for (size_t i = 0; i < n; ++i) twice += cross(contour[i], contour[i + 1 == n ? 0 : i + 1]);
  return 0.5 * twice;
}

double signedArea(std::span<const Contour2d> contours) {
  double area = 0;
  for (const Contour2d& c : contours) area += signedArea(c);
  return area;
}

Orientation orientation(std::span<const Vec2d> contour) {
  const double a = signedArea(contour);
  return a > 0 ? Orientation::kCounterClockwise
               : (a < 0 ? Orientation::kClockwise : Orientation::kDegenerate);
}

RayCrossings rayCrossings(std::span<const Vec2d> contour, Vec2d p) {
  RayCrossings r;
  const size_t n = contour.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2d a = contour[i];
    const Vec2d b = contour[i + 1 == n ? 0 : i + 1];
    const bool a_above = a.y > p.y;
    const bool b_above = b.y > p.y;
    if (a_above == b_above) continue;  // both on one side, horizontal edges included
    // lo.y ≤ p.y < hi.y: the endpoint on the ray's line counts as below (the half-open rule).
    const Vec2d lo = b_above ? a : b;
    const Vec2d hi = b_above ? b : a;
    if (edgeCrossingX(lo, hi, p.y) > p.x) {
      ++r.crossings;
      r.winding += b_above ? 1 : -1;
    }
  }
  return r;
}

RayCrossings rayCrossings(std::span<const Contour2d> contours, Vec2d p) {
  RayCrossings r;
  for (const Contour2d& c : contours) {
    RayCrossings one = rayCrossings(c, p);
    r.crossings += one.crossings;
    r.winding += one.winding;
  }
  return r;
}

namespace {

struct SweepEdge {
  Vec2d lo, hi;  // lo.y < hi.y
  double slope;  // dx/dy, the order of edges that meet at the bottom of a slab
  int dir;       // +1 when the contour runs from lo to hi (upwards), −1 otherwise
};

// x of the edge at height y; the endpoints exactly at their own heights.
double xAt(const SweepEdge& e, double y) {
  if (y <= e.lo.y) return e.lo.x;
  if (y >= e.hi.y) return e.hi.x;
  return edgeCrossingX(e.lo, e.hi, y);
}

// Two edges whose crossing lies within this fraction of a slab's height above its bottom are
// taken to cross at the bottom (their order there is decided by rounding): swapping them early
// misplaces an area of at most this fraction of the slab's.
constexpr double kCrossingAtBottom = 1e-12;

bool insideWinding(int64_t w, FillRule rule) {
  return rule == FillRule::kEvenOdd ? (w % 2) != 0 : w != 0;
}

// A trapezoid being grown: between edges left and right, from y0 up to y1.
struct OpenTrapezoid {
  uint32_t left, right;
  double y0, y1;
  bool continued;
};

class Sweep {
 public:
  Sweep(std::span<const Contour2d> contours, FillRule rule, std::vector<Triangle2d>& out)
      : rule_(rule), out_(out) {
    for (const Contour2d& c : contours) {
      const size_t n = c.size();
      for (size_t i = 0; i < n; ++i) {
        const Vec2d a = c[i];
        const Vec2d b = c[i + 1 == n ? 0 : i + 1];
        TESSERA_ASSERT(isFinite(a) && isFinite(b), "tessellate: coordinates must be finite");
        if (a.y == b.y) continue;  // horizontal: bounds no slab from the side
        SweepEdge e;
        e.dir = b.y > a.y ? 1 : -1;
        e.lo = e.dir > 0 ? a : b;
        e.hi = e.dir > 0 ? b : a;
        e.slope = (e.hi.x - e.lo.x) / (e.hi.y - e.lo.y);
        edges_.push_back(e);
      }
    }
  }

  Status run(const TessellateOptions& options, TessellateStats& stats) {
    stats.edges = edges_.size();
    if (edges_.empty()) return Status::ok();
    const uint32_t count = uint32_t(edges_.size());
    std::vector<uint32_t> by_lo(count);
    std::vector<double> events;
    events.reserve(2 * size_t(count));
    for (uint32_t e = 0; e < count; ++e) {
      by_lo[e] = e;
      events.push_back(edges_[e].lo.y);
      events.push_back(edges_[e].hi.y);
    }
    std::sort(by_lo.begin(), by_lo.end(),
              [&](uint32_t a, uint32_t b) { return edges_[a].lo.y < edges_[b].lo.y; });
    std::sort(events.begin(), events.end());
    events.erase(std::unique(events.begin(), events.end()), events.end());
    key_.assign(count, 0);
    open_of_left_.assign(count, -1);

    size_t next_edge = 0, next_event = 0;
    uint64_t crossing_stops = 0;  // slabs ended by a crossing since the last vertex event
    double y0 = events[0];
    for (;;) {
      std::erase_if(active_, [&](uint32_t e) { return edges_[e].hi.y <= y0; });
      while (next_edge < count && edges_[by_lo[next_edge]].lo.y <= y0)
        active_.push_back(by_lo[next_edge++]);
      while (next_event < events.size() && events[next_event] <= y0) ++next_event;
      if (next_event == events.size()) break;
      const double y_next = events[next_event];
      if (active_.empty()) {
        closeAll();
        y0 = y_next;
        continue;
      }

      // Order at the bottom of the slab, ties by slope (the order just above y0).
      for (uint32_t e : active_) key_[e] = xAt(edges_[e], y0);
      std::sort(active_.begin(), active_.end(), [&](uint32_t a, uint32_t b) {
        if (key_[a] != key_[b]) return key_[a] < key_[b];
        if (edges_[a].slope != edges_[b].slope) return edges_[a].slope < edges_[b].slope;
        return a < b;
      });

      // Neighbours that cross at y0 (to rounding: their keys there are not to be trusted) are
      // put in their order just above it; then the lowest crossing above y0 is between
      // neighbours: where their x difference d changes sign, interpolated linearly from d0 ≥ 0
      // at y0 to d1 < 0 at y_next (exact for straight edges).
      const double height = y_next - y0;
      auto crossingFraction = [&](size_t i) {  // of the slab, or 2 when the pair does not cross
        const uint32_t l = active_[i], r = active_[i + 1];
        const double d1 = xAt(edges_[r], y_next) - xAt(edges_[l], y_next);
        if (!(d1 < 0)) return 2.0;
        const double d0 = key_[r] - key_[l];
        if (!(d0 > 0)) return 0.0;  // at or below y0 (d0 < 0 only after a swap below)
        const double t = d0 / (d0 - d1);
        return t <= kCrossingAtBottom || !(y0 + t * height > y0) ? 0.0 : t;
      };
      for (size_t i = 0; i + 1 < active_.size();) {
        // Each swap removes an inversion of the order by x at y_next: this ends.
        if (crossingFraction(i) == 0.0) {
          std::swap(active_[i], active_[i + 1]);
          ++stats.work;
          if (i > 0) --i;
          continue;
        }
        ++i;
      }
      double y1 = y_next;
      bool ended_by_crossing = false;
      const uint64_t a = active_.size();
      if (crossing_stops < a * (a - 1) / 2 + a) {
        for (size_t i = 0; i + 1 < active_.size(); ++i) {
          const double t = crossingFraction(i);
          if (t >= 1) continue;
          const double yc = y0 + t * height;
          if (yc < y1) {
            y1 = yc;
            ended_by_crossing = true;
          }
        }
      }
      crossing_stops = ended_by_crossing ? crossing_stops + 1 : 0;
      stats.crossings += ended_by_crossing ? 1 : 0;
      ++stats.slabs;
      stats.work += a;
      if (options.max_work != 0 && stats.work > options.max_work) {
        closeAll();
        stats.trapezoids = trapezoids_;
        return Status::errorf(
            "tessellation needs more than {} edge visits ({} edges, {} crossings so far)",
            options.max_work, edges_.size(), stats.crossings);
      }
      slab(y0, y1);
      y0 = y1;
    }
    closeAll();
    stats.trapezoids = trapezoids_;
    return Status::ok();
  }

 private:
  // The filled runs of the slab [y0, y1]: gaps between consecutive active edges are inside
  // or out by the winding number accumulated from the left.
  void slab(double y0, double y1) {
    next_.clear();
    int64_t w = 0;
    uint32_t left = 0;
    for (uint32_t e : active_) {
      const bool before = insideWinding(w, rule_);
      w += edges_[e].dir;
      const bool after = insideWinding(w, rule_);
      if (!before && after) left = e;
      if (before && !after) run(left, e, y0, y1);
    }
    TESSERA_ASSERT(w == 0, "tessellate: unbalanced crossings in a slab");
    for (OpenTrapezoid& t : open_) {
      open_of_left_[t.left] = -1;
      if (!t.continued) emit(t);
    }
    open_.swap(next_);
    for (size_t i = 0; i < open_.size(); ++i) {
      open_[i].continued = false;
      open_of_left_[open_[i].left] = int32_t(i);
    }
  }

  void run(uint32_t left, uint32_t right, double y0, double y1) {
    const int32_t j = open_of_left_[left];
    if (j >= 0 && open_[size_t(j)].right == right && !open_[size_t(j)].continued) {
      OpenTrapezoid& t = open_[size_t(j)];
      t.continued = true;
      next_.push_back({left, right, t.y0, y1, false});
    } else {
      next_.push_back({left, right, y0, y1, false});
    }
  }

  void closeAll() {
    for (OpenTrapezoid& t : open_) {
      open_of_left_[t.left] = -1;
      emit(t);
    }
    open_.clear();
  }

  // Two counter-clockwise triangles, one when a side has no width (a rounding-inverted side is
  // taken as zero width), none for a trapezoid without area.
  void emit(const OpenTrapezoid& t) {
    const SweepEdge& l = edges_[t.left];
    const SweepEdge& r = edges_[t.right];
    const Vec2d bl{xAt(l, t.y0), t.y0};
    const Vec2d tl{xAt(l, t.y1), t.y1};
    Vec2d br{xAt(r, t.y0), t.y0};
    Vec2d tr{xAt(r, t.y1), t.y1};
    if (br.x < bl.x) br.x = bl.x;
    if (tr.x < tl.x) tr.x = tl.x;
    const size_t before = out_.size();
    if (br.x > bl.x) push({bl, br, tr});
    if (tr.x > tl.x) push({bl, tr, tl});
    if (out_.size() > before) ++trapezoids_;
  }

  // Slivers whose computed area is not positive (a rounding-thin slab) are dropped.
  void push(const Triangle2d& t) {
    if (cross(t.b - t.a, t.c - t.a) > 0) out_.push_back(t);
  }

  FillRule rule_;
  std::vector<Triangle2d>& out_;
  std::vector<SweepEdge> edges_;
  std::vector<uint32_t> active_;
  std::vector<double> key_;  // x at the bottom of the current slab, per edge
  std::vector<OpenTrapezoid> open_, next_;
  std::vector<int32_t> open_of_left_;  // index into open_ by left edge, or −1
  uint64_t trapezoids_ = 0;
};

}  // namespace

Status tessellate(std::span<const Contour2d> contours, FillRule rule, std::vector<Triangle2d>& out,
                  const TessellateOptions& options, TessellateStats* stats) {
  TessellateStats local;
  Sweep sweep(contours, rule, out);
  Status s = sweep.run(options, stats ? *stats : local);
  return s;
}

std::vector<Triangle2d> tessellate(std::span<const Contour2d> contours, FillRule rule) {
  std::vector<Triangle2d> out;
  Status s = tessellate(contours, rule, out);
  TESSERA_ASSERT(s.isOk(), "tessellate without a work limit cannot fail");
  return out;
}

}  // namespace tessera

// Distance between two triangle meshes — seed 002 §18–19 (the error of a level of detail); see
// mesh_distance.h for the sampling, the guarantee and the default density. Private here: a
// compact AABB tree over triangles for closest-point queries.
#include "tessera/lod/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <span>
#include <utility>
#include <vector>

#include "tessera/core/parallel.h"
#include "tessera/geometry/aabb.h"
#include "tessera/geometry/distance.h"
#include "tessera/geometry/triangle.h"

namespace tessera {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr uint32_t kNoTriangle = std::numeric_limits<uint32_t>::max();

// Indices of `points` sorted along the Morton (Z-order) curve of `box`: 21 bits an axis,
// interleaved; ties by index. Queries made in this order land near each other, so the tree
// nodes and triangles they touch stay in cache and each query's answer is a good starting bound
// for the next. (Mesh files often list triangles in no spatial order at all.)
std::vector<uint32_t> mortonOrder(const std::vector<Vec3d>& points, const Aabbd& box) {
  auto spread = [](uint64_t x) {  // 21 bits → every third bit of 63
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
  };
  const Vec3d e = box.extent();
  std::vector<std::pair<uint64_t, uint32_t>> keys(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    uint64_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = e[k] > 0 ? (points[i][k] - box.min[k]) / e[k] : 0.0;
      code |= spread(uint64_t(std::clamp(t, 0.0, 1.0) * double(0x1fffff))) << k;
    }
    keys[i] = {code, uint32_t(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<uint32_t> order(points.size());
  for (size_t i = 0; i < points.size(); ++i) order[i] = keys[i].second;
  return order;
}

// A checked mesh in double precision: its triangles, the vertices they use, area and bounds.
struct PreparedMesh {
  std::vector<Triangle3d> triangles;
  std::vector<Vec3d> used_vertices;  // in Morton order (see mortonOrder)
  double area = 0;
  Aabbd box;
};

Expected<PreparedMesh> prepare(const TriangleMesh& mesh, const char* name) {
  const size_t nv = mesh.positions.size();
  if (mesh.indices.size() % 3 != 0)
    return Status::errorf("{}: {} indices is not a whole number of triangles", name,
                          mesh.indices.size());
  if (mesh.indices.empty()) return Status::errorf("{} has no triangles", name);
  if (mesh.triangleCount() >= kNoTriangle)
    return Status::errorf("{}: {} triangles is too many", name, mesh.triangleCount());
  std::vector<bool> used(nv, false);
  for (size_t i = 0; i < mesh.indices.size(); ++i) {
    const uint32_t v = mesh.indices[i];
    if (v >= nv)
      return Status::errorf("{}: triangle {} has vertex index {} but the mesh has {} vertices",
                            name, i / 3, v, nv);
    used[v] = true;
  }
  PreparedMesh out;
  for (size_t v = 0; v < nv; ++v) {
    if (!used[v]) continue;
    const Vec3f& p = mesh.positions[v];
    if (!isFinite(p))
      return Status::errorf("{}: vertex {} is not finite ({}, {}, {})", name, v, p.x, p.y, p.z);
    out.used_vertices.push_back(vecCast<double>(p));
    out.box.extend(out.used_vertices.back());
  }
  const std::vector<uint32_t> order = mortonOrder(out.used_vertices, out.box);
  std::vector<Vec3d> sorted(order.size());
  for (size_t i = 0; i < order.size(); ++i) sorted[i] = out.used_vertices[order[i]];
  out.used_vertices = std::move(sorted);
  out.triangles.resize(mesh.triangleCount());
  for (size_t t = 0; t < out.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k)
      out.triangles[t].v[k] = vecCast<double>(mesh.positions[mesh.indices[3 * t + k]]);
    out.area += out.triangles[t].area();
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// AABB tree over triangles: median split of the centroids along the longest axis of their box,
// leaves of at most kLeafSize triangles, nodes in one flat array with the two children of a node
// side by side. Median splits keep the depth at ⌈log2(T / kLeafSize)⌉ + 1, so the traversal
// stacks below have a fixed size.
class TriangleTree {
 public:
  struct Nearest {
    double squared = kInf;
    uint32_t triangle = kNoTriangle;  // position in the tree's order (see triangle())
  };
  // A triangle near a block of points: its tree position and the distance from the block's
  // centre to its box.
  struct Candidate {
    double key;
    uint32_t triangle;
  };

  explicit TriangleTree(const std::vector<Triangle3d>& triangles) {
    const uint32_t n = uint32_t(triangles.size());
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::vector<Vec3d> centroid(n);
    for (uint32_t t = 0; t < n; ++t) centroid[t] = triangles[t].centroid();
    nodes_.reserve(2 * (n / kLeafSize + 1));
    nodes_.push_back({});
    struct Task {
      uint32_t node, begin, end;
    };
    std::vector<Task> tasks = {{0, 0, n}};
    while (!tasks.empty()) {
      const Task task = tasks.back();
      tasks.pop_back();
      Aabbd box, centres;
      for (uint32_t i = task.begin; i < task.end; ++i) {
        for (const Vec3d& p : triangles[order[i]].v) box.extend(p);
        centres.extend(centroid[order[i]]);
      }
      nodes_[task.node].box = FloatBox(box);
      if (task.end - task.begin <= kLeafSize) {
        nodes_[task.node].first = task.begin;
        nodes_[task.node].count = task.end - task.begin;
        continue;
      }
      const Vec3d e = centres.extent();
      const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
      const uint32_t mid = task.begin + (task.end - task.begin) / 2;
      std::nth_element(order.begin() + task.begin, order.begin() + mid, order.begin() + task.end,
                       [&](uint32_t a, uint32_t b) {
                         const double ca = centroid[a][axis], cb = centroid[b][axis];
                         return ca < cb || (ca == cb && a < b);
                       });
      const uint32_t left = uint32_t(nodes_.size());
      nodes_.push_back({});
      nodes_.push_back({});
      nodes_[task.node].first = left;
      nodes_[task.node].count = 0;
      tasks.push_back({left + 1, mid, task.end});
      tasks.push_back({left, task.begin, mid});
    }
    triangles_.resize(n);
    faces_.resize(n);
    boxes_.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
      const Triangle3d& t = triangles[order[i]];
      triangles_[i] = t;
      Aabbd box;
      for (const Vec3d& p : t.v) box.extend(p);
      boxes_[i] = FloatBox(box);
      Face& f = faces_[i];
      f.a = t.v[0];
      f.ab = t.v[1] - t.v[0];
      f.ac = t.v[2] - t.v[0];
      const Vec3d nn = cross(f.ab, f.ac);
      const double l2 =
          std::max({lengthSquared(f.ab), lengthSquared(f.ac), lengthSquared(t.v[2] - t.v[1])});
      // Flat to 1e-6 (height over longest edge) or worse: the general query, which treats
      // slivers and zero-area triangles as their edges.
      const double nn2 = lengthSquared(nn);
      f.general = !(nn2 > 1e-12 * l2 * l2) || !std::isfinite(nn2);
      if (!f.general) f.normal = nn / std::sqrt(nn2);
    }
  }

  // O(log T) expected: ordered depth-first search, the nearer child first, a subtree skipped when
  // its box is no nearer than the best triangle so far. `hint` (a tree position, or kNoTriangle)
  // gives the starting bound; the answer's distance does not depend on it.
  Nearest nearest(const Vec3d& p, uint32_t hint) const {
    Nearest best;
    if (hint != kNoTriangle) best = {squaredDistance(p, hint), hint};
    struct Entry {
      uint32_t node;
      double squared;
    };
    Entry stack[kStackSize];
    int top = 0;
    stack[top++] = {0, boxDistance2(p, nodes_[0].box)};
    while (top > 0) {
      const Entry e = stack[--top];
      if (e.squared >= best.squared) continue;
      const Node& node = nodes_[e.node];
      if (node.count > 0) {
        for (uint32_t i = node.first; i < node.first + node.count; ++i) testTriangle(p, i, best);
        continue;
      }
      const uint32_t l = node.first, r = node.first + 1;
      const double dl = boxDistance2(p, nodes_[l].box), dr = boxDistance2(p, nodes_[r].box);
      TESSERA_ASSERT(top + 2 <= kStackSize, "AABB tree deeper than its traversal stack");
      // Pushed far first, so the near child is searched first and tightens the bound.
      if (dl <= dr) {
        if (dr < best.squared) stack[top++] = {r, dr};
        if (dl < best.squared) stack[top++] = {l, dl};
      } else {
        if (dl < best.squared) stack[top++] = {l, dl};
        if (dr < best.squared) stack[top++] = {r, dr};
      }
    }
    return best;
  }

  // Every triangle whose box is within `radius` of `centre`, nearest box first.
  void gather(const Vec3d& centre, double radius, std::vector<Candidate>& out) const {
    out.clear();
    const double r2 = radius * radius;
    uint32_t stack[kStackSize];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (boxDistance2(centre, node.box) > r2) continue;
      if (node.count > 0) {
        for (uint32_t i = node.first; i < node.first + node.count; ++i) {
          const double d2 = boxDistance2(centre, boxes_[i]);
          if (d2 > r2) continue;
          // The plane is a second lower bound of the distance to the triangle (none for a
          // general triangle, whose normal is left 0).
          const double h = dot(faces_[i].normal, centre - faces_[i].a);
          if (h * h > r2) continue;
          out.push_back({std::sqrt(d2), i});
        }
        continue;
      }
      TESSERA_ASSERT(top + 2 <= kStackSize, "AABB tree deeper than its traversal stack");
      stack[top++] = node.first + 1;
      stack[top++] = node.first;
    }
    std::sort(out.begin(), out.end(), [](const Candidate& a, const Candidate& b) {
      return a.key < b.key || (a.key == b.key && a.triangle < b.triangle);
    });
  }

  // The nearest of `candidates` (gathered around a centre c) to p, |p − c| = offset, starting
  // from `best`. A candidate's box is at least key − offset from p, so the scan stops at the
  // first key ≥ offset + √best: no later candidate can be nearer.
  Nearest nearestAmong(const Vec3d& p, double offset, const std::vector<Candidate>& candidates,
                       Nearest best) const {
    double limit = offset + std::sqrt(best.squared);
    for (const Candidate& c : candidates) {
      if (c.key >= limit) break;
      if (testTriangle(p, c.triangle, best)) limit = offset + std::sqrt(best.squared);
    }
    return best;
  }

  const Triangle3d& triangle(uint32_t position) const { return triangles_[position]; }

  // Exact squared distance from p to the triangle at tree position i. Well-shaped triangles by
  // Voronoi regions (Ericson, Real-Time Collision Detection §5.1.5): the signs of six dot
  // products with the edges, and of three 2×2 minors, tell which vertex, edge or the face is
  // nearest; the face's distance is the plane's, |n̂·(p − a)|. No witness point and no frame
  // built per call: about a fifth of the cost of the general query, which handles the rest
  // (slivers, zero-area triangles) and which the tests compare this against.
  double squaredDistance(const Vec3d& p, uint32_t i) const {
    const Face& f = faces_[i];
    if (f.general) return distance(p, triangles_[i]).squared;
    const Vec3d ap = p - f.a;
    const double d1 = dot(f.ab, ap), d2 = dot(f.ac, ap);
    if (d1 <= 0 && d2 <= 0) return lengthSquared(ap);  // vertex a
    const Vec3d bp = ap - f.ab;
    const double d3 = dot(f.ab, bp), d4 = dot(f.ac, bp);
    if (d3 >= 0 && d4 <= d3) return lengthSquared(bp);  // vertex b
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return lengthSquared(ap - f.ab * (d1 / (d1 - d3)));
    const Vec3d cp = ap - f.ac;
    const double d5 = dot(f.ab, cp), d6 = dot(f.ac, cp);
    if (d6 >= 0 && d5 <= d6) return lengthSquared(cp);  // vertex c
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return lengthSquared(ap - f.ac * (d2 / (d2 - d6)));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
      const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      return lengthSquared(bp - (f.ac - f.ab) * w);  // edge bc
    }
    const double h = dot(f.normal, ap);
    return h * h;
  }

 private:
  static constexpr uint32_t kLeafSize = 4;
  static constexpr int kStackSize = 128;  // depth ≤ 33 for 2^32 triangles, ≤ 2 entries a level

  // A box in float, rounded outwards so that it still contains what the double box did (the
  // vertices come from float positions, so in practice nothing is rounded): half the bytes, and
  // the traversals are bound by memory traffic.
  struct FloatBox {
    float lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    FloatBox() = default;
    explicit FloatBox(const Aabbd& b) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = float(b.min[k]);
        if (double(lo[k]) > b.min[k]) lo[k] = std::nextafter(lo[k], -kInfF);
        hi[k] = float(b.max[k]);
        if (double(hi[k]) < b.max[k]) hi[k] = std::nextafter(hi[k], kInfF);
      }
    }
  };
  static constexpr float kInfF = std::numeric_limits<float>::infinity();

  struct Node {
    FloatBox box;
    uint32_t first = 0;  // leaf: first triangle; inner: the left child (right = first + 1)
    uint32_t count = 0;  // leaf: triangle count (> 0); inner: 0
  };
  // What the inner loops read per triangle, in tree order.
  struct Face {
    Vec3d a, ab, ac;        // a, b − a, c − a
    Vec3d normal{0, 0, 0};  // unit, unless general
    bool general = false;   // too flat for the Voronoi-region test
  };

  // Updates `best` with triangle i when it is nearer; true if it was. The triangle's box is a
  // cheap lower bound tried first.
  bool testTriangle(const Vec3d& p, uint32_t i, Nearest& best) const {
    if (boxDistance2(p, boxes_[i]) >= best.squared) return false;
    const double d2 = squaredDistance(p, i);
    if (!(d2 < best.squared)) return false;
    best = {d2, i};
    return true;
  }

  static double boxDistance2(const Vec3d& p, const FloatBox& b) {
    const double dx = std::max(std::max(double(b.lo[0]) - p.x, p.x - double(b.hi[0])), 0.0);
    const double dy = std::max(std::max(double(b.lo[1]) - p.y, p.y - double(b.hi[1])), 0.0);
    const double dz = std::max(std::max(double(b.lo[2]) - p.z, p.z - double(b.hi[2])), 0.0);
    return dx * dx + dy * dy + dz * dz;
  }

  std::vector<Node> nodes_;
  std::vector<FloatBox> boxes_;  // each triangle's, in tree order
  std::vector<Face> faces_;
  std::vector<Triangle3d> triangles_;  // in tree order
};

// ---------------------------------------------------------------------------------------------
// Sampling.

// SplitMix64 (Steele, Lea, Flood 2014): a counter-based generator, so each triangle's stream
// comes from its own index and nothing is shared between threads.
struct SplitMix64 {
  uint64_t state;
  uint64_t next() {
    uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

// Subdivisions of a triangle's edges for `density` samples per unit area: k² sub-triangles of
// area ≤ 1/density. NaN-safe: zero area, zero or infinite density give 1 (k is capped; the
// caller refuses totals beyond max_samples, which any capped k exceeds).
uint64_t subdivisions(double area, double density) {
  const double x = area * density;
  if (!(x > 1)) return 1;
  const double k = std::ceil(std::sqrt(x));
  return k < double(1u << 20) ? uint64_t(k) : uint64_t(1) << 20;
}

struct Sums {
  double max = -1;
  Vec3d max_point{};
  uint32_t max_triangle = kNoTriangle;
  double sum = 0, sum2 = 0, bound = 0;
  uint64_t samples = 0;

  void add(const Vec3d& p, const TriangleTree::Nearest& nearest, double weight) {
    const double d = std::sqrt(nearest.squared);
    if (d > max) {
      max = d;
      max_point = p;
      max_triangle = nearest.triangle;
    }
    sum += weight * d;
    sum2 += weight * d * d;
    ++samples;
  }
  // Later chunks come later in sample order: a tie keeps the earlier maximum.
  void merge(const Sums& o) {
    if (o.max > max) {
      max = o.max;
      max_point = o.max_point;
      max_triangle = o.max_triangle;
    }
    sum += o.sum;
    sum2 += o.sum2;
    bound = std::max(bound, o.bound);
    samples += o.samples;
  }
};

// The stratified samples of one triangle, handed out in blocks of nearby points. The k × k
// barycentric grid has cells (i, j), i + j < k, each holding the upright sub-triangle
// (i, j), (i + 1, j), (i, j + 1) and, when i + j + 1 < k, the inverted one (i + 1, j),
// (i + 1, j + 1), (i, j + 1); one uniform point per sub-triangle, by folding the unit square onto
// it. Blocks are kBlock × kBlock cells, taken row of blocks by row; the order of the points, and
// so of the random numbers, is fixed.
constexpr uint64_t kBlock = 4;

template <typename F>
void forEachSampleBlock(const Triangle3d& tri, uint64_t k, SplitMix64& rng, F&& f) {
  const Vec3d e1 = (tri.v[1] - tri.v[0]) / double(k), e2 = (tri.v[2] - tri.v[0]) / double(k);
  auto grid = [&](uint64_t i, uint64_t j) { return tri.v[0] + e1 * double(i) + e2 * double(j); };
  Vec3d block[2 * kBlock * kBlock];
  size_t count = 0;
  auto sample = [&](const Vec3d& c0, const Vec3d& c1, const Vec3d& c2) {
    double u = rng.uniform(), v = rng.uniform();
    if (u + v > 1) {
      u = 1 - u;
      v = 1 - v;
    }
    block[count++] = c0 + (c1 - c0) * u + (c2 - c0) * v;
  };
  for (uint64_t bi = 0; bi < k; bi += kBlock) {
    for (uint64_t bj = 0; bi + bj < k; bj += kBlock) {
      count = 0;
      for (uint64_t i = bi; i < std::min(k, bi + kBlock); ++i) {
        for (uint64_t j = bj; j < bj + kBlock && i + j < k; ++j) {
          sample(grid(i, j), grid(i + 1, j), grid(i, j + 1));
          if (i + j + 1 < k) sample(grid(i + 1, j), grid(i + 1, j + 1), grid(i, j + 1));
        }
      }
      if (count > 0) f(std::span<const Vec3d>(block, count));
    }
  }
}

double longestEdge(const Triangle3d& t) {
  return std::sqrt(std::max({lengthSquared(t.v[1] - t.v[0]), lengthSquared(t.v[2] - t.v[1]),
                             lengthSquared(t.v[0] - t.v[2])}));
}

uint64_t mix(uint64_t a, uint64_t b) {
  SplitMix64 s{a ^ (b * 0xd1b54a32d192ed03ull)};
  return s.next();
}

constexpr size_t kTriangleGrain = 256;

constexpr size_t kPointGrain = 1024;

struct Measured {
  OneSidedDistance result;
  double sum2 = 0;  // Σ w d² (for the two-sided RMS)
};

// Measures blocks of nearby sample points against the target tree. A block of points within r
// of its centre c is answered from one neighbourhood: the nearest triangle t* of a point p has
// d(p, t*) ≤ d(p, B) ≤ d(c, B) + r, so its box is within d(c, B) + 2r of c. One tree query at c
// and one gather of the triangles that near replace a tree descent per point; each point then
// scans the gathered triangles, nearest box first, until no box can be nearer than its best.
// Points come in per triangle; consecutive small triangles (in Morton order, so neighbours) are
// merged into one block while it stays compact.
class BlockMeasurer {
 public:
  BlockMeasurer(const TriangleTree& to, Sums& sums) : to_(to), sums_(sums) {}

  void add(std::span<const Vec3d> points, double weight) {
    TESSERA_ASSERT(points.size() <= kBlockPoints, "a sample block larger than the buffer");
    Aabbd box;
    for (const Vec3d& p : points) box.extend(p);
    if (count_ > 0) {
      Aabbd merged = box_;
      merged.extend(box);
      if (count_ + points.size() > kBlockPoints ||
          length(merged.extent()) >
              kMergeGrowth * std::max(length(box.extent()), length(box_.extent())))
        flush();
    }
    for (const Vec3d& p : points) {
      points_[count_] = p;
      weights_[count_++] = weight;
    }
    box_.extend(box);
  }

  void flush() {
    if (count_ == 0) return;
    const Vec3d c = box_.center();
    double r = 0;
    for (size_t i = 0; i < count_; ++i) r = std::max(r, distance(points_[i], c));
    TriangleTree::Nearest n = to_.nearest(c, hint_);
    // Widened by 1e-12, relative to the reach and to the coordinates, so that rounding in the
    // box distances cannot drop the answer at the boundary.
    const double reach = (std::sqrt(n.squared) + 2 * r) * (1 + 1e-12) + 1e-12 * length(c);
    to_.gather(c, reach, candidates_);
    for (size_t i = 0; i < count_; ++i) {
      const Vec3d& p = points_[i];
      const TriangleTree::Nearest start{to_.squaredDistance(p, n.triangle), n.triangle};
      n = to_.nearestAmong(p, distance(p, c), candidates_, start);
      sums_.add(p, n, weights_[i]);
    }
    hint_ = n.triangle;
    count_ = 0;
    box_ = Aabbd();
  }

 private:
  static constexpr size_t kBlockPoints = 2 * kBlock * kBlock;
  static constexpr double kMergeGrowth = 2.0;

  const TriangleTree& to_;
  Sums& sums_;
  Vec3d points_[kBlockPoints];
  double weights_[kBlockPoints];
  size_t count_ = 0;
  Aabbd box_;
  uint32_t hint_ = kNoTriangle;
  std::vector<TriangleTree::Candidate> candidates_;
};

Measured measure(const PreparedMesh& from, const TriangleTree& to, double density,
                 const MeshDistanceOptions& options, uint64_t side) {
  const size_t nt = from.triangles.size();
  std::vector<Sums> tri_sums(chunkCount(nt, kTriangleGrain));
  if (options.sample_triangles) {
    std::vector<Vec3d> centroids(nt);
    for (size_t t = 0; t < nt; ++t) centroids[t] = from.triangles[t].centroid();
    const std::vector<uint32_t> order = mortonOrder(centroids, from.box);
    parallelFor(nt, kTriangleGrain, [&](size_t begin, size_t end) {
      Sums& s = tri_sums[begin / kTriangleGrain];
      BlockMeasurer blocks(to, s);
      for (size_t i = begin; i < end; ++i) {
        const uint32_t t = order[i];
        const Triangle3d& tri = from.triangles[t];
        const uint64_t k = subdivisions(tri.area(), density);
        const double weight = tri.area() / double(k * k);
        SplitMix64 rng{mix(mix(options.seed, side), t)};
        forEachSampleBlock(tri, k, rng,
                           [&](std::span<const Vec3d> points) { blocks.add(points, weight); });
        s.bound = std::max(s.bound, longestEdge(tri) / double(k));
      }
      blocks.flush();
    });
  } else {
    Sums edges;  // vertices only: every point of a triangle is within its longest edge of one
    for (const Triangle3d& tri : from.triangles)
      edges.bound = std::max(edges.bound, longestEdge(tri));
    tri_sums.assign(1, edges);
  }
  Sums total;
  for (const Sums& s : tri_sums) total.merge(s);
  if (options.sample_vertices) {
    const size_t nv = from.used_vertices.size();
    std::vector<Sums> vertex_sums(chunkCount(nv, kPointGrain));
    parallelFor(nv, kPointGrain, [&](size_t begin, size_t end) {
      Sums& s = vertex_sums[begin / kPointGrain];
      uint32_t hint = kNoTriangle;
      for (size_t v = begin; v < end; ++v) {
        const TriangleTree::Nearest n = to.nearest(from.used_vertices[v], hint);
        hint = n.triangle;
        s.add(from.used_vertices[v], n, 0.0);
      }
    });
    for (const Sums& s : vertex_sums) total.merge(s);
  }
  OneSidedDistance out;
  out.max = total.max;
  out.max_point = total.max_point;
  out.max_closest = distance(total.max_point, to.triangle(total.max_triangle)).closest[1];
  out.area = from.area;
  out.mean = from.area > 0 ? total.sum / from.area : 0;
  out.rms = from.area > 0 ? std::sqrt(total.sum2 / from.area) : 0;
  out.error_bound = total.bound;
  out.samples = total.samples;
  return {out, total.sum2};
}

double diagonalOf(const PreparedMesh& a, const PreparedMesh& b) {
  Aabbd box = a.box;
  box.extend(b.box);
  return length(box.extent());
}

// Samples per unit area from the options (see MeshDistanceOptions), and the check that the
// sampled meshes stay within max_samples at that density.
Expected<double> samplingDensity(const MeshDistanceOptions& o, const PreparedMesh& a,
                                 const PreparedMesh& b, bool both_sides) {
  if (!o.sample_triangles && !o.sample_vertices)
    return Status::error("mesh distance: neither triangles nor vertices are sampled");
  if (!(o.samples_per_area >= 0) || !std::isfinite(o.samples_per_area))
    return Status::errorf("mesh distance: samples_per_area {} is not a finite number ≥ 0",
                          o.samples_per_area);
  if (!(o.relative_spacing >= 0) || !std::isfinite(o.relative_spacing))
    return Status::errorf("mesh distance: relative_spacing {} is not a finite number ≥ 0",
                          o.relative_spacing);
  double density = 0;
  if (o.samples_per_area > 0) {
    density = o.samples_per_area;
  } else if (o.total_samples > 0) {
    const double area = a.area + b.area;
    density = area > 0 ? double(o.total_samples) / area : 0;
  } else if (o.relative_spacing > 0) {
    const double s = o.relative_spacing * diagonalOf(a, b);
    density = s > 0 ? 4 / (std::sqrt(3.0) * s * s) : 0;
  } else {
    return Status::error(
        "mesh distance: no sampling density (samples_per_area, total_samples and "
        "relative_spacing are all 0)");
  }
  double count = 0;
  auto add = [&](const PreparedMesh& m) {
    if (o.sample_triangles)
      for (const Triangle3d& t : m.triangles) {
        const double k = double(subdivisions(t.area(), density));
        count += k * k;
      }
    if (o.sample_vertices) count += double(m.used_vertices.size());
  };
  add(a);
  if (both_sides) add(b);
  if (count > double(o.max_samples))
    return Status::errorf(
        "mesh distance: {:.0f} samples at {:.6g} per unit area is more than max_samples = {}",
        count, density, o.max_samples);
  return density;
}

}  // namespace

Expected<MeshDistance> meshDistance(const TriangleMesh& a, const TriangleMesh& b,
                                    const MeshDistanceOptions& options) {
  auto pa = prepare(a, "mesh a");
  if (!pa) return pa.status();
  auto pb = prepare(b, "mesh b");
  if (!pb) return pb.status();
  auto density = samplingDensity(options, *pa, *pb, true);
  if (!density) return density.status();
  const TriangleTree tree_a(pa->triangles), tree_b(pb->triangles);
  const Measured ab = measure(*pa, tree_b, *density, options, 0);
  const Measured ba = measure(*pb, tree_a, *density, options, 1);
  MeshDistance out;
  out.a_to_b = ab.result;
  out.b_to_a = ba.result;
  out.hausdorff = std::max(ab.result.max, ba.result.max);
  const double area = pa->area + pb->area;
  out.rms = area > 0 ? std::sqrt((ab.sum2 + ba.sum2) / area) : 0;
  out.diagonal = diagonalOf(*pa, *pb);
  return out;
}

Expected<OneSidedDistance> oneSidedDistance(const TriangleMesh& from, const TriangleMesh& to,
                                            const MeshDistanceOptions& options) {
  auto pa = prepare(from, "mesh a");
  if (!pa) return pa.status();
  auto pb = prepare(to, "mesh b");
  if (!pb) return pb.status();
  auto density = samplingDensity(options, *pa, *pb, false);
  if (!density) return density.status();
  const TriangleTree tree_b(pb->triangles);
  return measure(*pa, tree_b, *density, options, 0).result;
}

Expected<std::vector<double>> distancesToMesh(std::span<const Vec3d> points,
                                              const TriangleMesh& mesh) {
  auto pm = prepare(mesh, "mesh");
  if (!pm) return pm.status();
  for (size_t i = 0; i < points.size(); ++i)
    if (!isFinite(points[i]))
      return Status::errorf("point {} is not finite ({}, {}, {})", i, points[i].x, points[i].y,
                            points[i].z);
  const TriangleTree tree(pm->triangles);
  std::vector<double> out(points.size());
  parallelFor(points.size(), kPointGrain, [&](size_t begin, size_t end) {
    uint32_t hint = kNoTriangle;
    for (size_t i = begin; i < end; ++i) {
      const TriangleTree::Nearest n = tree.nearest(points[i], hint);
      hint = n.triangle;
      out[i] = std::sqrt(n.squared);
    }
  });
  return out;
}

}  // namespace tessera

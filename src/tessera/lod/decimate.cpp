// Edge-collapse decimation — seed 002 §19 (EdgeCollapse, the edge heap, the look-ahead, infinite
// weights, collapse records); quadric weights after Garland and Heckbert (1997).
#include "tessera/lod/decimate.h"

#include <algorithm>
#include <cmath>

#include "tessera/core/parallel.h"
#include "tessera/lod/clod_mesh.h"
#include "tessera/lod/detail/edge_heap.h"
#include "tessera/lod/mesh_distance.h"
#include "tessera/mesh/normals.h"

namespace tessera {
namespace {

constexpr uint32_t kNone = ~0u;
constexpr float kBlockedKey = std::numeric_limits<float>::infinity();

// Q(p) = pᵀAp + 2bᵀp + c for the sum of weighted squared plane distances w·(n·p + d)², with
// A = Σ w nnᵀ, b = Σ w d n, c = Σ w d²; weight = Σ w (the area the quadric stands for).
struct Quadric {
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  double bx = 0, by = 0, bz = 0, c = 0;
  double weight = 0;

  void addPlane(const Vec3d& n, double d, double w) {
    xx += w * n.x * n.x, xy += w * n.x * n.y, xz += w * n.x * n.z;
    yy += w * n.y * n.y, yz += w * n.y * n.z, zz += w * n.z * n.z;
    bx += w * d * n.x, by += w * d * n.y, bz += w * d * n.z;
    c += w * d * d;
  }
  Quadric& operator+=(const Quadric& q) {
    xx += q.xx, xy += q.xy, xz += q.xz, yy += q.yy, yz += q.yz, zz += q.zz;
    bx += q.bx, by += q.by, bz += q.bz, c += q.c, weight += q.weight;
    return *this;
  }
  double eval(const Vec3d& p) const {
    double ax = xx * p.x + xy * p.y + xz * p.z;
    double ay = xy * p.x + yy * p.y + yz * p.z;
    double az = xz * p.x + yz * p.y + zz * p.z;
    return p.x * ax + p.y * ay + p.z * az + 2 * (bx * p.x + by * p.y + bz * p.z) + c;
  }
  // The heap's weight: Q(p)/√(area). Garland's plain sum Q(p) grows with the area merged, so
  // a small feature far from its planes (a thin limb) is cheap and goes early; the mean Q/area
  // ignores area, so big smooth regions and small sharp ones cost alike. Between the two, the
  // square root measured best on the meshes (Hausdorff distance at 50/10/1%: below
  // meshoptimizer's in 13 of 15 cases, against 10 for the mean and fewer for the sum).
  double weightKey(const Vec3d& p) const {
    return weight > 0 ? std::max(0.0, eval(p)) / std::sqrt(weight) : std::max(0.0, eval(p));
  }
};

Quadric sum(const Quadric& a, const Quadric& b) {
  Quadric q = a;
  q += b;
  return q;
}

// The minimiser of Q: A p = −b by Cramer's rule, refused when A is near singular (a flat or
// cylindrical neighbourhood, where the minimiser is a plane or a line and the point chosen
// would be arbitrary) or when the point lands far from the edge.
bool solveOptimal(const Quadric& q, const Vec3d& a, const Vec3d& b, Vec3d& out) {
  double c00 = q.yy * q.zz - q.yz * q.yz;
  double c01 = q.xz * q.yz - q.xy * q.zz;
  double c02 = q.xy * q.yz - q.xz * q.yy;
  double det = q.xx * c00 + q.xy * c01 + q.xz * c02;
  double scale = q.xx + q.yy + q.zz;
  if (!(std::abs(det) > 1e-9 * scale * scale * scale)) return false;
  double c11 = q.xx * q.zz - q.xz * q.xz;
  double c12 = q.xy * q.xz - q.xx * q.yz;
  double c22 = q.xx * q.yy - q.xy * q.xy;
  double inv = -1.0 / det;
  Vec3d p{(c00 * q.bx + c01 * q.by + c02 * q.bz) * inv,
          (c01 * q.bx + c11 * q.by + c12 * q.bz) * inv,
          (c02 * q.bx + c12 * q.by + c22 * q.bz) * inv};
  Vec3d mid = (a + b) * 0.5;
  if (!(lengthSquared(p - mid) <= 4.0 * lengthSquared(b - a))) return false;
  out = p;
  return true;
}

// The best point of the segment ab: Q(a + s(b − a)) is a quadratic in s, minimised on [0, 1].
Vec3d bestOnSegment(const Quadric& q, const Vec3d& a, const Vec3d& b) {
  double qa = q.eval(a), qb = q.eval(b), qm = q.eval((a + b) * 0.5);
  // Q(s) = qa + s(4qm − 3qa − qb) + s²(2qa + 2qb − 4qm).
  double c2 = 2 * qa + 2 * qb - 4 * qm, c1 = 4 * qm - 3 * qa - qb;
  double s = qa <= qb ? 0.0 : 1.0;
  if (c2 > 0) {
    double m = std::clamp(-c1 / (2 * c2), 0.0, 1.0);
    if (qa + m * (c1 + m * c2) < std::min(qa, qb)) s = m;
  }
  return a + (b - a) * s;
}

// Variable-length lists (triangles or edges of a vertex) in one array: a list that outgrows
// its room moves to the end with twice the room, so appends are amortised O(1) and the array
// stays within a small multiple of the initial total.
struct ListRef {
  uint32_t begin = 0, size = 0, cap = 0;
};

class ListArena {
 public:
  std::vector<uint32_t> data;

  uint32_t* begin(const ListRef& l) { return data.data() + l.begin; }
  void push(ListRef& l, uint32_t value) {
    if (l.size == l.cap) {
      uint32_t cap = std::max<uint32_t>(4, l.cap * 2);
      uint32_t at = uint32_t(data.size());
      data.resize(data.size() + cap);
      std::copy_n(data.data() + l.begin, l.size, data.data() + at);
      l.begin = at, l.cap = cap;
    }
    data[l.begin + l.size++] = value;
  }
  void erase(ListRef& l, uint32_t value) {
    uint32_t* p = begin(l);
    for (uint32_t i = 0; i < l.size; ++i)
      if (p[i] == value) {
        p[i] = p[--l.size];
        return;
      }
  }
};

enum VertexFlags : uint8_t {
  kVertexDead = 1,
  kVertexBoundary = 2,
  kVertexLocked = 4,
  kVertexHasBlocked = 8,  // some edge of the vertex may carry kEdgeBlocked
};
enum EdgeFlags : uint8_t {
  kEdgeDead = 1,
  kEdgeBlocked = 2,  // refused for now (fold, link condition, error); retried after a change
  kEdgeFixed = 4,    // refused for good (non-manifold, locked boundary, locked vertex)
  kEdgeStale = 8,    // an endpoint's quadric grew: the weight is a lower bound, recompute it
};

class Decimator {
 public:
  Decimator(const TriangleMesh& mesh, const DecimateOptions& options)
      : in_(mesh), opt_(options), cos_max_angle_(std::cos(options.max_normal_angle * M_PI / 180)) {}

  Status init();
  void run();
  DecimateResult finish();

 private:
  void reorder();
  void buildAdjacency();
  void classifyVertices();
  void buildQuadrics();
  void evaluate(uint32_t e);
  float heapKey(uint32_t e) const {
    return (edge_[e].flags & (kEdgeBlocked | kEdgeFixed)) ? kBlockedKey : edge_[e].cost;
  }
  bool topologyAllows(uint32_t keep, uint32_t thrown, bool& fixed);
  bool foldFree(uint32_t keep, uint32_t thrown, const Vec3d& target);
  void collapse(uint32_t e);
  void block(uint32_t e, bool fixed) {
    edge_[e].flags |= fixed ? kEdgeFixed : kEdgeBlocked;
    if (!fixed)
      vflags_[edge_[e].v[0]] |= kVertexHasBlocked, vflags_[edge_[e].v[1]] |= kVertexHasBlocked;
    heap_.update(e, kBlockedKey);
  }
  // √(Q/W) at the target, the RMS plane distance, from the key: Q/W = key/√W.
  double collapseError(uint32_t e) const {
    double w = vert_[edge_[e].v[0]].q.weight + vert_[edge_[e].v[1]].q.weight;
    return std::sqrt(w > 0 ? double(edge_[e].cost) / std::sqrt(w) : double(edge_[e].cost));
  }
  uint32_t other(uint32_t e, uint32_t v) const {
    return edge_[e].v[0] == v ? edge_[e].v[1] : edge_[e].v[0];
  }
  uint32_t findEdge(uint32_t a, uint32_t b) {
    uint32_t* p = edges_.begin(vedges_[a]);
    for (uint32_t i = 0; i < vedges_[a].size; ++i)
      if (other(p[i], a) == b) return p[i];
    return kNone;
  }
  // The triangles on edge ab (alive ones), and their third vertices.
  int edgeTriangles(uint32_t a, uint32_t b, uint32_t* opposite, int max);
  Vec3d triangleNormal(uint32_t t) const {
    const uint32_t* v = &tri_[3 * t];
    return cross(vert_[v[1]].pos - vert_[v[0]].pos, vert_[v[2]].pos - vert_[v[0]].pos);
  }

  const TriangleMesh& in_;
  DecimateOptions opt_;
  double cos_max_angle_;

  size_t n_ = 0, m_ = 0;
  // A vertex's quadric and position side by side: every weight needs both, for both endpoints.
  struct VertexData {
    Quadric q;
    Vec3d pos;
  };
  std::vector<VertexData> vert_;
  std::vector<uint8_t> vflags_;
  std::vector<uint32_t> tri_;  // 3 per triangle; a dead triangle has tri_[3t] == kNone
  // The working order (see reorder()): vertex v is input vertex perm_[v]; triangle t is input
  // triangle tri_input_[t], with its vertices initial_tri_[3t..3t+3) before any collapse.
  std::vector<uint32_t> perm_, rank_, tri_input_, initial_tri_;  // rank_: input → working
  ListArena tris_, edges_;
  std::vector<ListRef> vtris_, vedges_;

  // Edges as one record each: a collapse touches all of an edge's fields at once.
  struct Edge {
    uint32_t v[2];
    float cost;     // the weight: mean squared plane distance at the target
    uint8_t flags;  // EdgeFlags
    uint8_t keep;   // 0: v[0] is kept, 1: v[1]
    Vec3f target;
  };
  std::vector<Edge> edge_;
  detail::EdgeHeap heap_;

  size_t alive_triangles_ = 0;
  DecimateStats stats_;

  // Collapse log for the CollapseSequence: per collapse, the triangles deleted and the
  // (triangle, corner) slots whose vertex changed from the thrown to the kept one.
  struct LoggedCollapse {
    uint32_t keep, thrown;
    uint32_t deleted_begin, modified_begin;
    Vec3d before, after;
    float error;
  };
  std::vector<LoggedCollapse> log_;
  std::vector<uint32_t> log_deleted_, log_modified_;

  // mark_[x] == stamp_: x is a neighbour of the vertex markNeighbours() was last called for.
  void markNeighbours(uint32_t v) {
    ++stamp_;
    const uint32_t* p = edges_.begin(vedges_[v]);
    for (uint32_t i = 0; i < vedges_[v].size; ++i) mark_[other(p[i], v)] = stamp_;
  }
  std::vector<uint32_t> mark_;
  uint32_t stamp_ = 0;
};

Status Decimator::init() {
  n_ = in_.positions.size();
  if (in_.indices.size() % 3 != 0)
    return Status::errorf("decimate: {} indices is not a whole number of triangles",
                          in_.indices.size());
  if (n_ >= kNone / 2 || in_.indices.size() / 3 >= kNone / 4)
    return Status::errorf("decimate: {} vertices / {} triangles is more than supported", n_,
                          in_.indices.size() / 3);
  for (size_t i = 0; i < n_; ++i) {
    const Vec3f& p = in_.positions[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      return Status::errorf("decimate: vertex {} has a non-finite coordinate ({}, {}, {})", i, p.x,
                            p.y, p.z);
  }
  size_t tin = in_.indices.size() / 3;
  for (size_t t = 0; t < tin; ++t) {
    const uint32_t* v = &in_.indices[3 * t];
    for (int k = 0; k < 3; ++k)
      if (v[k] >= n_)
        return Status::errorf("decimate: triangle {} has index {} but the mesh has {} vertices", t,
                              v[k], n_);
  }
  reorder();
  m_ = tri_.size() / 3;
  alive_triangles_ = m_;
  mark_.assign(n_, 0);
  stats_.triangles_in = tin;
  buildAdjacency();
  classifyVertices();
  buildQuadrics();

  size_t edge_count = edge_.size();
  parallelFor(edge_count, 4096, [&](size_t begin, size_t end) {
    for (size_t e = begin; e < end; ++e)
      if (!(edge_[e].flags & kEdgeFixed)) evaluate(uint32_t(e));
  });
  std::vector<float> keys(edge_count);
  for (size_t e = 0; e < edge_count; ++e) keys[e] = heapKey(uint32_t(e));
  heap_.build(keys);
  return Status::ok();
}

// The working order: vertices along a Morton curve of their positions, triangles by their
// lowest vertex. Scanned meshes often list vertices in scan order, so an edge's neighbours are
// scattered over the arrays and every collapse misses the cache; in curve order a
// neighbourhood is a few cache lines. The result is mapped back to the input order.
void Decimator::reorder() {
  Aabb box = boundingBox(in_.positions);
  Vec3f extent = box.max - box.min;
  float scale = 1023.0f / std::max({extent.x, extent.y, extent.z, 1e-30f});
  auto spread = [](uint32_t x) {  // 10 bits → every third bit
    x = (x | (x << 16)) & 0x030000FF;
    x = (x | (x << 8)) & 0x0300F00F;
    x = (x | (x << 4)) & 0x030C30C3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
  };
  std::vector<uint64_t> keyed(n_);
  for (size_t i = 0; i < n_; ++i) {
    Vec3f q = (in_.positions[i] - box.min) * scale;
    uint32_t code =
        spread(uint32_t(q.x)) | (spread(uint32_t(q.y)) << 1) | (spread(uint32_t(q.z)) << 2);
    keyed[i] = (uint64_t(code) << 32) | i;
  }
  std::sort(keyed.begin(), keyed.end());
  perm_.resize(n_);
  rank_.resize(n_);
  vert_.resize(n_);
  for (size_t i = 0; i < n_; ++i) {
    perm_[i] = uint32_t(keyed[i]);
    rank_[perm_[i]] = uint32_t(i);
    vert_[i].pos = vecCast<double>(in_.positions[perm_[i]]);
  }
  // Triangles (degenerate ones dropped) by counting sort on their lowest vertex.
  size_t tin = in_.indices.size() / 3;
  std::vector<uint32_t> count(n_ + 1, 0);
  std::vector<uint32_t> mapped;
  mapped.reserve(in_.indices.size());
  std::vector<uint32_t> input_of;
  input_of.reserve(tin);
  for (size_t t = 0; t < tin; ++t) {
    const uint32_t* v = &in_.indices[3 * t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // degenerate: dropped
    uint32_t a = rank_[v[0]], b = rank_[v[1]], c = rank_[v[2]];
    mapped.insert(mapped.end(), {a, b, c});
    input_of.push_back(uint32_t(t));
    ++count[std::min({a, b, c}) + 1];
  }
  for (size_t i = 0; i < n_; ++i) count[i + 1] += count[i];
  size_t m = input_of.size();
  tri_.resize(3 * m);
  tri_input_.resize(m);
  for (size_t t = 0; t < m; ++t) {
    const uint32_t* v = &mapped[3 * t];
    uint32_t at = count[std::min({v[0], v[1], v[2]})]++;
    std::copy_n(v, 3, &tri_[3 * at]);
    tri_input_[at] = input_of[t];
  }
  initial_tri_ = tri_;
}

// Vertex → triangle lists by counting sort, then each vertex's edges to higher-numbered
// neighbours from its triangles: O(n + m), no sort of the 3m half-edges.
void Decimator::buildAdjacency() {
  std::vector<uint32_t> count(n_ + 1, 0);
  for (uint32_t v : tri_) ++count[v];
  vtris_.resize(n_);
  uint32_t offset = 0;
  for (size_t v = 0; v < n_; ++v) {
    vtris_[v] = {offset, 0, count[v]};
    offset += count[v];
  }
  tris_.data.resize(offset);
  for (size_t t = 0; t < m_; ++t)
    for (int k = 0; k < 3; ++k) {
      ListRef& l = vtris_[tri_[3 * t + k]];
      tris_.data[l.begin + l.size++] = uint32_t(t);
    }

  // Edges: for vertex a, the distinct neighbours b > a among its triangles' vertices, and how
  // many triangles share ab (3 or more: non-manifold, kept).
  std::vector<uint32_t> edge_tris;
  vflags_.assign(n_, 0);
  std::vector<uint32_t> degree(n_, 0);
  std::vector<uint32_t> nbr;
  std::vector<uint32_t> nbr_count;
  edge_.reserve(m_ * 3 / 2 + 16);
  edge_tris.reserve(m_ * 3 / 2 + 16);
  for (uint32_t a = 0; a < n_; ++a) {
    nbr.clear(), nbr_count.clear();
    const ListRef& l = vtris_[a];
    for (uint32_t i = 0; i < l.size; ++i) {
      const uint32_t* v = &tri_[3 * tris_.data[l.begin + i]];
      for (int k = 0; k < 3; ++k) {
        uint32_t b = v[k];
        if (b <= a) continue;
        auto it = std::find(nbr.begin(), nbr.end(), b);
        if (it == nbr.end()) {
          nbr.push_back(b);
          nbr_count.push_back(1);
        } else {
          ++nbr_count[size_t(it - nbr.begin())];
        }
      }
    }
    for (size_t i = 0; i < nbr.size(); ++i) {
      edge_.push_back({{a, nbr[i]}, 0.0f, 0, 0, {}});
      edge_tris.push_back(nbr_count[i]);
      ++degree[a], ++degree[nbr[i]];
    }
  }
  size_t edge_count = edge_.size();
  vedges_.resize(n_);
  offset = 0;
  for (size_t v = 0; v < n_; ++v) {
    vedges_[v] = {offset, 0, degree[v]};
    offset += degree[v];
  }
  edges_.data.resize(offset);
  for (uint32_t e = 0; e < edge_count; ++e) {
    for (int k = 0; k < 2; ++k) {
      ListRef& l = vedges_[edge_[e].v[k]];
      edges_.data[l.begin + l.size++] = e;
    }
    if (edge_tris[e] == 1)
      vflags_[edge_[e].v[0]] |= kVertexBoundary, vflags_[edge_[e].v[1]] |= kVertexBoundary;
    if (edge_tris[e] >= 3) {
      edge_[e].flags |= kEdgeFixed;
      vflags_[edge_[e].v[0]] |= kVertexLocked, vflags_[edge_[e].v[1]] |= kVertexLocked;
    }
  }
  // Boundary quadrics need each boundary edge's triangle; edge_tris is recounted there.
}

// A vertex is collapsible when its triangles form one fan: their link (the edge opposite the
// vertex in each triangle) is a single cycle (interior) or a single path (boundary). Anything
// else — two fans sharing the vertex, a non-manifold edge — locks the vertex.
void Decimator::classifyVertices() {
  // Each vertex reads only its own fan and writes only its own flags: chunks in parallel.
  parallelFor(n_, 2048, [&](size_t begin, size_t end) {
    std::vector<uint32_t> link;  // (p, q) per triangle: its two vertices other than v
    std::vector<uint8_t> used;
    for (uint32_t v = uint32_t(begin); v < end; ++v) {
      if (vflags_[v] & kVertexLocked) continue;
      const ListRef& l = vtris_[v];
      if (l.size == 0) {
        vflags_[v] |= kVertexDead;
        continue;
      }
      size_t d = l.size;
      link.resize(2 * d);
      used.assign(d, 0);
      for (uint32_t i = 0; i < d; ++i) {
        const uint32_t* t = &tri_[3 * tris_.data[l.begin + i]];
        int k = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
        link[2 * i] = t[(k + 1) % 3];
        link[2 * i + 1] = t[(k + 2) % 3];
      }
      // Walk the fan from triangle 0 both ways across shared link vertices; it is one fan iff
      // the walks reach every triangle. O(d²), d the vertex degree.
      used[0] = 1;
      size_t reached = 1;
      for (int side = 0; side < 2; ++side) {
        uint32_t at = link[side];
        for (;;) {
          size_t next = d;
          for (size_t i = 0; i < d && next == d; ++i)
            if (!used[i] && (link[2 * i] == at || link[2 * i + 1] == at)) next = i;
          if (next == d) break;
          used[next] = 1;
          ++reached;
          at = link[2 * next] == at ? link[2 * next + 1] : link[2 * next];
        }
      }
      if (reached != d) vflags_[v] |= kVertexLocked;
    }
  });
  for (Edge& e : edge_)
    if ((vflags_[e.v[0]] | vflags_[e.v[1]]) & kVertexLocked) e.flags |= kEdgeFixed;
}

void Decimator::buildQuadrics() {
  // Triangle quadrics in parallel, then each vertex sums its own in triangle order (the order
  // a serial pass over the triangles would add them: the same bits on any thread count).
  std::vector<Quadric> face(m_);
  parallelFor(m_, 4096, [&](size_t begin, size_t end) {
    for (size_t t = begin; t < end; ++t) {
      const uint32_t* v = &tri_[3 * t];
      Vec3d n = cross(vert_[v[1]].pos - vert_[v[0]].pos, vert_[v[2]].pos - vert_[v[0]].pos);
      double len = length(n);
      double area = 0.5 * len;
      if (len > 0) n = n / len;
      face[t].addPlane(n, -dot(n, vert_[v[0]].pos), area);
      face[t].weight = area;
    }
  });
  parallelFor(n_, 2048, [&](size_t begin, size_t end) {
    for (size_t v = begin; v < end; ++v) {
      Quadric q;
      const uint32_t* p = tris_.begin(vtris_[v]);
      for (uint32_t i = 0; i < vtris_[v].size; ++i) q += face[p[i]];
      vert_[v].q = q;
    }
  });
  if (opt_.lock_boundary) return;
  // Boundary quadrics: for a boundary edge ab of a triangle with normal n, the plane through
  // ab perpendicular to the triangle, weighted by boundary_weight · |ab|², so the collapsed
  // vertex stays on the boundary line.
  for (size_t e = 0; e < edge_.size(); ++e) {
    uint32_t a = edge_[e].v[0], b = edge_[e].v[1];
    if (!(vflags_[a] & vflags_[b] & kVertexBoundary)) continue;
    uint32_t opposite[2];
    if (edgeTriangles(a, b, opposite, 2) != 1) continue;
    Vec3d ab = vert_[b].pos - vert_[a].pos;
    Vec3d n = normalize(cross(ab, cross(ab, vert_[opposite[0]].pos - vert_[a].pos)));
    double w = opt_.boundary_weight * lengthSquared(ab);
    Quadric q;
    q.addPlane(n, -dot(n, vert_[a].pos), w);
    vert_[a].q += q;
    vert_[b].q += q;
  }
}

int Decimator::edgeTriangles(uint32_t a, uint32_t b, uint32_t* opposite, int max) {
  int found = 0;
  const ListRef& l = vtris_[a];
  const uint32_t* p = tris_.begin(l);
  for (uint32_t i = 0; i < l.size; ++i) {
    const uint32_t* v = &tri_[3 * p[i]];
    if (v[0] == kNone) continue;
    if (v[0] != b && v[1] != b && v[2] != b) continue;
    if (found < max)
      opposite[found] = v[0] != a && v[0] != b ? v[0] : (v[1] != a && v[1] != b ? v[1] : v[2]);
    ++found;
  }
  return found;
}

// The weight and target of edge e: where the merged vertex goes and the mean squared plane
// distance there. A boundary vertex stays put when its partner is interior (moving it would
// move the boundary); with lock_boundary a boundary edge is never collapsed.
void Decimator::evaluate(uint32_t e) {
  uint32_t a = edge_[e].v[0], b = edge_[e].v[1];
  bool ba = vflags_[a] & kVertexBoundary, bb = vflags_[b] & kVertexBoundary;
  Quadric q = sum(vert_[a].q, vert_[b].q);
  Vec3d target;
  uint8_t keep = 0;
  if (ba != bb) {
    keep = ba ? 0 : 1;
    target = keep == 0 ? vert_[a].pos : vert_[b].pos;
  } else if (opt_.placement == Placement::kEndpoint) {
    keep = q.eval(vert_[a].pos) <= q.eval(vert_[b].pos) ? 0 : 1;
    target = keep == 0 ? vert_[a].pos : vert_[b].pos;
  } else if (!solveOptimal(q, vert_[a].pos, vert_[b].pos, target)) {
    target = bestOnSegment(q, vert_[a].pos, vert_[b].pos);
  }
  Edge& edge = edge_[e];
  edge.target = vecCast<float>(target);
  edge.keep = keep;
  edge.cost = float(q.weightKey(vecCast<double>(edge.target)));
}

// The seed's infinite weights and the link condition. `fixed` is set when the refusal cannot
// change with later collapses.
bool Decimator::topologyAllows(uint32_t keep, uint32_t thrown, bool& fixed) {
  fixed = false;
  uint32_t opposite[3];
  int shared = edgeTriangles(keep, thrown, opposite, 3);
  bool bk = vflags_[keep] & kVertexBoundary, bt = vflags_[thrown] & kVertexBoundary;
  if (shared == 0 || shared > 2) {
    fixed = true;
    return false;
  }
  if (shared == 1) {
    if (opt_.lock_boundary) {
      fixed = true;
      return false;
    }
  } else if (bk && bt) {
    return false;  // an interior edge joining two boundary points: collapsing it pinches
  }
  if (!opt_.preserve_topology) return true;
  // Link condition: the common neighbours are exactly the opposite vertices.
  markNeighbours(keep);
  const uint32_t* pt = edges_.begin(vedges_[thrown]);
  int common = 0;
  for (uint32_t i = 0; i < vedges_[thrown].size; ++i) {
    uint32_t x = other(pt[i], thrown);
    if (x == keep || mark_[x] != stamp_) continue;
    bool is_opposite = false;
    for (int s = 0; s < shared; ++s) is_opposite |= opposite[s] == x;
    if (!is_opposite) return false;
    ++common;
  }
  if (common != shared) return false;
  // A boundary edge whose triangle has both other edges on the boundary too is a lone
  // triangle: collapsing it would erase a component.
  if (shared == 1) {
    uint32_t c = opposite[0];
    uint32_t o[2];
    if (edgeTriangles(keep, c, o, 2) == 1 && edgeTriangles(thrown, c, o, 2) == 1) return false;
  } else {
    // Both opposite vertices joined by an edge whose two triangles are (keep, c, d) and
    // (thrown, c, d): a tetrahedron; the collapse would leave two coincident triangles.
    uint32_t c = opposite[0], d = opposite[1];
    uint32_t o[2];
    if (findEdge(c, d) != kNone && edgeTriangles(c, d, o, 2) == 2 &&
        ((o[0] == keep && o[1] == thrown) || (o[0] == thrown && o[1] == keep)))
      return false;
  }
  return true;
}

// The look-ahead: every triangle that moves (around keep or thrown, not on the edge) keeps its
// normal within max_normal_angle of the normal it has now and does not become degenerate.
bool Decimator::foldFree(uint32_t keep, uint32_t thrown, const Vec3d& target) {
  for (uint32_t moving : {keep, thrown}) {
    uint32_t fixed_partner = moving == keep ? thrown : keep;
    const uint32_t* p = tris_.begin(vtris_[moving]);
    for (uint32_t i = 0; i < vtris_[moving].size; ++i) {
      const uint32_t* v = &tri_[3 * p[i]];
      if (v[0] == kNone) continue;
      if (v[0] == fixed_partner || v[1] == fixed_partner || v[2] == fixed_partner) continue;
      Vec3d q[3] = {vert_[v[0]].pos, vert_[v[1]].pos, vert_[v[2]].pos};
      Vec3d before = cross(q[1] - q[0], q[2] - q[0]);
      for (int k = 0; k < 3; ++k)
        if (v[k] == moving) q[k] = target;
      Vec3d after = cross(q[1] - q[0], q[2] - q[0]);
      double lb = lengthSquared(before), la = lengthSquared(after);
      if (lb == 0) continue;  // degenerate already: it has no normal to keep
      if (!(la > 1e-12 * lb)) return false;
      if (dot(before, after) < cos_max_angle_ * std::sqrt(la * lb)) return false;
    }
  }
  return true;
}

void Decimator::run() {
  size_t target = opt_.target_triangles;
  while (!heap_.empty() && alive_triangles_ > target) {
    uint32_t e = heap_.top();
    if (heap_.topKey() == kBlockedKey) break;
    // The next root is one of the root's children (or comes from below them): start fetching
    // their records while this edge is handled. The heap top is a random edge of the mesh, so
    // its record is a cache miss otherwise.
    for (size_t c = 1; c <= 2 && c < heap_.size(); ++c) {
      const Edge& next = edge_[heap_.idAt(c)];
      __builtin_prefetch(&next);
      __builtin_prefetch(&vert_[next.v[0]]);
      __builtin_prefetch(&vert_[next.v[1]]);
    }
    if (edge_[e].flags & kEdgeStale) {
      edge_[e].flags &= uint8_t(~kEdgeStale);
      evaluate(e);
      if (edge_[e].cost > heap_.topKey()) {
        heap_.update(e, edge_[e].cost);
        ++stats_.heap_updates;
        continue;
      }
    }
    uint32_t keep = edge_[e].v[edge_[e].keep], thrown = edge_[e].v[1 - edge_[e].keep];
    double error = collapseError(e);
    if (error > opt_.max_error) {
      block(e, false);
      continue;
    }
    bool fixed = false;
    if (!topologyAllows(keep, thrown, fixed)) {
      ++stats_.rejected_topology;
      block(e, fixed);
      continue;
    }
    if (!foldFree(keep, thrown, vecCast<double>(edge_[e].target))) {
      ++stats_.rejected_fold;
      block(e, false);
      continue;
    }
    stats_.max_error = std::max(stats_.max_error, error);
    collapse(e);
  }
}

// EdgeCollapse(VKeep, VThrow) of the seed, then the weights of every edge around VKeep.
void Decimator::collapse(uint32_t e) {
  uint32_t keep = edge_[e].v[edge_[e].keep], thrown = edge_[e].v[1 - edge_[e].keep];
  Vec3d target = vecCast<double>(edge_[e].target);
  bool logging = opt_.record_collapses;
  if (logging)
    log_.push_back({keep, thrown, uint32_t(log_deleted_.size()), uint32_t(log_modified_.size()),
                    vert_[keep].pos, target, float(collapseError(e))});

  // Triangles: those on the edge die, the others of VThrow now use VKeep.
  ListRef& lt = vtris_[thrown];
  for (uint32_t i = 0; i < lt.size; ++i) {
    uint32_t t = tris_.data[lt.begin + i];
    uint32_t* v = &tri_[3 * t];
    if (v[0] == kNone) continue;
    int at = v[0] == thrown ? 0 : (v[1] == thrown ? 1 : 2);
    if (v[0] == keep || v[1] == keep || v[2] == keep) {
      v[0] = kNone;
      --alive_triangles_;
      if (logging) log_deleted_.push_back(t);
    } else {
      v[at] = keep;
      tris_.push(vtris_[keep], t);
      if (logging) log_modified_.push_back(3 * t + uint32_t(at));
    }
  }
  lt.size = 0;
  // Drop dead triangles from VKeep's list (the ones just deleted are there too).
  {
    ListRef& lk = vtris_[keep];
    uint32_t* p = tris_.begin(lk);
    uint32_t w = 0;
    for (uint32_t i = 0; i < lk.size; ++i)
      if (tri_[3 * p[i]] != kNone) p[w++] = p[i];
    lk.size = w;
  }

  // Edges: VThrow's edges move to VKeep, or merge into the edge VKeep already has to the same
  // neighbour (the seed's "weak" insert); the collapsed edge goes.
  markNeighbours(keep);
  ListRef& le = vedges_[thrown];
  for (uint32_t i = 0; i < le.size; ++i) {
    uint32_t f = edges_.data[le.begin + i];
    if (f == e) continue;
    uint32_t x = other(f, thrown);
    if (mark_[x] == stamp_) {
      edge_[f].flags |= kEdgeDead;
      heap_.remove(f);
      edges_.erase(vedges_[x], f);
    } else {
      edge_[f].v[edge_[f].v[0] == thrown ? 0 : 1] = keep;
      edges_.push(vedges_[keep], f);
    }
  }
  le.size = 0;
  edge_[e].flags |= kEdgeDead;
  heap_.remove(e);
  edges_.erase(vedges_[keep], e);

  vert_[keep].pos = target;
  vert_[keep].q += vert_[thrown].q;
  vflags_[keep] |= vflags_[thrown] & kVertexBoundary;
  vflags_[thrown] |= kVertexDead;
  ++stats_.collapses;

  // New weights around VKeep; and the edges around its neighbours, whose triangles moved, get
  // another chance if they were refused.
  ListRef& lk = vedges_[keep];
  for (uint32_t i = 0; i < lk.size; ++i) {
    uint32_t f = edges_.data[lk.begin + i];
    Edge& edge = edge_[f];
    if (edge.flags & kEdgeFixed) continue;
    bool was_blocked = edge.flags & kEdgeBlocked;
    edge.flags &= uint8_t(~kEdgeBlocked);
    edge.flags |= kEdgeStale;  // recomputed when it reaches the root (see decimate.h)
    if (!was_blocked) continue;
    heap_.update(f, heapKey(f));
    ++stats_.heap_updates;
  }
  vflags_[keep] &= uint8_t(~kVertexHasBlocked);
  for (uint32_t i = 0; i < lk.size; ++i) {
    uint32_t x = other(edges_.data[lk.begin + i], keep);
    if (!(vflags_[x] & kVertexHasBlocked)) continue;
    vflags_[x] &= uint8_t(~kVertexHasBlocked);
    const ListRef& lx = vedges_[x];
    for (uint32_t j = 0; j < lx.size; ++j) {
      uint32_t f = edges_.data[lx.begin + j];
      if (!(edge_[f].flags & kEdgeBlocked)) continue;
      edge_[f].flags &= uint8_t(~kEdgeBlocked);
      heap_.update(f, heapKey(f));
      ++stats_.heap_updates;
    }
  }
}

DecimateResult Decimator::finish() {
  DecimateResult result;
  stats_.vertices_in = n_;
  // Output: the live triangles in input order over the live vertices in the order they first
  // appear there.
  std::vector<uint32_t> internal_of(in_.indices.size() / 3, kNone);  // input → working triangle
  for (size_t t = 0; t < m_; ++t) internal_of[tri_input_[t]] = uint32_t(t);
  std::vector<uint32_t> remap(n_, kNone);
  TriangleMesh& out = result.mesh;
  for (uint32_t t : internal_of) {
    if (t == kNone || tri_[3 * t] == kNone) continue;
    const uint32_t* v = &tri_[3 * t];
    for (int k = 0; k < 3; ++k) {
      if (remap[v[k]] == kNone) {
        remap[v[k]] = uint32_t(out.positions.size());
        out.positions.push_back(vecCast<float>(vert_[v[k]].pos));
      }
      out.indices.push_back(remap[v[k]]);
    }
  }
  stats_.triangles_out = out.triangleCount();
  stats_.vertices_out = out.positions.size();
  result.stats = stats_;
  if (!opt_.record_collapses) return result;

  // The CollapseSequence (seed 002 §19 "Dynamic change in LOD"): triangles ordered live ones
  // first (in input order), then those deleted by the last collapse, …, by the first; vertices
  // the same way by the collapse that threw them. Every level is then a prefix of both arrays.
  CollapseSequence& seq = result.sequence;
  size_t collapses = log_.size();
  std::vector<uint32_t> tri_order;  // sequence position → working triangle
  tri_order.reserve(m_);
  for (uint32_t t : internal_of)
    if (t != kNone && tri_[3 * t] != kNone) tri_order.push_back(t);
  for (size_t c = collapses; c-- > 0;) {
    uint32_t end = c + 1 < collapses ? log_[c + 1].deleted_begin : uint32_t(log_deleted_.size());
    for (uint32_t i = log_[c].deleted_begin; i < end; ++i) tri_order.push_back(log_deleted_[i]);
  }
  std::vector<uint32_t> tri_new(m_, kNone);
  for (size_t i = 0; i < tri_order.size(); ++i) tri_new[tri_order[i]] = uint32_t(i);

  // Vertices referenced by some triangle: live ones first (input order), then thrown ones.
  std::vector<uint32_t> vert_new(n_, kNone);
  std::vector<uint8_t> thrown(n_, 0);
  for (const LoggedCollapse& c : log_) thrown[c.thrown] = 1;
  for (size_t i = 0; i < n_; ++i) {
    uint32_t v = rank_[i];
    if (vtris_[v].cap > 0 && !thrown[v]) {  // cap > 0: referenced by some triangle
      vert_new[v] = uint32_t(seq.vertex_order.size());
      seq.vertex_order.push_back(uint32_t(i));
    }
  }
  for (size_t c = collapses; c-- > 0;) {
    vert_new[log_[c].thrown] = uint32_t(seq.vertex_order.size());
    seq.vertex_order.push_back(perm_[log_[c].thrown]);
  }
  for (uint32_t v : seq.vertex_order) seq.positions.push_back(in_.positions[v]);
  seq.indices.resize(3 * m_);
  for (size_t i = 0; i < tri_order.size(); ++i)
    for (int k = 0; k < 3; ++k)
      seq.indices[3 * i + k] = vert_new[initial_tri_[3 * tri_order[i] + k]];
  seq.normals.resize(seq.positions.size());
  computeTriangleVertexNormals(seq.positions, seq.indices, NormalWeighting::kAngle, seq.normals);

  uint32_t vertex_count = uint32_t(seq.vertex_order.size());
  uint32_t triangle_count = uint32_t(m_);
  float running_error = 0;
  for (size_t c = 0; c < collapses; ++c) {
    const LoggedCollapse& lc = log_[c];
    uint32_t del_end =
        c + 1 < collapses ? log_[c + 1].deleted_begin : uint32_t(log_deleted_.size());
    uint32_t mod_end =
        c + 1 < collapses ? log_[c + 1].modified_begin : uint32_t(log_modified_.size());
    CollapseRecord r;
    r.keep = vert_new[lc.keep];
    r.thrown = vert_new[lc.thrown];
    r.vertex_count = --vertex_count;
    triangle_count -= del_end - lc.deleted_begin;
    r.triangle_count = triangle_count;
    r.slot_begin = uint32_t(seq.index_slots.size());
    for (uint32_t i = lc.modified_begin; i < mod_end; ++i) {
      uint32_t slot = log_modified_[i];
      seq.index_slots.push_back(3 * tri_new[slot / 3] + slot % 3);
    }
    r.slot_count = uint32_t(seq.index_slots.size()) - r.slot_begin;
    r.keep_before = vecCast<float>(lc.before);
    r.keep_after = vecCast<float>(lc.after);
    running_error = std::max(running_error, lc.error);
    r.error = running_error;
    seq.records.push_back(r);
  }
  return result;
}

}  // namespace

// The error bound as a measured Hausdorff distance. The quadric error is a mean squared
// distance to planes: it orders collapses well but is not a bound (on armadillo the Hausdorff
// distance of the result is 2.5–3× the largest collapse error). So the decimation runs with
// the quadric threshold as a first stop, recording its collapses, and the longest prefix of
// that sequence whose measured distance to the input is within the bound is kept: bisection on
// the collapse count with a cheap measure (the vertices of both meshes), then a sampled one and
// the full one (mesh_distance.h's default density) on the candidate, stepping down by bisection
// again while they fail. The distance grows with the collapse count in practice
// but not strictly, so the prefix found is within the bound, not always the longest such.
namespace {

Expected<DecimateResult> boundByHausdorff(const TriangleMesh& mesh, DecimateResult result,
                                          const DecimateOptions& options) {
  auto seq = std::make_shared<CollapseSequence>(std::move(result.sequence));
  ClodMesh lod(seq);
  // Three measures, cheapest first: every vertex both ways (a lower estimate of the distance),
  // samples every 1% of the diagonal, and the full 0.2% one the bound is stated in.
  MeshDistanceOptions vertices, medium, full;
  vertices.sample_triangles = false;
  medium.relative_spacing = 0.01;
  Status failure;
  auto measure = [&](size_t k, const MeshDistanceOptions& how) {
    lod.setCollapses(k);
    auto d = meshDistance(mesh, lod.toMesh(), how);
    if (!d) failure = d.status();
    return d ? d->hausdorff : std::numeric_limits<double>::infinity();
  };
  // A k in [0, hi] whose `how` measure is ≤ limit, within 1% of the largest such (the last
  // percent of collapses is not worth seven more measures); k = 0 always qualifies.
  auto search = [&](size_t hi, double limit, const MeshDistanceOptions& how) {
    size_t lo = 0;
    if (hi > 0 && measure(hi, how) <= limit) return hi;
    while (hi - lo > std::max<size_t>(1, hi / 100) && failure.isOk()) {
      size_t mid = lo + (hi - lo + 1) / 2;
      if (measure(mid, how) <= limit)
        lo = mid;
      else
        hi = mid;
    }
    return lo;
  };
  // A cheaper measure misses maxima inside triangles; when the finer one then fails at k, the
  // cheaper one's limit is scaled by how much it fell short and the search repeats below k.
  double vertex_limit = options.max_error, medium_limit = options.max_error;
  auto verify = [&](size_t k, const MeshDistanceOptions& check, const MeshDistanceOptions& cheap,
                    double& limit) {
    for (int attempt = 0; k > 0 && failure.isOk(); ++attempt) {
      double fine = measure(k, check);
      if (fine <= options.max_error) break;
      double coarse = measure(k, cheap);
      limit = std::min(limit * 0.9, limit * coarse / fine);
      k = attempt < 8 ? search(k - 1, limit, cheap) : 0;
    }
    return k;
  };
  size_t k = search(lod.maxCollapses(), vertex_limit, vertices);
  k = verify(k, medium, vertices, vertex_limit);
  k = verify(k, full, medium, medium_limit);
  if (!failure.isOk()) return failure.withContext("decimate: measuring the error bound");
  lod.setCollapses(k);
  result.mesh = lod.toMesh();
  DecimateStats& st = result.stats;
  st.collapses = k;
  st.triangles_out = result.mesh.triangleCount();
  st.vertices_out = result.mesh.positions.size();
  st.max_error = k == 0 ? 0.0 : double(seq->records[k - 1].error);
  if (options.record_collapses) {
    seq->records.resize(k);
    result.sequence = std::move(*seq);
  }
  return result;
}

}  // namespace

Expected<DecimateResult> decimate(const TriangleMesh& mesh, const DecimateOptions& options) {
  if (!(options.max_normal_angle > 0 && options.max_normal_angle <= 180))
    return Status::errorf("decimate: max_normal_angle {} is not in (0, 180] degrees",
                          options.max_normal_angle);
  if (!(options.max_error >= 0))
    return Status::errorf("decimate: max_error {} is not ≥ 0", options.max_error);
  if (!(options.boundary_weight >= 0 && std::isfinite(options.boundary_weight)))
    return Status::errorf("decimate: boundary_weight {} is not a finite value ≥ 0",
                          options.boundary_weight);
  bool bound = std::isfinite(options.max_error) && options.hausdorff_bound;
  DecimateOptions run_options = options;
  if (bound) run_options.record_collapses = true;
  Decimator d(mesh, run_options);
  if (Status s = d.init(); !s) return s;
  d.run();
  DecimateResult result = d.finish();
  if (!bound) return result;
  return boundByHausdorff(mesh, std::move(result), options);
}

}  // namespace tessera

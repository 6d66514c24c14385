// Line mesh decimation — seed 002 §18 (the heap algorithm with HeapRecord {V, H, W, L, R},
// "Dynamic change in LOD", "Vertex Reordering") and the polyline text format; see polyline.h for
// the rules and the layout of the result.
#include "tessera/lod/polyline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_set>
#include <utility>

#include "tessera/geometry/distance.h"
#include "tessera/mesh/io/detail/text_cursor.h"
#include "tessera/mesh/io/mesh_io.h"

namespace tessera {
namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The seed's HeapRecord, with indices in place of its L and R pointers, plus the ids of the two
// edges that join the vertex to them (needed to tell which edge survives a removal). Only
// vertices of degree 2 have one in the heap; the rest keep heap = kNone and weight = ∞.
struct HeapRecord {
  uint32_t heap = kNone;                 // H: position in the heap array
  double weight = kInfinity;             // W
  uint32_t left = kNone, right = kNone;  // L, R: neighbour vertices
  uint32_t left_edge = kNone, right_edge = kNone;
};

// A binary min-heap of vertex indices ordered by (weight, index), each vertex knowing its own
// heap position (HeapRecord::heap), so that a weight change is one O(log N) sift from where the
// vertex sits rather than an O(N) search for it. Ties go to the smaller index: the order is total
// and the result does not depend on how the heap happened to be built.
class VertexHeap {
 public:
  explicit VertexHeap(std::vector<HeapRecord>& records) : rec_(records) {}

  // O(N): Floyd's bottom-up heapify of all vertices with a record in the heap.
  void build(std::vector<uint32_t> vertices) {
    heap_ = std::move(vertices);
    for (size_t i = 0; i < heap_.size(); ++i) rec_[heap_[i]].heap = uint32_t(i);
    for (size_t i = heap_.size() / 2; i-- > 0;) siftDown(i);
  }
  bool empty() const { return heap_.empty(); }
  uint32_t top() const { return heap_[0]; }
  void pop() {
    const uint32_t v = heap_[0];
    rec_[v].heap = kNone;
    const uint32_t last = heap_.back();
    heap_.pop_back();
    if (heap_.empty()) return;
    heap_[0] = last;
    rec_[last].heap = 0;
    siftDown(0);
  }
  // O(log N): restores the order after rec_[v].weight changed, up or down.
  void update(uint32_t v) {
    const size_t i = rec_[v].heap;
    TESSERA_ASSERT(i < heap_.size(), "the vertex is not in the heap");
    siftUp(i);
    siftDown(rec_[v].heap);
  }

 private:
  bool less(uint32_t a, uint32_t b) const {
    const double wa = rec_[a].weight, wb = rec_[b].weight;
    return wa < wb || (wa == wb && a < b);
  }
  void place(size_t i, uint32_t v) {
    heap_[i] = v;
    rec_[v].heap = uint32_t(i);
  }
  void siftUp(size_t i) {
    const uint32_t v = heap_[i];
    while (i > 0) {
      const size_t parent = (i - 1) / 2;
      if (!less(v, heap_[parent])) break;
      place(i, heap_[parent]);
      i = parent;
    }
    place(i, v);
  }
  void siftDown(size_t i) {
    const uint32_t v = heap_[i];
    const size_t n = heap_.size();
    for (;;) {
      size_t child = 2 * i + 1;
      if (child >= n) break;
      if (child + 1 < n && less(heap_[child + 1], heap_[child])) ++child;
      if (!less(heap_[child], v)) break;
      place(i, heap_[child]);
      i = child;
    }
    place(i, v);
  }

  std::vector<HeapRecord>& rec_;
  std::vector<uint32_t> heap_;
};

uint64_t edgeKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
}

// One step of the reduction, in the input numbering.
struct Removal {
  uint32_t vertex;
  uint32_t survivor;       // the edge redirected from `vertex` to `neighbour`
  uint32_t survivor_slot;  // 0 or 1: which end of it held `vertex`
  uint32_t neighbour;
  uint32_t dying;  // the edge that disappears
  double weight;
};

Status checkLineMesh(std::span<const Vec3d> points, std::span<const LineEdge> edges) {
  if (points.size() >= kNone)
    return Status::errorf("line mesh: {} points is too many", points.size());
  if (edges.size() >= kNone) return Status::errorf("line mesh: {} edges is too many", edges.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3d& p = points[i];
    if (!isFinite(p))
      return Status::errorf("line mesh: point {} is not finite ({}, {}, {})", i, p.x, p.y, p.z);
  }
  std::vector<std::pair<uint64_t, uint32_t>> keys(edges.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges[e];
    if (a >= points.size() || b >= points.size())
      return Status::errorf(
          "line mesh: edge {} ({}, {}) has an index out of range (there are {} "
          "points)",
          e, a, b, points.size());
    if (a == b) return Status::errorf("line mesh: edge {} joins vertex {} to itself", e, a);
    keys[e] = {edgeKey(a, b), uint32_t(e)};
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first) {
      const LineEdge& e = edges[keys[i].second];
      return Status::errorf("line mesh: edges {} and {} both join vertices {} and {}",
                            keys[i - 1].second, keys[i].second, e[0], e[1]);
    }
  return Status::ok();
}

}  // namespace

// d(X, ⟨P, N⟩) by the segment–segment query with X as a zero-length segment (an exact clamped
// projection), then divided by |N − P|. The segment is oriented from the lexicographically
// smaller end, so the weight is the same bits whichever neighbour a caller calls "previous" (the
// heap and the brute-force reference meet a vertex's neighbours in different orders). A weight
// that overflows, or that non-finite differences of huge coordinates would make NaN, is clamped
// to DBL_MAX so the heap order stays total.
double polylineVertexWeight(const Vec3d& prev, const Vec3d& x, const Vec3d& next) {
  const bool swap = std::tie(next.x, next.y, next.z) < std::tie(prev.x, prev.y, prev.z);
  const Segmentd segment = swap ? Segmentd{next, prev} : Segmentd{prev, next};
  const double d = distance(Segmentd{x, x}, segment).distance;
  const double len = length(next - prev);
  constexpr double kMax = std::numeric_limits<double>::max();
  if (!(len > 0)) return d == 0 ? 0.0 : kMax;
  const double w = d / len;
  return w <= kMax ? w : kMax;
}

Expected<LineMeshReduction> reduceLineMesh(std::span<const Vec3d> points,
                                           std::span<const LineEdge> edges) {
  TESSERA_TRY(checkLineMesh(points, edges));
  const uint32_t n = uint32_t(points.size());
  const uint32_t m = uint32_t(edges.size());

  std::vector<uint32_t> degree(n, 0);
  for (const LineEdge& e : edges) {
    ++degree[e[0]];
    ++degree[e[1]];
  }
  std::vector<HeapRecord> rec(n);
  for (uint32_t e = 0; e < m; ++e) {
    for (int s = 0; s < 2; ++s) {
      const uint32_t v = edges[e][s], other = edges[e][1 - s];
      if (degree[v] != 2) continue;
      HeapRecord& r = rec[v];
      if (r.left == kNone) {
        r.left = other;
        r.left_edge = e;
      } else {
        r.right = other;
        r.right_edge = e;
      }
    }
  }
  // Edges between two non-candidates, the only adjacency the records cannot answer. They never
  // disappear (an edge dies only with a removed endpoint), so the set only grows.
  std::unordered_set<uint64_t> fixed_edges;
  for (const LineEdge& e : edges)
    if (degree[e[0]] != 2 && degree[e[1]] != 2) fixed_edges.insert(edgeKey(e[0], e[1]));
  auto joined = [&](uint32_t a, uint32_t b) {
    if (degree[a] == 2) return rec[a].left == b || rec[a].right == b;
    if (degree[b] == 2) return rec[b].left == a || rec[b].right == a;
    return fixed_edges.count(edgeKey(a, b)) != 0;
  };
  auto weightOf = [&](uint32_t v) {
    return polylineVertexWeight(points[rec[v].left], points[v], points[rec[v].right]);
  };

  std::vector<uint32_t> candidates;
  for (uint32_t v = 0; v < n; ++v)
    if (degree[v] == 2) {
      rec[v].weight = weightOf(v);
      candidates.push_back(v);
    }
  VertexHeap heap(rec);
  heap.build(std::move(candidates));

  std::vector<LineEdge> current(edges.begin(), edges.end());
  std::vector<Removal> removals;
  while (!heap.empty()) {
    const uint32_t v = heap.top();
    HeapRecord& r = rec[v];
    if (r.weight == kInfinity) break;  // everything left is blocked
    const uint32_t a = r.left, b = r.right;
    TESSERA_ASSERT(a != b, "a vertex has the same neighbour on both sides");
    if (joined(a, b)) {
      // Removing v would double the edge a–b. Blocked until a neighbour of v changes.
      r.weight = kInfinity;
      heap.update(v);
      continue;
    }
    heap.pop();
    // The edge with the smaller id survives, redirected from v to the far neighbour.
    const bool keep_left = r.left_edge < r.right_edge;
    const uint32_t survivor = keep_left ? r.left_edge : r.right_edge;
    const uint32_t dying = keep_left ? r.right_edge : r.left_edge;
    const uint32_t far = keep_left ? b : a;
    const uint32_t slot = current[survivor][0] == v ? 0 : 1;
    TESSERA_ASSERT(current[survivor][slot] == v, "the surviving edge does not hold the vertex");
    current[survivor][slot] = far;
    removals.push_back({v, survivor, slot, far, dying, r.weight});

    // a's link to v becomes a link to b through the surviving edge, and the other way round.
    auto relink = [&](uint32_t u, uint32_t to) {
      if (degree[u] != 2) return;
      HeapRecord& ru = rec[u];
      if (ru.left == v) {
        ru.left = to;
        ru.left_edge = survivor;
      } else {
        TESSERA_ASSERT(ru.right == v, "the removed vertex is not a neighbour");
        ru.right = to;
        ru.right_edge = survivor;
      }
      ru.weight = weightOf(u);
      heap.update(u);
    };
    relink(a, b);
    relink(b, a);
    if (degree[a] != 2 && degree[b] != 2) fixed_edges.insert(edgeKey(a, b));
  }

  // Vertex reordering: never-removed vertices first (input order), removal j at n − 1 − j.
  const uint32_t k = uint32_t(removals.size());
  std::vector<uint32_t> new_index(n, kNone);
  for (uint32_t j = 0; j < k; ++j) new_index[removals[j].vertex] = n - 1 - j;
  uint32_t next = 0;
  for (uint32_t v = 0; v < n; ++v)
    if (new_index[v] == kNone) new_index[v] = next++;
  TESSERA_ASSERT(next == n - k, "kept + removed != vertex count");

  // Edge pairs: the edge removal j kills at pair m − 1 − j; surviving edges first, in id order.
  std::vector<uint32_t> pair_of(m, kNone);
  for (uint32_t j = 0; j < k; ++j) pair_of[removals[j].dying] = m - 1 - j;
  next = 0;
  for (uint32_t e = 0; e < m; ++e)
    if (pair_of[e] == kNone) pair_of[e] = next++;

  LineMeshReduction out;
  out.positions.resize(n);
  out.original_index.resize(n);
  for (uint32_t v = 0; v < n; ++v) {
    out.positions[new_index[v]] = points[v];
    out.original_index[new_index[v]] = v;
  }
  out.edges.resize(2 * size_t(m));
  for (uint32_t e = 0; e < m; ++e)
    for (int s = 0; s < 2; ++s) out.edges[2 * size_t(pair_of[e]) + s] = new_index[edges[e][s]];
  out.collapses.resize(k);
  for (uint32_t j = 0; j < k; ++j) {
    const Removal& rm = removals[j];
    out.collapses[j] = {2 * pair_of[rm.survivor] + rm.survivor_slot, new_index[rm.neighbour],
                        rm.weight};
  }
  return out;
}

Expected<LineMeshReduction> reducePolyline(std::span<const Vec3d> points, bool closed) {
  if (closed && points.size() < 3)
    return Status::errorf("closed polyline: {} points; it needs at least 3", points.size());
  if (points.size() >= kNone)
    return Status::errorf("polyline: {} points is too many", points.size());
  const uint32_t n = uint32_t(points.size());
  std::vector<LineEdge> edges;
  edges.reserve(n);
  for (uint32_t i = 0; i + 1 < n; ++i) edges.push_back({i, i + 1});
  if (closed) edges.push_back({n - 1, 0});
  return reduceLineMesh(points, edges);
}

Expected<LineMeshReduction> reducePolyline(std::span<const Vec2d> points, bool closed) {
  std::vector<Vec3d> lifted(points.size());
  for (size_t i = 0; i < points.size(); ++i) lifted[i] = {points[i].x, points[i].y, 0.0};
  return reducePolyline(lifted, closed);
}

std::vector<uint32_t> keptVertices(const LineMeshReduction& reduction, size_t vertex_count) {
  vertex_count = std::clamp(vertex_count, reduction.minVertexCount(), reduction.vertexCount());
  std::vector<uint32_t> kept(reduction.original_index.begin(),
                             reduction.original_index.begin() + vertex_count);
  std::sort(kept.begin(), kept.end());
  return kept;
}

DynamicLineMesh::DynamicLineMesh(const LineMeshReduction& reduction)
    : reduction_(&reduction), edges_(reduction.edges), vertex_count_(reduction.vertexCount()) {}

// Level K → K − 1 removes vertex K − 1 with collapse n − K: its pair, the last active one,
// drops out by the count alone; the surviving edge's slot takes the neighbour.
bool DynamicLineMesh::decrease() {
  if (vertex_count_ == reduction_->minVertexCount()) return false;
  const LineCollapse& c = reduction_->collapses[reduction_->vertexCount() - vertex_count_];
  TESSERA_ASSERT(edges_[c.slot] == vertex_count_ - 1, "the collapse slot does not hold the vertex");
  edges_[c.slot] = c.neighbour;
  --vertex_count_;
  return true;
}

// Level K → K + 1 restores vertex K, undoing collapse n − K − 1.
bool DynamicLineMesh::increase() {
  if (vertex_count_ == reduction_->vertexCount()) return false;
  const LineCollapse& c = reduction_->collapses[reduction_->vertexCount() - vertex_count_ - 1];
  edges_[c.slot] = uint32_t(vertex_count_);
  ++vertex_count_;
  return true;
}

void DynamicLineMesh::setVertexCount(size_t vertex_count) {
  vertex_count = std::clamp(vertex_count, reduction_->minVertexCount(), reduction_->vertexCount());
  while (vertex_count_ > vertex_count) decrease();
  while (vertex_count_ < vertex_count) increase();
}

// ---------------------------------------------------------------------------------------------
// Polyline text.

namespace {

bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// Splits a line (comment already cut) into at most `max` tokens; returns how many there are in
// all, so "too many" can be reported without storing them.
size_t splitTokens(std::string_view line, std::string_view* tokens, size_t max) {
  size_t count = 0, i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlank(line[i])) ++i;
    if (i == line.size()) break;
    const size_t b = i;
    while (i < line.size() && !isBlank(line[i])) ++i;
    if (count < max) tokens[count] = line.substr(b, i - b);
    ++count;
  }
  return count;
}

}  // namespace

Expected<PolylineText> parsePolylineText(std::span<const uint8_t> data, const std::string& name) {
  using io::detail::equalsNoCase;
  using io::detail::quoteToken;
  using io::detail::TextCursor;
  TextCursor cursor(data, name);
  PolylineText out;
  bool any_content = false;  // a keyword or a point seen
  size_t first_point_line = 0;
  while (!cursor.atEnd()) {
    const size_t line = cursor.line();
    std::string_view text = cursor.readLine();
    if (const size_t hash = text.find('#'); hash != std::string_view::npos)
      text = text.substr(0, hash);
    std::string_view tok[4];
    const size_t count = splitTokens(text, tok, 4);
    if (count == 0) continue;
    const bool is_closed = equalsNoCase(tok[0], "closed");
    if (is_closed || equalsNoCase(tok[0], "open")) {
      if (any_content)
        return Status::errorf("{}:{}: {} must be the first line, before any point", name, line,
                              quoteToken(tok[0]));
      if (count > 1)
        return Status::errorf("{}:{}: unexpected {} after {}", name, line, quoteToken(tok[1]),
                              quoteToken(tok[0]));
      out.closed = is_closed;
      any_content = true;
      continue;
    }
    if (count != 2 && count != 3) {
      if (count == 1 && !TextCursor::parseNumber<double>(tok[0]) && !any_content)
        return Status::errorf("{}:{}: {} is neither a point nor 'open' or 'closed'", name, line,
                              quoteToken(tok[0]));
      return Status::errorf(
          "{}:{}: a point has 2 or 3 coordinates (\"x y\" or \"x y z\"), this "
          "line has {} fields",
          name, line, count);
    }
    if (first_point_line == 0) {
      first_point_line = line;
      out.dimension = int(count);
    } else if (int(count) != out.dimension) {
      return Status::errorf("{}:{}: {} coordinates, but the first point (line {}) has {}", name,
                            line, count, first_point_line, out.dimension);
    }
    Vec3d p{0, 0, 0};
    for (size_t i = 0; i < count; ++i) {
      const std::optional<double> v = TextCursor::parseNumber<double>(tok[i]);
      if (!v) return Status::errorf("{}:{}: {} is not a number", name, line, quoteToken(tok[i]));
      if (!std::isfinite(*v))
        return Status::errorf("{}:{}: coordinate {} is {} (not finite)", name, line, "xyz"[i],
                              quoteToken(tok[i]));
      p[int(i)] = *v;
    }
    if (out.points.size() + 1 >= kNone)
      return Status::errorf("{}:{}: more than {} points", name, line, kNone - 1);
    out.points.push_back(p);
    any_content = true;
  }
  const size_t need = out.closed ? 3 : 2;
  if (out.points.size() < need)
    return Status::errorf("{}: {} point{}; {} polyline needs at least {}", name, out.points.size(),
                          out.points.size() == 1 ? "" : "s", out.closed ? "a closed" : "an open",
                          need);
  return out;
}

Expected<PolylineText> readPolylineFile(const std::string& path) {
  auto bytes = io::readFileBytes(path);
  if (!bytes) return bytes.status();
  return parsePolylineText(*bytes, path);
}

std::string writePolylineText(const PolylineText& polyline) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", polyline.closed ? "closed" : "open");
  for (const Vec3d& p : polyline.points) {
    if (polyline.dimension == 3)
      fmt::format_to(std::back_inserter(out), "{} {} {}\n", p.x, p.y, p.z);
    else
      fmt::format_to(std::back_inserter(out), "{} {}\n", p.x, p.y);
  }
  return fmt::to_string(out);
}

Expected<PolylineReductionResult> reducePolylineText(const PolylineText& polyline, size_t keep) {
  const size_t need = polyline.closed ? 3 : 2;
  if (keep < need)
    return Status::errorf("keep {}: {} polyline keeps at least {} points", keep,
                          polyline.closed ? "a closed" : "an open", need);
  auto reduction = reducePolyline(polyline.points, polyline.closed);
  if (!reduction) return reduction.status();
  PolylineReductionResult result;
  result.input_points = polyline.points.size();
  result.kept = keptVertices(*reduction, keep);
  result.polyline.closed = polyline.closed;
  result.polyline.dimension = polyline.dimension;
  result.polyline.points.reserve(result.kept.size());
  for (uint32_t i : result.kept) result.polyline.points.push_back(polyline.points[i]);
  return result;
}

Expected<PolylineReductionResult> reducePolylineFile(const std::string& path, size_t keep) {
  auto polyline = readPolylineFile(path);
  if (!polyline) return polyline.status();
  auto result = reducePolylineText(*polyline, keep);
  if (!result) return result.status().withContext(path);
  return result;
}

}  // namespace tessera

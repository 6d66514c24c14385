// Tests for line mesh decimation — seed 002 §18: a hand-computed open polyline (removal order,
// weights, the reordered vertex and edge arrays), the heap algorithm against the seed's O(N²)
// "simple algorithm" on random open and closed polylines and random line meshes with junctions
// and cycles, dynamic LOD (a level reached from above and from below is the same array, and its
// edge set is the direct reduction's), and the polyline text reader's happy and error paths.
#include "tessera/lod/polyline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>

namespace tessera {
namespace {

using EdgeSet = std::set<std::pair<uint32_t, uint32_t>>;

std::pair<uint32_t, uint32_t> sortedPair(uint32_t a, uint32_t b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

std::vector<LineEdge> polylineEdges(uint32_t n, bool closed) {
  std::vector<LineEdge> e;
  for (uint32_t i = 0; i + 1 < n; ++i) e.push_back({i, i + 1});
  if (closed) e.push_back({n - 1, 0});
  return e;
}

// The seed's "simple algorithm": recompute the weight of every vertex, remove the least
// (ties: the smaller index), repeat. O(N²) per reduction, adjacency as sets. The same rules as
// the library: only vertices with two edges go, and not when their neighbours are joined.
struct SimpleReduction {
  std::vector<uint32_t> order;  // removed vertices, input numbering
  std::vector<double> weights;
  EdgeSet edges;  // what is left
};

SimpleReduction simpleReduce(const std::vector<Vec3d>& p, const std::vector<LineEdge>& edges,
                             size_t stop_at_vertices = 0) {
  const size_t n = p.size();
  std::vector<std::set<uint32_t>> adj(n);
  for (const LineEdge& e : edges) {
    adj[e[0]].insert(e[1]);
    adj[e[1]].insert(e[0]);
  }
  std::vector<bool> alive(n, true);
  size_t count = n;
  SimpleReduction out;
  while (count > stop_at_vertices) {
    uint32_t best = std::numeric_limits<uint32_t>::max();
    double best_w = std::numeric_limits<double>::infinity();
    for (uint32_t v = 0; v < n; ++v) {
      if (!alive[v] || adj[v].size() != 2) continue;
      const uint32_t a = *adj[v].begin(), b = *adj[v].rbegin();
      if (adj[a].count(b)) continue;
      const double w = polylineVertexWeight(p[a], p[v], p[b]);
      if (w < best_w) {  // strict: the first (smallest) index wins a tie
        best_w = w;
        best = v;
      }
    }
    if (best == std::numeric_limits<uint32_t>::max()) break;
    const uint32_t a = *adj[best].begin(), b = *adj[best].rbegin();
    adj[a].erase(best);
    adj[b].erase(best);
    adj[a].insert(b);
    adj[b].insert(a);
    adj[best].clear();
    alive[best] = false;
    --count;
    out.order.push_back(best);
    out.weights.push_back(best_w);
  }
  for (uint32_t v = 0; v < n; ++v)
    for (uint32_t u : adj[v])
      if (v < u) out.edges.insert({v, u});
  return out;
}

// The removal order the reduction stores: removal j took vertex n − 1 − j.
std::vector<uint32_t> removalOrder(const LineMeshReduction& r) {
  std::vector<uint32_t> order;
  for (size_t j = 0; j < r.collapses.size(); ++j)
    order.push_back(r.original_index[r.vertexCount() - 1 - j]);
  return order;
}

EdgeSet activeEdges(const DynamicLineMesh& d, const LineMeshReduction& r) {
  EdgeSet s;
  const auto e = d.edges();
  for (size_t i = 0; i < e.size(); i += 2) {
    EXPECT_LT(e[i], d.vertexCount());
    EXPECT_LT(e[i + 1], d.vertexCount());
    s.insert(sortedPair(r.original_index[e[i]], r.original_index[e[i + 1]]));
  }
  return s;
}

// Random points: a walk on a coarse integer grid (many exact ties and collinear runs) or a
// smooth-ish random walk in floating point, in 2D (z = 0) or 3D.
std::vector<Vec3d> randomPoints(std::mt19937& rng, size_t n, bool grid, bool flat) {
  std::vector<Vec3d> p(n);
  std::uniform_int_distribution<int> step(-2, 2);
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3d at{0, 0, 0};
  for (size_t i = 0; i < n; ++i) {
    if (grid)
      at += Vec3d{double(step(rng)), double(step(rng)), flat ? 0.0 : double(step(rng))};
    else
      at += Vec3d{g(rng), g(rng), flat ? 0.0 : g(rng)};
    p[i] = at;
  }
  return p;
}

void expectSameAsSimple(const std::vector<Vec3d>& p, const std::vector<LineEdge>& edges) {
  auto r = reduceLineMesh(p, edges);
  ASSERT_TRUE(r) << r.error();
  const SimpleReduction s = simpleReduce(p, edges);
  ASSERT_EQ(removalOrder(*r), s.order);
  for (size_t j = 0; j < s.weights.size(); ++j) EXPECT_EQ(r->collapses[j].weight, s.weights[j]);
  DynamicLineMesh d(*r);
  d.setVertexCount(0);
  EXPECT_EQ(d.vertexCount(), r->minVertexCount());
  EXPECT_EQ(activeEdges(d, *r), s.edges);
}

//   X5 (10,4)
//      /\            Open polyline X0..X6; weights by hand (d = distance to the neighbours'
//     /  \           segment, l its length):
//  X1 (2,1)          X3: collinear → 0, goes first; then X2 = 4/√37 / √37 = 4/37;
//  /\                then X1 = 1/8 (between X0 and X4, d = 1, l = 8); then X4 = 32/116
// X0  X2 X3 X4  X6   (between X0 and X5); last X5 = 4/12 (between X0 and X6).
//  (0,0) (4,0) (6,0) (8,0) (12,0)
TEST(Polyline, HandComputedOpenPolyline) {
  const std::vector<Vec2d> p2 = {{0, 0}, {2, 1}, {4, 0}, {6, 0}, {8, 0}, {10, 4}, {12, 0}};
  auto r = reducePolyline(p2, false);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(removalOrder(*r), (std::vector<uint32_t>{3, 2, 1, 4, 5}));
  const double w[5] = {0.0, 4.0 / 37, 1.0 / 8, 32.0 / 116, 1.0 / 3};
  ASSERT_EQ(r->collapses.size(), 5u);
  for (int j = 0; j < 5; ++j) EXPECT_NEAR(r->collapses[j].weight, w[j], 1e-15) << j;
  // Reordered: kept X0, X6, then X5, X4, X1, X2, X3 (the first removed is last).
  EXPECT_EQ(r->original_index, (std::vector<uint32_t>{0, 6, 5, 4, 1, 2, 3}));
  EXPECT_EQ(r->positions[2], (Vec3d{10, 4, 0}));
  // 2n − 2 entries; the edge the first removal kills (X3–X4 = new 6–3) is the last pair.
  EXPECT_EQ(r->edges, (std::vector<uint32_t>{0, 4, 2, 1, 3, 2, 4, 5, 5, 6, 6, 3}));
  const uint32_t slots[5] = {9, 7, 1, 1, 1}, neighbours[5] = {3, 3, 3, 2, 1};
  for (int j = 0; j < 5; ++j) {
    EXPECT_EQ(r->collapses[j].slot, slots[j]) << j;
    EXPECT_EQ(r->collapses[j].neighbour, neighbours[j]) << j;
  }
  DynamicLineMesh d(*r);
  d.setVertexCount(5);  // X0 X1 X4 X5 X6
  EXPECT_EQ(std::vector<uint32_t>(d.edges().begin(), d.edges().end()),
            (std::vector<uint32_t>{0, 4, 2, 1, 3, 2, 4, 3}));
  d.setVertexCount(2);
  EXPECT_EQ(std::vector<uint32_t>(d.edges().begin(), d.edges().end()),
            (std::vector<uint32_t>{0, 1}));
  EXPECT_FALSE(d.decrease());
  EXPECT_EQ(keptVertices(*r, 4), (std::vector<uint32_t>{0, 4, 5, 6}));
}

TEST(Polyline, CollinearTiesGoInIndexOrder) {
  std::vector<Vec3d> p;
  for (int i = 0; i < 6; ++i) p.push_back({double(i), 0, 0});
  auto r = reducePolyline(p, false);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(removalOrder(*r), (std::vector<uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(r->minVertexCount(), 2u);
}

TEST(Polyline, ClosedSquareStopsAtATriangle) {
  const std::vector<Vec2d> p = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  auto r = reducePolyline(p, true);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->edges.size(), 8u);  // 2n for a closed polyline
  ASSERT_EQ(r->collapses.size(), 1u);
  EXPECT_EQ(r->original_index.back(), 0u);  // all weights 1/2: the smallest index goes
  EXPECT_DOUBLE_EQ(r->collapses[0].weight, 0.5);
  EXPECT_EQ(r->minVertexCount(), 3u);
  EXPECT_EQ(r->edgeCount(3), 3u);
}

TEST(Polyline, WeightDegenerateCases) {
  const Vec3d a{1, 2, 3}, b{4, 6, 3};
  EXPECT_EQ(polylineVertexWeight(a, a, a), 0.0);
  EXPECT_EQ(polylineVertexWeight(a, b, a), std::numeric_limits<double>::max());
  EXPECT_EQ(polylineVertexWeight(a, (a + b) * 0.5, b), 0.0);
  // Beyond an end the distance is to the end point: |(8,9,3) − b| = 5, over |b − a| = 5.
  EXPECT_DOUBLE_EQ(polylineVertexWeight(a, Vec3d{7, 10, 3}, b), 1.0);
  EXPECT_EQ(polylineVertexWeight(a, Vec3d{0, 7, 1}, b), polylineVertexWeight(b, {0, 7, 1}, a));
  const double huge = 1e308;
  const double w = polylineVertexWeight({-huge, 0, 0}, {0, huge, 0}, {huge, 0, 0});
  EXPECT_FALSE(std::isnan(w));
}

TEST(Polyline, HeapEqualsSimpleAlgorithmOnRandomPolylines) {
  std::mt19937 rng(12111);
  for (int iter = 0; iter < 300; ++iter) {
    const bool closed = iter % 2 == 1;
    const size_t n = 3 + rng() % 60;
    const auto p = randomPoints(rng, n, iter % 3 == 0, iter % 4 < 2);
    SCOPED_TRACE(testing::Message() << "iter " << iter << " n " << n << " closed " << closed);
    expectSameAsSimple(p, polylineEdges(uint32_t(n), closed));
    auto r = reducePolyline(p, closed);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->minVertexCount(), closed ? 3u : 2u);
    EXPECT_EQ(r->edges.size(), closed ? 2 * n : 2 * n - 2);
  }
}

// A random multigraph on a few hubs, each of its edges subdivided into a chain of 0–4 interior
// vertices (loops need ≥ 2, parallel hub edges ≥ 1 so that the result has no double edge), plus
// a free cycle: junctions, ends, isolated hubs, and cycles that block their last vertices.
void randomLineMesh(std::mt19937& rng, std::vector<Vec3d>& p, std::vector<LineEdge>& edges) {
  const uint32_t hubs = 1 + rng() % 5;
  const bool grid = rng() % 2 == 0;
  p = randomPoints(rng, hubs, grid, false);
  edges.clear();
  std::set<std::pair<uint32_t, uint32_t>> direct;
  auto addPoint = [&](const Vec3d& q) {
    p.push_back(q);
    return uint32_t(p.size() - 1);
  };
  const int chains = int(rng() % 8);
  for (int c = 0; c < chains; ++c) {
    const uint32_t a = rng() % hubs, b = rng() % hubs;
    uint32_t interior = rng() % 5;
    if (a == b) interior = std::max<uint32_t>(interior, 2);
    if (a != b && interior == 0 && direct.count(sortedPair(a, b))) interior = 1;
    if (interior == 0) direct.insert(sortedPair(a, b));
    uint32_t prev = a;
    for (uint32_t k = 0; k < interior; ++k) {
      const auto q = randomPoints(rng, 1, grid, false)[0] + p[a];
      const uint32_t v = addPoint(q);
      edges.push_back({prev, v});
      prev = v;
    }
    edges.push_back({prev, b});
  }
  const uint32_t cycle = rng() % 6;
  if (cycle >= 3) {
    const uint32_t first = uint32_t(p.size());
    for (const Vec3d& q : randomPoints(rng, cycle, grid, true)) addPoint(q);
    for (uint32_t k = 0; k < cycle; ++k) edges.push_back({first + k, first + (k + 1) % cycle});
  }
}

TEST(Polyline, HeapEqualsSimpleAlgorithmOnRandomLineMeshes) {
  std::mt19937 rng(777);
  for (int iter = 0; iter < 300; ++iter) {
    std::vector<Vec3d> p;
    std::vector<LineEdge> edges;
    randomLineMesh(rng, p, edges);
    SCOPED_TRACE(testing::Message() << "iter " << iter << " n " << p.size());
    expectSameAsSimple(p, edges);
  }
}

TEST(Polyline, JunctionsAndEndsAreKept) {
  // Three arms of three vertices from a hub at the origin.
  std::vector<Vec3d> p = {{0, 0, 0}};
  std::vector<LineEdge> edges;
  const Vec3d dirs[3] = {{1, 0, 0}, {0, 1, 0}, {-1, -1, 0.5}};
  for (const Vec3d& d : dirs) {
    uint32_t prev = 0;
    for (int k = 1; k <= 3; ++k) {
      p.push_back(d * double(k) + Vec3d{0.01 * k * k, 0, 0});
      edges.push_back({prev, uint32_t(p.size() - 1)});
      prev = uint32_t(p.size() - 1);
    }
  }
  auto r = reduceLineMesh(p, edges);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->minVertexCount(), 4u);
  EXPECT_EQ(keptVertices(*r, 0), (std::vector<uint32_t>{0, 3, 6, 9}));
  DynamicLineMesh d(*r);
  d.setVertexCount(0);
  EXPECT_EQ(activeEdges(d, *r), (EdgeSet{{0, 3}, {0, 6}, {0, 9}}));
}

TEST(Polyline, TwoChainsBetweenTwoHubsDoNotBecomeADoubleEdge) {
  // Hubs 0 and 1 (each also has a spur, to be a junction), joined by two chains.
  const std::vector<Vec3d> p = {{0, 0, 0}, {4, 0, 0}, {-1, 0, 0}, {5, 0, 0},
                                {2, 1, 0}, {1, 1, 0}, {3, 1, 0},  {2, -1, 0}};
  const std::vector<LineEdge> edges = {{0, 2}, {1, 3}, {0, 5}, {5, 4},
                                       {4, 6}, {6, 1}, {0, 7}, {7, 1}};
  auto r = reduceLineMesh(p, edges);
  ASSERT_TRUE(r) << r.error();
  // The cycle 0–5–4–6–1–7 shrinks to a triangle: once one chain is the edge 0–1, the last
  // vertex of the other is blocked (removing it would double that edge). 2 hubs + 2 ends + 1.
  EXPECT_EQ(r->minVertexCount(), 5u);
  DynamicLineMesh d(*r);
  d.setVertexCount(0);
  EXPECT_EQ(d.edgeCount(), 5u);
  expectSameAsSimple(p, edges);
}

TEST(Polyline, DynamicLodIsPathIndependentAndMatchesDirectReduction) {
  std::mt19937 rng(4242);
  for (int iter = 0; iter < 60; ++iter) {
    std::vector<Vec3d> p;
    std::vector<LineEdge> edges;
    if (iter % 3 == 2) {
      randomLineMesh(rng, p, edges);
    } else {
      const size_t n = 3 + rng() % 40;
      p = randomPoints(rng, n, iter % 2 == 0, false);
      edges = polylineEdges(uint32_t(n), iter % 3 == 1);
    }
    SCOPED_TRACE(testing::Message() << "iter " << iter);
    auto r = reduceLineMesh(p, edges);
    ASSERT_TRUE(r) << r.error();
    const size_t n = r->vertexCount(), lo = r->minVertexCount();
    DynamicLineMesh down(*r);
    std::vector<std::vector<uint32_t>> snapshots(n + 1);
    for (size_t k = n;; --k) {
      ASSERT_EQ(down.vertexCount(), k);
      ASSERT_EQ(down.edgeCount(), r->edgeCount(k));
      snapshots[k].assign(down.edges().begin(), down.edges().end());
      EXPECT_EQ(activeEdges(down, *r), simpleReduce(p, edges, k).edges) << "level " << k;
      if (k == lo) break;
      ASSERT_TRUE(down.decrease());
    }
    EXPECT_FALSE(down.decrease());
    for (size_t k = lo; k <= n; ++k) {
      ASSERT_EQ(std::vector<uint32_t>(down.edges().begin(), down.edges().end()), snapshots[k])
          << "level " << k << " from below";
      if (k < n) {
        ASSERT_TRUE(down.increase());
      }
    }
    EXPECT_FALSE(down.increase());
    // Jumps: a fresh runtime sent to a level directly, from the top and from the bottom.
    const size_t k = lo + rng() % (n - lo + 1);
    DynamicLineMesh from_top(*r), from_bottom(*r);
    from_top.setVertexCount(k);
    from_bottom.setVertexCount(0);
    from_bottom.setVertexCount(k);
    EXPECT_EQ(std::vector<uint32_t>(from_top.edges().begin(), from_top.edges().end()),
              snapshots[k]);
    EXPECT_EQ(std::vector<uint32_t>(from_bottom.edges().begin(), from_bottom.edges().end()),
              snapshots[k]);
  }
}

TEST(Polyline, LargePolylineReducesFully) {
  std::mt19937 rng(5);
  const auto p = randomPoints(rng, 200000, false, true);
  auto r = reducePolyline(p, true);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->minVertexCount(), 3u);
  DynamicLineMesh d(*r);
  d.setVertexCount(1000);
  EXPECT_EQ(d.edgeCount(), 1000u);
}

TEST(Polyline, BadLineMeshesAreErrors) {
  const std::vector<Vec3d> p = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  auto e1 = reduceLineMesh(p, std::vector<LineEdge>{{0, 1}, {1, 3}});
  ASSERT_FALSE(e1);
  EXPECT_NE(e1.error().find("edge 1 (1, 3) has an index out of range"), std::string::npos)
      << e1.error();
  auto e2 = reduceLineMesh(p, std::vector<LineEdge>{{0, 1}, {2, 2}});
  ASSERT_FALSE(e2);
  EXPECT_NE(e2.error().find("joins vertex 2 to itself"), std::string::npos) << e2.error();
  auto e3 = reduceLineMesh(p, std::vector<LineEdge>{{0, 1}, {1, 2}, {1, 0}});
  ASSERT_FALSE(e3);
  EXPECT_NE(e3.error().find("edges 0 and 2 both join"), std::string::npos) << e3.error();
  const std::vector<Vec3d> q = {{0, 0, 0}, {1, std::nan(""), 0}};
  auto e4 = reducePolyline(q, false);
  ASSERT_FALSE(e4);
  EXPECT_NE(e4.error().find("point 1 is not finite"), std::string::npos) << e4.error();
  auto e5 = reducePolyline(std::vector<Vec2d>{{0, 0}, {1, 0}}, true);
  ASSERT_FALSE(e5);
  EXPECT_NE(e5.error().find("at least 3"), std::string::npos) << e5.error();
  auto ok = reducePolyline(std::vector<Vec2d>{{0, 0}}, false);  // nothing to remove
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->minVertexCount(), 1u);
}

// ---------------------------------------------------------------------------------------------
// Text files.

Expected<PolylineText> parse(const std::string& s) {
  return parsePolylineText(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(s.data()), s.size()), "in.txt");
}

void expectError(const std::string& text, const std::string& message) {
  auto r = parse(text);
  ASSERT_FALSE(r) << "parsed: " << text;
  EXPECT_EQ(r.error(), message);
}

TEST(PolylineText, ReadsHeaderCommentsBlankLinesAndCrLf) {
  auto r = parse(
      "# a triangle\r\n\r\nClosed # keyword in any case\r\n0 0\r\n+1.5 0 # x\r\n"
      "\t0  2\r\n");
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(r->closed);
  EXPECT_EQ(r->dimension, 2);
  ASSERT_EQ(r->points.size(), 3u);
  EXPECT_EQ(r->points[1], (Vec3d{1.5, 0, 0}));
  EXPECT_EQ(r->points[2], (Vec3d{0, 2, 0}));
  auto o = parse("1 2 3\n4 5 6");  // no header: open; no final newline
  ASSERT_TRUE(o) << o.error();
  EXPECT_FALSE(o->closed);
  EXPECT_EQ(o->dimension, 3);
  EXPECT_EQ(o->points[1], (Vec3d{4, 5, 6}));
}

TEST(PolylineText, ErrorsNameTheFileLineAndProblem) {
  expectError("0 0\nnan 1\n", "in.txt:2: coordinate x is 'nan' (not finite)");
  expectError("0 0 0\n1 1e999 1\n", "in.txt:2: coordinate y is '1e999' (not finite)");
  expectError("0 0\n1\n",
              "in.txt:2: a point has 2 or 3 coordinates (\"x y\" or \"x y z\"), "
              "this line has 1 fields");
  expectError("0 0\n1 2 3 4\n",
              "in.txt:2: a point has 2 or 3 coordinates (\"x y\" or \"x y "
              "z\"), this line has 4 fields");
  expectError("# c\n0 0\n\n1 2 3\n", "in.txt:4: 3 coordinates, but the first point (line 2) has 2");
  expectError("0 0\nclosed\n1 1\n", "in.txt:2: 'closed' must be the first line, before any point");
  expectError("open\nopen\n0 0\n", "in.txt:2: 'open' must be the first line, before any point");
  expectError("closed yes\n", "in.txt:1: unexpected 'yes' after 'closed'");
  expectError("polyline\n0 0\n", "in.txt:1: 'polyline' is neither a point nor 'open' or 'closed'");
  expectError("0 0\n1 x1\n", "in.txt:2: 'x1' is not a number");
  expectError("0 0\n1 1,5\n", "in.txt:2: '1,5' is not a number");
  expectError("", "in.txt: 0 points; an open polyline needs at least 2");
  expectError("# only\n5 5\n", "in.txt: 1 point; an open polyline needs at least 2");
  expectError("closed\n0 0\n1 0\n", "in.txt: 2 points; a closed polyline needs at least 3");
  expectError(std::string("0 0\n1\0 2\n", 10), "in.txt:2: '1?' is not a number");
}

TEST(PolylineText, WriteReadsBackBitForBit) {
  PolylineText p;
  p.closed = true;
  p.dimension = 3;
  p.points = {{0.1, -0.0, 1e-300}, {1.0 / 3, 2e300, -5}, {std::nextafter(1.0, 2.0), 7, 8}};
  auto back = parse(writePolylineText(p));
  ASSERT_TRUE(back) << back.error();
  EXPECT_TRUE(back->closed);
  EXPECT_EQ(back->dimension, 3);
  ASSERT_EQ(back->points.size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(std::signbit(back->points[i][k]), std::signbit(p.points[i][k]));
  EXPECT_EQ(back->points, p.points);
}

TEST(PolylineText, ReduceFileKeepsTheRequestedPointsInOrder) {
  const auto path = std::filesystem::temp_directory_path() / "tessera_polyline_test.txt";
  {
    std::FILE* f = std::fopen(path.string().c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("open\n0 0\n2 1\n4 0\n6 0\n8 0\n10 4\n12 0\n", f);
    std::fclose(f);
  }
  auto r = reducePolylineFile(path.string(), 4);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->input_points, 7u);
  EXPECT_EQ(r->kept, (std::vector<uint32_t>{0, 4, 5, 6}));
  EXPECT_EQ(r->polyline.points[1], (Vec3d{8, 0, 0}));
  EXPECT_EQ(r->polyline.dimension, 2);
  auto all = reducePolylineFile(path.string(), 100);
  ASSERT_TRUE(all) << all.error();
  EXPECT_EQ(all->kept.size(), 7u);
  auto few = reducePolylineFile(path.string(), 1);
  ASSERT_FALSE(few);
  EXPECT_EQ(few.error(), path.string() + ": keep 1: an open polyline keeps at least 2 points");
  std::filesystem::remove(path);
  auto missing = reducePolylineFile(path.string(), 4);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find(path.string() + ": cannot open"), std::string::npos);
}

}  // namespace
}  // namespace tessera

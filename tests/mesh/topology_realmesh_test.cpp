// Topology of real meshes against ground truth and against a brute-force count — seed 000
// "Polygonal Meshes" (Euler V − E + F + H = 2(1 − g)).
//
// Reads OFF files from the directory in TESSERA_MESHES (`shared/scripts/get-meshes.sh DIR`
// fetches them) and skips when the variable is unset or a file is missing, since CI fetches no
// meshes unless told. The file is read by a tiny OFF parser private to this test, not by
// tessera::io, and every count is computed a second, naive way (std::map of edges, union-find,
// boundary walk through a map), so the check is independent of the library's code paths.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tessera/mesh/halfedge.h"
#include "tessera/mesh/topology.h"

namespace tessera {
namespace {

// OFF: optional comments (#), a header line ending in "OFF", "V F E", V vertex lines (x y z and
// maybe a colour), F face lines (n i0 … in-1 and maybe a colour).
std::optional<PolygonMesh> readOffForTest(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  }
  size_t at = 0;
  if (lines.empty()) return std::nullopt;
  std::istringstream header(lines[at]);
  std::string magic;
  header >> magic;
  if (magic.size() < 3 || magic.substr(magic.size() - 3) != "OFF") return std::nullopt;
  size_t v = 0, f = 0, e = 0;
  if (!(header >> v >> f >> e)) {
    if (++at >= lines.size()) return std::nullopt;
    std::istringstream counts(lines[at]);
    if (!(counts >> v >> f)) return std::nullopt;
  }
  ++at;
  if (lines.size() < at + v + f) return std::nullopt;
  PolygonMesh m;
  m.positions.resize(v);
  for (size_t i = 0; i < v; ++i) {
    std::istringstream s(lines[at++]);
    if (!(s >> m.positions[i].x >> m.positions[i].y >> m.positions[i].z)) return std::nullopt;
  }
  for (size_t i = 0; i < f; ++i) {
    std::istringstream s(lines[at++]);
    size_t n = 0;
    s >> n;
    std::vector<uint32_t> face(n);
    for (auto& x : face)
      if (!(s >> x) || x >= v) return std::nullopt;
    m.addFace(face);
  }
  return m;
}

struct Naive {
  int64_t vertices_used = 0, edges = 0, faces = 0, boundary_edges = 0, boundary_loops = 0;
  int64_t components = 0;
  bool ambiguous_boundary = false;
  int64_t genus() const {
    return (2 * components - (vertices_used - edges + faces) - boundary_loops) / 2;
  }
};

Naive naiveCount(const PolygonMesh& m) {
  Naive n;
  std::map<std::pair<uint32_t, uint32_t>, int> edge_faces;  // undirected edge -> face count
  std::multimap<uint32_t, uint32_t> directed;               // a -> b as faces run
  std::vector<uint32_t> parent(m.vertexCount());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::set<uint32_t> used;
  for (size_t f = 0; f < m.faceCount(); ++f) {
    auto face = m.face(f);
    ++n.faces;
    for (size_t i = 0; i < face.size(); ++i) {
      uint32_t a = face[i], b = face[(i + 1) % face.size()];
      used.insert(a);
      ++edge_faces[{std::min(a, b), std::max(a, b)}];
      directed.insert({a, b});
      parent[find(a)] = find(b);
    }
  }
  n.vertices_used = int64_t(used.size());
  n.edges = int64_t(edge_faces.size());
  for (uint32_t v : used) n.components += find(v) == v;
  // Boundary edges as their face runs them; walk a -> b -> … until back at the start.
  std::map<uint32_t, std::vector<uint32_t>> next;
  for (const auto& [a, b] : directed)
    if (edge_faces[{std::min(a, b), std::max(a, b)}] == 1) {
      ++n.boundary_edges;
      next[a].push_back(b);
    }
  for (const auto& [a, outs] : next) n.ambiguous_boundary |= outs.size() != 1;
  std::set<uint32_t> visited;
  for (const auto& [start, outs] : next) {
    if (visited.count(start)) continue;
    ++n.boundary_loops;
    for (uint32_t v = start; !visited.count(v); v = next[v].front()) visited.insert(v);
  }
  return n;
}

struct Expect {
  const char* file;
  int64_t genus;  // ground truth
  bool closed;
  int64_t min_loops;  // at least this many boundary loops
};

class RealMesh : public testing::TestWithParam<Expect> {};

TEST_P(RealMesh, TopologyMatchesGroundTruthAndBruteForce) {
  const char* dir = std::getenv("TESSERA_MESHES");
  if (!dir || !*dir) GTEST_SKIP() << "TESSERA_MESHES is not set";
  const Expect& e = GetParam();
  std::string path = std::string(dir) + "/" + e.file;
  std::optional<PolygonMesh> mesh = readOffForTest(path);
  if (!mesh) GTEST_SKIP() << path << " is missing or unreadable";

  auto t0 = std::chrono::steady_clock::now();
  HalfedgeMesh h = HalfedgeMesh::build(*mesh);
  TopologyReport r = analyzeTopology(*mesh);
  auto t1 = std::chrono::steady_clock::now();
  Naive n = naiveCount(*mesh);
  RecordProperty("build_and_analyze_ms",
                 std::to_string(std::chrono::duration<double, std::milli>(t1 - t0).count()));

  EXPECT_TRUE(h.validate().isOk());
  ASSERT_FALSE(n.ambiguous_boundary) << "the naive boundary walk needs manifold boundaries";
  EXPECT_EQ(int64_t(r.vertices - r.unreferenced_vertices), n.vertices_used);
  EXPECT_EQ(int64_t(r.edges), n.edges);
  EXPECT_EQ(int64_t(r.faces), n.faces);
  EXPECT_EQ(int64_t(r.boundary_edges), n.boundary_edges);
  EXPECT_EQ(int64_t(r.boundary_loops), n.boundary_loops);
  EXPECT_EQ(int64_t(r.components), n.components);
  EXPECT_EQ(r.euler, n.vertices_used - n.edges + n.faces);
  EXPECT_EQ(r.genus, n.genus());
  EXPECT_EQ(int64_t(h.boundaryLoops().size()), n.boundary_loops);

  EXPECT_EQ(r.genus, e.genus);
  EXPECT_EQ(r.closed, e.closed);
  EXPECT_GE(int64_t(r.boundary_loops), e.min_loops);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.orientable);
}

INSTANTIATE_TEST_SUITE_P(Meshes, RealMesh,
                         testing::Values(Expect{"armadillo.off", 0, true, 0},
                                         Expect{"bunny00.off", 0, true, 0},
                                         Expect{"double-torus-example.off", 2, true, 0},
                                         Expect{"3torus.off", 3, true, 0},
                                         Expect{"elephant-with-holes.off", 3, false, 100},
                                         Expect{"mesh_with_border.off", 0, false, 1},
                                         Expect{"cube-ouvert.off", 0, false, 1}),
                         [](const testing::TestParamInfo<Expect>& info) {
                           std::string s = info.param.file;
                           s = s.substr(0, s.find('.'));
                           for (char& c : s)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return s;
                         });

}  // namespace
}  // namespace tessera

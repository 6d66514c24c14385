// Face corners grouped by undirected edge — seed 000 "Mesh Data Structures" (see corner_edges.h).
#include "tessera/mesh/detail/corner_edges.h"

#include <algorithm>
#include <utility>

namespace tessera::detail {

FaceCheck checkFace(std::span<const uint32_t> face, size_t vertex_count) {
  const size_t n = face.size();
  if (n < 3) return FaceCheck::kInvalid;
  for (uint32_t v : face)
    if (v >= vertex_count) return FaceCheck::kInvalid;
  if (n <= 16) {
    for (size_t i = 1; i < n; ++i)
      for (size_t j = 0; j < i; ++j)
        if (face[i] == face[j]) return FaceCheck::kDegenerate;
    return FaceCheck::kValid;
  }
  std::vector<uint32_t> sorted(face.begin(), face.end());
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end() ? FaceCheck::kDegenerate
                                                                          : FaceCheck::kValid;
}

CornerEdges buildCornerEdges(std::span<const uint32_t> offsets, std::span<const uint32_t> indices,
                             size_t vertex_count) {
  CornerEdges ce;
  const size_t input_faces = offsets.empty() ? 0 : offsets.size() - 1;

  // Pass 1: valid faces and their corners.
  size_t corners = 0;
  ce.input_face.reserve(input_faces);
  for (size_t f = 0; f < input_faces; ++f) {
    if (offsets[f + 1] < offsets[f] || offsets[f + 1] > indices.size()) {
      ++ce.invalid_faces;
      continue;
    }
    const uint32_t n = offsets[f + 1] - offsets[f];
    FaceCheck check = n == 3 ? checkTriangle(indices.data() + offsets[f], vertex_count)
                             : checkFace(indices.subspan(offsets[f], n), vertex_count);
    switch (check) {
      case FaceCheck::kValid:
        ce.input_face.push_back(uint32_t(f));
        corners += n;
        break;
      case FaceCheck::kDegenerate:
        ++ce.degenerate_faces;
        break;
      case FaceCheck::kInvalid:
        ++ce.invalid_faces;
        break;
    }
  }
  ce.face_offsets.resize(ce.input_face.size() + 1);
  ce.corner_vertex.resize(corners);
  ce.corner_next.resize(corners);
  ce.corner_face.resize(corners);
  uint32_t c = 0;
  for (size_t f = 0; f < ce.input_face.size(); ++f) {
    uint32_t in = ce.input_face[f];
    uint32_t first = c, n = offsets[in + 1] - offsets[in];
    ce.face_offsets[f] = first;
    for (uint32_t i = 0; i < n; ++i, ++c) {
      ce.corner_vertex[c] = indices[offsets[in] + i];
      ce.corner_next[c] = i + 1 < n ? c + 1 : first;
      ce.corner_face[c] = uint32_t(f);
    }
  }
  ce.face_offsets[ce.input_face.size()] = c;

  // Pass 2: outgoing corners per vertex (one counting sort), each bucket sorted by target.
  struct Out {
    uint32_t target, corner;
  };
  std::vector<uint32_t> out_begin(vertex_count + 1, 0);
  for (uint32_t k = 0; k < corners; ++k) ++out_begin[ce.corner_vertex[k] + 1];
  for (size_t v = 0; v < vertex_count; ++v) out_begin[v + 1] += out_begin[v];
  std::vector<Out> out(corners);
  {
    std::vector<uint32_t> cursor(out_begin.begin(), out_begin.end() - 1);
    for (uint32_t k = 0; k < corners; ++k) out[cursor[ce.corner_vertex[k]]++] = {ce.target(k), k};
  }
  for (size_t v = 0; v < vertex_count; ++v) {
    Out* b = out.data() + out_begin[v];
    Out* e = out.data() + out_begin[v + 1];
    // Entries arrive in corner order, so a stable sort by target keeps corners increasing.
    if (e - b <= 16) {
      for (Out* i = b + 1; i < e; ++i)
        for (Out* j = i; j > b && j[-1].target > j[0].target; --j) std::swap(j[-1], j[0]);
    } else {
      std::stable_sort(b, e, [](const Out& x, const Out& y) { return x.target < y.target; });
    }
  }
  // Corners running u -> w, in corner order.
  auto run = [&](uint32_t u, uint32_t w) -> std::span<const Out> {
    const Out* b = out.data() + out_begin[u];
    const Out* e = out.data() + out_begin[u + 1];
    if (e - b > 16) {
      b = std::lower_bound(b, e, w, [](const Out& x, uint32_t t) { return x.target < t; });
    } else {
      while (b < e && b->target < w) ++b;
    }
    const Out* f = b;
    while (f < e && f->target == w) ++f;
    return {b, size_t(f - b)};
  };

  // Pass 3: each edge is settled at its lowest corner: the corners of u -> w and of w -> u.
  constexpr uint32_t kUnset = ~0u - 2;
  ce.corner_mate.assign(corners, kUnset);
  for (uint32_t k = 0; k < corners; ++k) {
    if (ce.corner_mate[k] != kUnset) continue;
    const uint32_t u = ce.source(k), w = ce.target(k);
    std::span<const Out> a = run(u, w), b = run(w, u);  // a[0] is k: k is the edge's lowest
    ++ce.edge_count;
    const size_t n = a.size() + b.size();
    if (n == 1) {
      ce.corner_mate[k] = CornerEdges::kBoundaryEdge;
      ++ce.boundary_edge_count;
    } else if (n == 2) {
      uint32_t o = a.size() == 2 ? a[1].corner : b[0].corner;
      ce.corner_mate[k] = o;
      ce.corner_mate[o] = k;
    } else {
      size_t i = 0, j = 0;  // merge the two runs by corner
      while (i < a.size() || j < b.size()) {
        uint32_t x = (j == b.size() || (i < a.size() && a[i].corner < b[j].corner)) ? a[i++].corner
                                                                                    : b[j++].corner;
        ce.corner_mate[x] = CornerEdges::kNonmanifoldEdge;
        ce.nonmanifold_corners.push_back(x);
      }
      ce.nonmanifold_offsets.push_back(uint32_t(ce.nonmanifold_corners.size()));
    }
  }
  return ce;
}

}  // namespace tessera::detail

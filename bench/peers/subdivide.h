// Shared by the peer benchmarks: the 1-to-4 midpoint subdivision that makes the large inputs
// (armadillo subdivided twice, 832k triangles) of bench/peers/raster_peer.cpp and
// bench/peers/simplify_peer.cpp.
#pragma once

#include <cstdint>
#include <unordered_map>

#include "tessera/mesh/normals.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera::bench {

// 1-to-4 subdivision at edge midpoints: each triangle (a, b, c) becomes (a, ab, ca),
// (ab, b, bc), (ca, bc, c), (ab, bc, ca), orientation kept; a midpoint is made once per edge
// (map keyed by the sorted vertex pair), so the result stays closed where the input is.
// Normals are recomputed (angle-weighted), positions of the old vertices are kept.
inline TriangleMesh subdivide(const TriangleMesh& in) {
  TriangleMesh out;
  out.positions = in.positions;
  std::unordered_map<uint64_t, uint32_t> midpoint;
  midpoint.reserve(in.indices.size());
  auto mid = [&](uint32_t a, uint32_t b) {
    uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
    auto [it, added] = midpoint.try_emplace(key, uint32_t(out.positions.size()));
    if (added) out.positions.push_back((in.positions[a] + in.positions[b]) * 0.5f);
    return it->second;
  };
  out.indices.reserve(in.indices.size() * 4);
  for (size_t t = 0; t < in.triangleCount(); ++t) {
    uint32_t a = in.indices[3 * t], b = in.indices[3 * t + 1], c = in.indices[3 * t + 2];
    uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.addTriangle(a, ab, ca);
    out.addTriangle(ab, b, bc);
    out.addTriangle(ca, bc, c);
    out.addTriangle(ab, bc, ca);
  }
  out.normals = vertexNormals(out);
  return out;
}

}  // namespace tessera::bench

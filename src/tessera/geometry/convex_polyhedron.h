// Convex polyhedron: vertices, faces (as vertex index loops, counter-clockwise seen from
// outside) with their outward planes, and edges — what the separating-axis tests of seed 002
// §11 read (face normals and edge directions). `fromVertices`-style hull building is not here;
// callers give a convex solid (e.g. a Platonic solid or a box).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "tessera/core/vec.h"
#include "tessera/geometry/plane.h"

namespace tessera {

template <typename T>
struct ConvexPolyhedronT {
  std::vector<Vec3<T>> vertices;
  std::vector<std::vector<uint32_t>> faces;          // vertex loops, CCW from outside
  std::vector<PlaneT<T>> planes;                     // outward, one per face
  std::vector<std::pair<uint32_t, uint32_t>> edges;  // each edge once

  // Fills planes (Newell normal of each loop) and edges (each undirected pair once) from
  // vertices and faces.
  void derive() {
    planes.clear();
    edges.clear();
    for (const auto& f : faces) {
      Vec3<T> n{0, 0, 0}, c{0, 0, 0};
      for (size_t i = 0; i < f.size(); ++i) {
        const Vec3<T>& p = vertices[f[i]];
        const Vec3<T>& q = vertices[f[(i + 1) % f.size()]];
        n.x += (p.y - q.y) * (p.z + q.z);
        n.y += (p.z - q.z) * (p.x + q.x);
        n.z += (p.x - q.x) * (p.y + q.y);
        c = c + p;
      }
      planes.push_back(PlaneT<T>::fromPointNormal(c / T(f.size()), n));
      for (size_t i = 0; i < f.size(); ++i) {
        uint32_t a = f[i], b = f[(i + 1) % f.size()];
        if (a > b) std::swap(a, b);
        bool seen = false;
        for (const auto& e : edges) seen = seen || (e.first == a && e.second == b);
        if (!seen) edges.emplace_back(a, b);
      }
    }
  }
};

using ConvexPolyhedron = ConvexPolyhedronT<float>;
using ConvexPolyhedrond = ConvexPolyhedronT<double>;

}  // namespace tessera

// Dual mesh — seed 000 "Polygonal Meshes" → "Dual Meshes". See dual.h.
#include "tessera/mesh/dual.h"

namespace tessera {

PolygonMesh dualMesh(const HalfedgeMesh& mesh, std::span<const Vec3f> positions,
                     std::vector<uint32_t>* face_vertex) {
  PolygonMesh dual;
  dual.positions.resize(mesh.faceCount());
  for (uint32_t f = 0; f < mesh.faceCount(); ++f) {
    Vec3d sum{};
    size_t n = 0;
    for (uint32_t v : mesh.faceVertices(f)) {
      uint32_t in = mesh.inputVertex(v);
      if (in < positions.size()) sum += vecCast<double>(positions[in]);
      ++n;
    }
    dual.positions[f] = vecCast<float>(sum / double(n));
  }

  // Input vertices that were split have more than one fan: no dual face for any copy.
  std::vector<uint8_t> split(mesh.inputVertexCount(), 0);
  for (size_t v = mesh.inputVertexCount(); v < mesh.vertexCount(); ++v)
    split[mesh.inputVertex(uint32_t(v))] = 1;

  if (face_vertex) face_vertex->clear();
  std::vector<uint32_t> ring;
  for (uint32_t v = 0; v < mesh.vertexCount(); ++v) {
    if (mesh.isIsolated(v) || mesh.isBoundaryVertex(v) || split[mesh.inputVertex(v)]) continue;
    auto faces = mesh.vertexFaces(v);
    ring.assign(faces.begin(), faces.end());
    if (ring.size() < 3) continue;
    dual.addFace(ring);
    if (face_vertex) face_vertex->push_back(v);
  }
  return dual;
}

PolygonMesh dualMesh(const PolygonMesh& mesh, std::vector<uint32_t>* face_vertex) {
  HalfedgeMesh h = HalfedgeMesh::build(mesh);
  PolygonMesh dual = dualMesh(h, mesh.positions, face_vertex);
  if (face_vertex)
    for (uint32_t& v : *face_vertex) v = h.inputVertex(v);
  return dual;
}

}  // namespace tessera

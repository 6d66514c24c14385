#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

Aabb boundingBox(std::span<const Vec3f> positions) {
  return Aabb::fromPoints(positions);
}

Aabb referencedBoundingBox(const PolygonMesh& mesh) {
  Aabb box;
  for (uint32_t v : mesh.indices)
    if (v < mesh.positions.size()) box.extend(mesh.positions[v]);
  return box;
}

PolygonMesh toPolygonMesh(const TriangleMesh& mesh) {
  PolygonMesh out;
  static_cast<VertexAttributes&>(out) = mesh;
  out.indices = mesh.indices;
  out.offsets.resize(mesh.triangleCount() + 1);
  for (size_t f = 0; f < out.offsets.size(); ++f) out.offsets[f] = uint32_t(3 * f);
  out.face_colors = mesh.face_colors;
  out.corner_normals = mesh.corner_normals;
  out.corner_uvs = mesh.corner_uvs;
  return out;
}

}  // namespace tessera

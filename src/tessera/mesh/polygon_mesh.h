// Shared-vertex meshes with attribute arrays — seed 000 "File formats" (shared vertex:
// vertices [x y z], faces as index lists) and "Polygonal meshes" (geometry + topology).
//
// Attributes are parallel arrays: per-vertex arrays are empty or have one entry per position;
// per-corner ("wedge") arrays are empty or have one entry per face index, for files that give
// a vertex different uv or normals in different faces (OBJ, glTF seams) without splitting the
// vertex and so changing the topology; per-face arrays are empty or have one entry per face.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/core/vec.h"
#include "tessera/geometry/aabb.h"

namespace tessera {

struct VertexAttributes {
  std::vector<Vec3f> positions;
  std::vector<Vec3f> normals;  // per vertex, or empty
  std::vector<Vec2f> uvs;      // per vertex, or empty
  std::vector<Vec4f> colors;   // per vertex RGBA in [0, 1], or empty

  size_t vertexCount() const { return positions.size(); }
};

// Faces of any size ≥ 3, as counts→offsets→indices: face f is
// indices[offsets[f] .. offsets[f+1]). offsets always has faceCount() + 1 entries.
struct PolygonMesh : VertexAttributes {
  std::vector<uint32_t> offsets{0};
  std::vector<uint32_t> indices;
  std::vector<Vec4f> face_colors;     // per face, or empty
  std::vector<Vec3f> corner_normals;  // per face index, or empty
  std::vector<Vec2f> corner_uvs;      // per face index, or empty

  size_t faceCount() const { return offsets.size() - 1; }
  uint32_t faceSize(size_t f) const { return offsets[f + 1] - offsets[f]; }
  std::span<const uint32_t> face(size_t f) const {
    return {indices.data() + offsets[f], faceSize(f)};
  }
  void addFace(std::span<const uint32_t> vertices) {
    indices.insert(indices.end(), vertices.begin(), vertices.end());
    offsets.push_back(uint32_t(indices.size()));
  }
  void addFace(std::initializer_list<uint32_t> vertices) {
    addFace(std::span<const uint32_t>(vertices.begin(), vertices.size()));
  }
  bool isTriangleMesh() const { return indices.size() == 3 * faceCount(); }
  // Triangles a fan triangulation of every face would give: Σ (size − 2).
  size_t triangleCount() const { return indices.size() - 2 * faceCount(); }
};

// Triangles only: triangle t is indices[3t .. 3t+3).
struct TriangleMesh : VertexAttributes {
  std::vector<uint32_t> indices;
  std::vector<Vec4f> face_colors;     // per triangle, or empty
  std::vector<Vec3f> corner_normals;  // per index, or empty
  std::vector<Vec2f> corner_uvs;      // per index, or empty

  size_t triangleCount() const { return indices.size() / 3; }
  void addTriangle(uint32_t a, uint32_t b, uint32_t c) {
    indices.push_back(a);
    indices.push_back(b);
    indices.push_back(c);
  }
};

Aabb boundingBox(std::span<const Vec3f> positions);
// Bounding box of the vertices faces use (unreferenced vertices are ignored).
Aabb referencedBoundingBox(const PolygonMesh& mesh);

// Views a triangle mesh as a polygon mesh (copies; attributes carried over).
PolygonMesh toPolygonMesh(const TriangleMesh& mesh);

}  // namespace tessera

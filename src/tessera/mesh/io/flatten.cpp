// Flattening a mesh document's node hierarchy (glTF) into one mesh — the world transforms of
// seed 002 §1–2 (a node's world transform is its parent's world transform times its local one)
// applied to geometry instead of kept in a scene graph.
//
// Points map by the world matrix W. Normals map by the inverse transpose of W's linear part A:
// a normal n of a plane stays orthogonal to every tangent t (n·t = 0) when n' = A^{-T} n, because
// n'·(A t) = nᵀ A⁻¹ A t = 0. A^{-T} = cof(A)/det(A), so cof(A)·sign(det) gives the same
// direction after normalizing and is defined even for a singular A. A mirroring W (det < 0)
// turns counter-clockwise faces clockwise; reversing each face's corner order keeps the
// outward side outward in the flattened mesh.
#include <cmath>
#include <limits>
#include <vector>

#include "tessera/mesh/io/mesh_io.h"

namespace tessera::io {

Expected<MeshDocument> flattenDocument(const MeshDocument& doc) {
  if (doc.nodes.empty()) return doc;
  const size_t n = doc.nodes.size();
  const PolygonMesh& src = doc.mesh;

  // World matrices in double; parents need not come first (readGltf's pre-order is not assumed).
  std::vector<Mat4d> world(n, Mat4d::identity());
  std::vector<uint8_t> done(n, 0);
  std::vector<size_t> chain;
  for (size_t i = 0; i < n; ++i) {
    if (done[i]) continue;
    chain.clear();
    int64_t j = int64_t(i);
    while (j >= 0 && size_t(j) < n && !done[size_t(j)] && chain.size() <= n) {
      chain.push_back(size_t(j));
      j = doc.nodes[size_t(j)].parent;
    }
    TESSERA_ASSERT(chain.size() <= n, "flattenDocument: the node hierarchy has a cycle");
    Mat4d acc = (j >= 0 && size_t(j) < n && done[size_t(j)]) ? world[size_t(j)] : Mat4d::identity();
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      acc = acc * matCast<double>(doc.nodes[*it].local);
      world[*it] = acc;
      done[*it] = 1;
    }
  }

  MeshDocument out;
  out.format = doc.format;
  out.materials = doc.materials;
  out.warnings = doc.warnings;
  out.nonfinite_values = doc.nonfinite_values;
  PolygonMesh& dst = out.mesh;
  const bool has_n = !src.normals.empty(), has_uv = !src.uvs.empty(), has_c = !src.colors.empty(),
             has_fc = !src.face_colors.empty(), has_cn = !src.corner_normals.empty(),
             has_cuv = !src.corner_uvs.empty();

  constexpr uint32_t kUnset = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> remap(src.vertexCount(), kUnset);
  std::vector<uint32_t> touched;
  for (size_t i = 0; i < n; ++i) {
    const DocumentNode& node = doc.nodes[i];
    if (node.parts.empty()) continue;
    const Mat4d& w = world[i];
    const Mat3d a = w.upper3();
    const double det = determinant(a);
    const Mat3d normal_matrix =
        Mat3d::fromRows(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1])) *
        (det < 0 ? -1.0 : 1.0);
    const bool mirror = det < 0;
    auto transformNormal = [&](const Vec3f& v) {
      return vecCast<float>(normalize(normal_matrix * vecCast<double>(v)));
    };

    for (int32_t p : node.parts) {
      if (p < 0 || size_t(p) >= doc.parts.size()) {
        TESSERA_ASSERT(false, "flattenDocument: node part index out of range");
        continue;
      }
      const MeshPart& part = doc.parts[size_t(p)];
      const size_t face_end =
          std::min<size_t>(size_t(part.first_face) + part.face_count, src.faceCount());
      MeshPart op;
      op.name = node.name.empty() ? part.name : node.name + "/" + part.name;
      op.material = part.material;
      op.first_face = uint32_t(dst.faceCount());
      for (size_t f = part.first_face; f < face_end; ++f) {
        const uint32_t b = src.offsets[f], size = src.faceSize(f);
        if (uint64_t(dst.indices.size()) + size >= kUnset ||
            uint64_t(dst.positions.size()) + size >= kUnset) {
          return Status::error(
              "flattenDocument: the flattened mesh would need more than 2^32 - 1 "
              "vertices or face indices");
        }
        for (uint32_t c = 0; c < size; ++c) {
          // Mirrored: corners 0, m-1, ..., 1 (the first corner stays first).
          const uint32_t k = b + (mirror && c > 0 ? size - c : c);
          const uint32_t v = src.indices[k];
          if (remap[v] == kUnset) {
            remap[v] = uint32_t(dst.positions.size());
            touched.push_back(v);
            Vec4d h = w * Vec4d(vecCast<double>(src.positions[v]), 1.0);
            Vec3d q = h.xyz();
            if (h.w != 1.0 && h.w != 0.0) q = q / h.w;
            dst.positions.push_back(vecCast<float>(q));
            if (has_n) dst.normals.push_back(transformNormal(src.normals[v]));
            if (has_uv) dst.uvs.push_back(src.uvs[v]);
            if (has_c) dst.colors.push_back(src.colors[v]);
          }
          dst.indices.push_back(remap[v]);
          if (has_cn) dst.corner_normals.push_back(transformNormal(src.corner_normals[k]));
          if (has_cuv) dst.corner_uvs.push_back(src.corner_uvs[k]);
        }
        dst.offsets.push_back(uint32_t(dst.indices.size()));
        if (has_fc) dst.face_colors.push_back(src.face_colors[f]);
      }
      op.face_count = uint32_t(dst.faceCount()) - op.first_face;
      out.parts.push_back(std::move(op));
      // A new instance gets its own copies of the vertices (another transform).
      for (uint32_t v : touched) remap[v] = kUnset;
      touched.clear();
    }
  }
  return out;
}

}  // namespace tessera::io

// Face and vertex normals — seed 000 "Polygonal Meshes" (see normals.h).
#include "tessera/mesh/normals.h"

#include <cmath>

#include "tessera/core/assert.h"

namespace tessera {
namespace {

Vec3d toD(const Vec3f& p) {
  return vecCast<double>(p);
}

// Newell vector, or zero if the face is degenerate or names a vertex that does not exist.
Vec3d newell(std::span<const Vec3f> positions, const uint32_t* face, size_t n) {
  if (n < 3) return {};
  for (size_t i = 0; i < n; ++i)
    if (face[i] >= positions.size()) return {};
  const Vec3d p0 = toD(positions[face[0]]);
  Vec3d sum{};
  Vec3d prev = toD(positions[face[1]]) - p0;
  for (size_t i = 2; i < n; ++i) {
    Vec3d cur = toD(positions[face[i]]) - p0;
    sum += cross(prev, cur);
    prev = cur;
  }
  sum *= 0.5;
  if (!isFinite(sum) || lengthSquared(sum) == 0.0) return {};
  return sum;
}

// Sums face contributions into out (the caller's memory, no scratch), then normalizes in
// place. `faceAt(f, n)` gives face f's indices and size.
template <typename FaceAt>
void accumulate(std::span<const Vec3f> positions, size_t faces, FaceAt faceAt,
                NormalWeighting weighting, std::span<Vec3f> out) {
  TESSERA_ASSERT(out.size() == positions.size(), "one output normal per vertex");
  for (Vec3f& n : out) n = {};
  for (size_t f = 0; f < faces; ++f) {
    size_t n = 0;
    const uint32_t* face = faceAt(f, n);
    Vec3d area = newell(positions, face, n);
    if (area == Vec3d{}) continue;
    if (weighting == NormalWeighting::kArea) {
      Vec3f a = vecCast<float>(area);
      for (size_t i = 0; i < n; ++i) out[face[i]] += a;
      continue;
    }
    Vec3d unit = area / length(area);
    for (size_t i = 0; i < n; ++i) {
      Vec3d p = toD(positions[face[i]]);
      Vec3d a = toD(positions[face[(i + n - 1) % n]]) - p;
      Vec3d b = toD(positions[face[(i + 1) % n]]) - p;
      // atan2(|a × b|, a · b) is accurate for small and for nearly straight angles alike;
      // zero-length edges give atan2(0, 0) = 0: no contribution. At a reflex corner of a
      // polygon (b × a against the normal) the interior angle is 2π minus that.
      Vec3d c = cross(a, b);
      double angle = std::atan2(length(c), dot(a, b));
      if (dot(c, unit) > 0.0) angle = 2.0 * 3.14159265358979323846 - angle;
      out[face[i]] += vecCast<float>(unit * angle);
    }
  }
  for (Vec3f& n : out) {
    float len = length(n);
    n = len > 0.0f && std::isfinite(len) ? n / len : Vec3f{};
  }
}

}  // namespace

Vec3d newellVector(std::span<const Vec3f> positions, std::span<const uint32_t> face) {
  return newell(positions, face.data(), face.size());
}

void computeFaceNormals(std::span<const Vec3f> positions, std::span<const uint32_t> offsets,
                        std::span<const uint32_t> indices, std::span<Vec3f> out) {
  const size_t faces = offsets.empty() ? 0 : offsets.size() - 1;
  TESSERA_ASSERT(out.size() == faces, "one output normal per face");
  for (size_t f = 0; f < faces; ++f) {
    Vec3d a = newell(positions, indices.data() + offsets[f], offsets[f + 1] - offsets[f]);
    out[f] = a == Vec3d{} ? Vec3f{} : vecCast<float>(a / length(a));
  }
}

void computeVertexNormals(std::span<const Vec3f> positions, std::span<const uint32_t> offsets,
                          std::span<const uint32_t> indices, NormalWeighting weighting,
                          std::span<Vec3f> out) {
  const size_t faces = offsets.empty() ? 0 : offsets.size() - 1;
  accumulate(
      positions, faces,
      [&](size_t f, size_t& n) {
        n = offsets[f + 1] - offsets[f];
        return indices.data() + offsets[f];
      },
      weighting, out);
}

void computeTriangleVertexNormals(std::span<const Vec3f> positions,
                                  std::span<const uint32_t> indices, NormalWeighting weighting,
                                  std::span<Vec3f> out) {
  accumulate(
      positions, indices.size() / 3,
      [&](size_t f, size_t& n) {
        n = 3;
        return indices.data() + 3 * f;
      },
      weighting, out);
}

std::vector<Vec3f> faceNormals(const PolygonMesh& mesh) {
  std::vector<Vec3f> out(mesh.faceCount());
  computeFaceNormals(mesh.positions, mesh.offsets, mesh.indices, out);
  return out;
}

std::vector<Vec3f> vertexNormals(const PolygonMesh& mesh, NormalWeighting weighting) {
  std::vector<Vec3f> out(mesh.vertexCount());
  computeVertexNormals(mesh.positions, mesh.offsets, mesh.indices, weighting, out);
  return out;
}

std::vector<Vec3f> vertexNormals(const TriangleMesh& mesh, NormalWeighting weighting) {
  std::vector<Vec3f> out(mesh.vertexCount());
  computeTriangleVertexNormals(mesh.positions, mesh.indices, weighting, out);
  return out;
}

}  // namespace tessera

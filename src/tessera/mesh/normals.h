// Face and vertex normals — seed 000 "Polygonal Meshes" (the geometry — vertex positions — and
// topology — faces — of a mesh; a normal is what shading needs from both).
//
// Face normal: Newell's method, n = ½ Σ_i (p_i − p_0) × (p_{i+1} − p_0), the vector area of the
// polygon (Newell's per-component sums n_x = Σ (y_i − y_{i+1})(z_i + z_{i+1}), … expand to the
// same thing; taking the points relative to p_0 removes the cancellation of large coordinates).
// Its direction is the best-fit plane normal of a non-planar polygon and its length the area,
// so it needs no convexity and no choice of "three good vertices". Computed in double.
//
// Vertex normal: the normalized sum over the faces around the vertex of
//   kArea:  area · unit face normal (the Newell vector itself), or
//   kAngle: the interior angle of the face at that corner · unit face normal
//           (Thürmer & Wüthrich; independent of how a polygon is triangulated).
//
// Degenerate input never produces NaN:
//   - a face whose Newell vector is zero or not finite (zero area, a repeated or collinear
//     vertex, a NaN/Inf position, an index out of range) has normal (0, 0, 0) and contributes
//     nothing to its vertices; a corner whose two edges have zero length contributes nothing;
//   - a vertex with no contributing face, or whose contributions cancel (a two-sided sheet),
//     gets (0, 0, 0). Zero is the "no normal" value: callers can test for it, and it is never
//     mistaken for a real direction, which a fallback like +z would be.
//
// The span functions write into caller memory (STYLE.md "the caller owns memory"); the vector
// functions are allocating wrappers. O(corners).
#pragma once

#include <span>
#include <vector>

#include "tessera/core/vec.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

enum class NormalWeighting { kArea, kAngle };

// Newell vector of one polygon: direction = normal, length = area. Zero when degenerate.
Vec3d newellVector(std::span<const Vec3f> positions, std::span<const uint32_t> face);

// Unit normal per face, (0, 0, 0) for degenerate faces. `offsets` has faceCount + 1 entries
// (PolygonMesh layout); out.size() must equal faceCount.
void computeFaceNormals(std::span<const Vec3f> positions, std::span<const uint32_t> offsets,
                        std::span<const uint32_t> indices, std::span<Vec3f> out);
// Unit normal per vertex; out.size() must equal positions.size().
void computeVertexNormals(std::span<const Vec3f> positions, std::span<const uint32_t> offsets,
                          std::span<const uint32_t> indices, NormalWeighting weighting,
                          std::span<Vec3f> out);
// Same for triangle lists (indices.size() a multiple of 3).
void computeTriangleVertexNormals(std::span<const Vec3f> positions,
                                  std::span<const uint32_t> indices, NormalWeighting weighting,
                                  std::span<Vec3f> out);

std::vector<Vec3f> faceNormals(const PolygonMesh& mesh);
std::vector<Vec3f> vertexNormals(const PolygonMesh& mesh,
                                 NormalWeighting weighting = NormalWeighting::kAngle);
std::vector<Vec3f> vertexNormals(const TriangleMesh& mesh,
                                 NormalWeighting weighting = NormalWeighting::kAngle);

}  // namespace tessera

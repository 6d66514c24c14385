// Welding duplicate positions — seed 000 "File formats": a face set (STL, VRML) stores every
// triangle's three positions; welding recovers the shared-vertex form (OFF, OBJ) and with it
// the topology ("Polygonal Meshes").
//
// Two vertices are duplicates when their positions are within `eps` (Euclidean distance ≤ eps);
// welding merges the classes of the transitive closure of that relation (a chain of points each
// within eps of the next becomes one vertex, as union-find gives). Each class keeps its lowest
// input index, which is therefore independent of the order in which pairs are found; surviving
// vertices keep their relative order and all their attributes (normals, uv, colours); the other
// members' attributes are dropped. eps = 0 merges bit-identical positions only (+0 and −0 are
// the same); NaN/Inf positions never merge.
//
// Pairs are found with a hash grid of cells 4·eps wide: a point within eps of p lies in p's own
// cell or, per axis, in the neighbour on the side p is within eps of, so a point probes
// (3/2)³ ≈ 3.4 cells on average (eps-wide cells would need 27, or 14 with each pair visited
// once). Expected O(n) when cells hold O(1) points (eps below the point spacing, the STL case);
// O(n²) in the worst case of everything in one cell. Deterministic: the classes do not depend
// on the order of the input or of the probes.
//
// Faces: indices are remapped; a polygon loses corners that repeat their predecessor (a quad
// with one edge welded shut becomes a triangle, its corner attributes kept for the surviving
// corners); a face left with fewer than 3 corners or a repeated vertex is removed and counted,
// as is a face naming a vertex that does not exist.
#pragma once

#include <cstdint>
#include <span>

#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

struct WeldStats {
  uint64_t vertices_before = 0;
  uint64_t vertices_after = 0;
  uint64_t faces_removed = 0;    // became degenerate
  uint64_t corners_removed = 0;  // collapsed in faces that survive
};

// remap[i] = the new index of vertex i (remap.size() == positions.size()); returns the number
// of new vertices. New vertex k is the k-th surviving input vertex.
size_t weldRemap(std::span<const Vec3f> positions, float eps, std::span<uint32_t> remap);

PolygonMesh weld(const PolygonMesh& mesh, float eps, WeldStats* stats = nullptr);

}  // namespace tessera

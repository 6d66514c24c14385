// Distance between two triangle meshes — the error measure of simplification (seed 002 §18–19:
// a level of detail is judged by how far it strays from the full mesh; §19's decimation, and the
// meshoptimizer and OpenMesh peers, are compared with this one metric).
//
// The one-sided distance from A to B is h(A, B) = max over p ∈ A of d(p, B), d(p, B) the
// distance from p to the closest point of B's triangles; the Hausdorff distance is
// H = max(h(A, B), h(B, A)). The area-weighted mean and RMS of d(p, B) over A say how far A is
// from B on average. All of them are estimated by sampling A and measuring every sample exactly:
//  - samples: every vertex a triangle uses, and stratified points on each triangle: the triangle
//    is cut into k² congruent sub-triangles (k subdivisions of each edge) and one uniformly
//    random point is taken in each; k = max(1, ⌈√(area · density)⌉), so a sub-triangle has area
//    at most 1/density. Each point weighs area/k² in the mean and RMS; vertices count for the
//    maximum only. The random points come from a hash of (seed, side, triangle), so the samples,
//    and every result, are the same for any thread count and chunking.
//  - exact distance per sample, in double, to the closest triangle of the other mesh, found
//    through an AABB tree: samples are taken in blocks of nearby points (triangles in Morton
//    order); one nearest-triangle query at a block's centre bounds how far every answer can be,
//    the triangles within that bound are gathered once, and each point scans them nearest box
//    first. Exact up to rounding (a few units in the last place of the coordinates).
// Guarantee: d(·, B) is 1-Lipschitz, and every point of A lies within one sub-triangle diameter
// (longest edge / k) of a sample, so the true h(A, B) lies in [max, max + error_bound] with the
// error_bound reported. The sampled maximum is exact when the farthest point is a vertex (a
// convex distance function over a triangle, e.g. to a single plane or a convex B, peaks at one).
//
// Default density. With relative_spacing = 0.002 the density is that of equilateral
// sub-triangles of edge s = 0.002 · D (D the diagonal of the box around both meshes): density =
// 4 / (√3 s²), so a sample is within about 0.2% of D of every point on well-shaped triangles
// (the reported error_bound is the worst triangle's exact figure; long or thin triangles make it
// larger). Armadillo (52k triangles) against a 5k-triangle decimation of it: 0.61M + 0.47M
// samples; from this density to 16 times it both one-sided maxima move by < 0.01% of D and the
// RMS by < 0.05% of itself, so the sampling error is well inside 0.2% of D.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

struct MeshDistanceOptions {
  // The density of the stratified samples; the first of these that is positive decides:
  double samples_per_area = 0;      // samples per unit area, on both meshes
  uint64_t total_samples = 0;       // about this many on both together (spread by area)
  double relative_spacing = 0.002;  // spacing s = relative_spacing × D (see the header comment)
  bool sample_vertices = true;      // also measure every vertex a triangle uses
  // false: vertices only (a cheap lower estimate of the maximum, for searches); mean and rms
  // are then 0 and error_bound the longest edge (every point is that close to a vertex).
  bool sample_triangles = true;
  uint64_t seed = 0x7e55e7a;  // for the jitter inside the sub-triangles
  // Refuse (with an error, before any work) a density that would take more samples than this.
  uint64_t max_samples = uint64_t(1) << 28;
};

// Distance from the samples of one mesh to the other mesh.
struct OneSidedDistance {
  double max = 0;          // the largest sample distance: h(from, to) − error_bound ≤ max ≤ h
  double mean = 0;         // area-weighted mean of the triangle samples' distances
  double rms = 0;          // area-weighted root mean square
  double error_bound = 0;  // the largest sub-triangle diameter (see the header comment)
  Vec3d max_point{};       // the sample realising `max` (the first in sample order on ties)
  Vec3d max_closest{};     // its closest point on the other mesh
  double area = 0;         // the sampled mesh's area
  uint64_t samples = 0;    // triangle samples + vertex samples
};

struct MeshDistance {
  double hausdorff = 0;  // max(a_to_b.max, b_to_a.max)
  double rms = 0;        // over both meshes: √((Σ_A w d² + Σ_B w d²) / (area A + area B))
  double diagonal = 0;   // D: the diagonal of the box around both meshes' used vertices
  OneSidedDistance a_to_b, b_to_a;
};

// O((S_a + S_b) log T) for S samples and T triangles, in parallel. Errors (naming "mesh a" or
// "mesh b"): no triangles, an index count that is not a multiple of 3, an index out of range, a
// non-finite coordinate of a used vertex; bad options; too many samples (max_samples).
Expected<MeshDistance> meshDistance(const TriangleMesh& a, const TriangleMesh& b,
                                    const MeshDistanceOptions& options = {});
// One direction only: samples of `from`, distances to `to`.
Expected<OneSidedDistance> oneSidedDistance(const TriangleMesh& from, const TriangleMesh& to,
                                            const MeshDistanceOptions& options = {});
// The exact distance from each point to the closest point of `mesh` (the same AABB-tree query).
// Errors as above for the mesh, and for a non-finite point.
Expected<std::vector<double>> distancesToMesh(std::span<const Vec3d> points,
                                              const TriangleMesh& mesh);

}  // namespace tessera

// Mesh generators — seed 000 "Platonic Solids" (Schläfli symbols {p,q}, Euler's formula,
// duality) and "Basic Primitives" (parametric sphere, cylinder, cone, torus; rectangular and
// skew boxes a_i ≤ n_iᵀx ≤ b_i).
//
// Every generator returns a closed (or, for open tubes and the Möbius strip, correctly bounded)
// manifold whose faces are counter-clockwise seen from outside. Seams and poles share one vertex,
// so the topology is the solid's: sphere, cylinder with caps, cone with caps, box and Platonic
// solids have χ = V − E + F = 2, the torus χ = 0, the Möbius strip χ = 0 with one boundary loop.
// Texture coordinates jump at a seam, so they are stored per face corner (`corner_uvs`); normals
// are stored per vertex (the analytic outward normal of the surface), and, where the surface
// has a crease (caps, box edges, cone apex, polyhedron edges), also per corner (`corner_normals`)
// so a renderer can shade creases sharply without splitting vertices.
//
// Polyhedra with flat polygonal faces (Platonic solids, boxes) are PolygonMesh; tessellated
// curved surfaces are TriangleMesh. Bad parameters (resolution too small, radius ≤ 0, NaN, more
// vertices than kMaxGeneratedVertices) give an error naming the function, parameter and value.
#pragma once

#include <array>
#include <cstdint>

#include "tessera/core/error.h"
#include "tessera/core/vec.h"
#include "tessera/mesh/polygon_mesh.h"

namespace tessera {

// Upper bound on the vertices one generator call may create (a parameter never makes the
// library allocate without bound: DESIGN.md "Errors").
inline constexpr uint64_t kMaxGeneratedVertices = uint64_t(1) << 26;

// ---- Platonic solids (seed 000 "Platonic Solids") -------------------------------------------

// Ok when {p,q} names a Platonic solid; otherwise an error that derives why not: with F p-gons,
// q of them at each of V vertices, counting halfedges gives pF = 2E = qV; substituting into
// V − E + F = 2 gives E·(2/p + 2/q − 1) = 2, so a solid needs 2/p + 2/q > 1 (and p, q ≥ 3).
Status checkPlatonicSymbol(int p, int q);

// The Platonic solid {p,q} — {3,3} tetrahedron, {3,4} octahedron, {4,3} cube, {3,5}
// icosahedron, {5,3} dodecahedron — centred at the origin with circumradius 1; faces are
// p-gons, counter-clockwise seen from outside. Per-vertex normals are the unit positions,
// corner normals the face normals.
Expected<PolygonMesh> platonicSolid(int p, int q);

// The dual of {p,q}, which is the solid {q,p}, built as the polar dual of platonicSolid(p,q)
// and scaled to circumradius 1 (so its vertices point to the primal's face centres).
Expected<PolygonMesh> platonicDual(int p, int q);

// Polar reciprocation about the unit sphere of a closed convex polyhedron that strictly
// contains the origin: the face plane n·x = d becomes the vertex n/d, and each vertex v becomes
// the face of the vertices of its incident faces, in counter-clockwise order around v seen from
// outside. Every dual vertex x of v's face satisfies v·x = 1, so that face is exactly planar
// with normal v/|v|. Errors when a face plane does not have the origin strictly on its inner
// side, or an edge is not shared by exactly two consistently oriented faces.
// (A general combinatorial dual of any mesh is tessera/mesh/dual.h; this one is geometric.)
Expected<PolygonMesh> polarDual(const PolygonMesh& convex);

// ---- Quadric and other primitives (seed 000 "Basic Primitives") -----------------------------

// Sphere x = r cos φ cos θ, y = r sin φ cos θ, z = r sin θ, 0 ≤ φ < 2π, −π/2 ≤ θ ≤ π/2
// (the seed prints z = r sin φ, a typo: z depends on the latitude θ). `slices` ≥ 3 steps in
// φ, `stacks` ≥ 2 in θ; one vertex per pole. V = slices·(stacks − 1) + 2, F = 2·slices·(stacks −
// 1).
Expected<TriangleMesh> sphere(float radius, int slices, int stacks);

// Cylinder x = r cos φ, y = r sin φ, z = h, h0 ≤ h ≤ h1, `slices` ≥ 3, `stacks` ≥ 1. With caps
// each end is a fan around a centre vertex sharing the rim (closed, χ = 2); without caps it is
// an open tube with two boundary loops (χ = 0).
Expected<TriangleMesh> cylinder(float radius, float h0, float h1, int slices, int stacks,
                                bool caps);

// Cone (c + h tan α cos ψ, c + h tan α sin ψ, c + h) with the apex at the origin and the
// half-angle α in (0, π/2), 0 ≤ h0 < h1. With h0 = 0 the apex is one vertex; with h0 > 0 it is
// a frustum. Caps close the ends at h1 and (for a frustum) at h0.
Expected<TriangleMesh> cone(float half_angle, float h0, float h1, int slices, int stacks,
                            bool caps);
// The cone with apex at the origin, base radius `radius` at height `height` (α = atan(r/h)).
Expected<TriangleMesh> coneWithRadius(float radius, float height, int slices, int stacks,
                                      bool caps);

// Torus x = cos φ (R + r cos θ), y = sin φ (R + r cos θ), z = r sin θ with R > r > 0 (a
// smaller R makes the surface cross itself). Genus 1: V = major·minor, F = 2·major·minor.
Expected<TriangleMesh> torus(float major_radius, float minor_radius, int major_segments,
                             int minor_segments);

// Parallelepiped {origin + a e0 + b e1 + c e2 : a, b, c ∈ [0, 1]}: 8 vertices, 6 quads, outward
// for either handedness of (e0, e1, e2). Errors when the edge vectors are (nearly) coplanar.
Expected<PolygonMesh> parallelepiped(Vec3f origin, Vec3f e0, Vec3f e1, Vec3f e2);
// Axis-aligned box; needs min < max in every coordinate.
Expected<PolygonMesh> box(Vec3f min, Vec3f max);
// The seed's skew box a_i ≤ n_iᵀx ≤ b_i, i = 1, 2, 3: its corners solve N x = c with
// c_i ∈ {a_i, b_i}. Needs a_i < b_i and independent normals.
Expected<PolygonMesh> slabBox(const std::array<Vec3f, 3>& normals, Vec3f a, Vec3f b);

// Geodesic sphere: the icosahedron {3,5}, each triangle split into four at its edge midpoints
// `subdivisions` times (0..10), projected to the sphere. V = 10·4ⁿ + 2, F = 20·4ⁿ.
Expected<TriangleMesh> geodesicSphere(float radius, int subdivisions);

// Möbius strip ((R + v cos(u/2)) cos u, (R + v cos(u/2)) sin u, v sin(u/2)), 0 ≤ u < 2π,
// −w ≤ v ≤ w with R > w > 0. At u = 2π the point (u, v) is (0, −v), so the last column is glued
// to the first one upside down: non-orientable, χ = 0, one boundary loop of 2·segments edges.
// Corner normals follow the parametrisation within each face (no global orientation exists).
Expected<TriangleMesh> moebiusStrip(float radius, float half_width, int segments,
                                    int width_segments);

}  // namespace tessera

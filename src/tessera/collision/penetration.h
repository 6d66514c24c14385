// Point queries on OBB trees and a penetration-depth estimate for interpenetrating meshes —
// seed 002 §8 (picking-style line queries down a bounding-volume tree) and §10 (OBB trees).
//
// Penetration depth of two closed meshes is the vertex estimate: the deepest vertex of either
// mesh inside the other, measured by its distance to the other's surface. For two spheres it
// is their overlap r_a + r_b − |c_a − c_b| (to the tessellation), for a box resting in another
// the depth of its sunk corner; it is what a contact solver pushes apart by, and what users of
// FCL ask for on meshes (FCL computes penetration only for convex shapes). A mesh wholly
// inside the other gets the depth of its deepest vertex. It is 0 when the meshes do not
// intersect or when they cross without either holding a vertex of the other (two thin plates
// crossing edge-on).
#pragma once

#include <cstdint>

#include "tessera/collision/obb_tree.h"

namespace tessera {

// Is p (in the tree's frame) inside the closed mesh? Parity of the crossings of three rays in
// fixed, generic directions, by majority (a ray through an edge or vertex counts a crossing
// twice or not at all; three such coincidences at once do not happen on real inputs). Meshes
// with holes get the majority answer of the three rays.
bool containsPoint(const ObbTree& tree, const Vec3d& p);

// The closest point of the mesh to p (both in the tree's frame): best-first over the boxes by
// the point–box distance, exact point–triangle distances at the leaves.
struct PointDistance {
  double distance = 0;
  Vec3d closest{};
  uint32_t triangle = UINT32_MAX;  // the mesh's triangle number; UINT32_MAX for an empty tree
};
PointDistance closestPoint(const ObbTree& tree, const Vec3d& p);

struct Penetration {
  double depth = 0;          // 0: no vertex of either mesh is inside the other
  Vec3d point{}, surface{};  // world: the deepest vertex, its closest point on the other mesh
  bool a_inside_b = false;   // the vertex is a's, inside b (else b's inside a)
  bool colliding = false;    // the surfaces touch (collide() of obb_tree.h)
};

// The vertex penetration estimate above, for meshes a and b at their poses.
Penetration penetration(const ObbTree& a, const Pose& pa, const ObbTree& b, const Pose& pb);

}  // namespace tessera

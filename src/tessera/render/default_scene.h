// The embedded default scene of `tessera render` with no input (docs/cli.md: "the five Platonic
// solids on a ground plane, one of each quadric primitive (sphere, cylinder, cone, torus, box),
// a point light and a directional light") — seed 000 "Platonic Solids" and "Basic Primitives"
// (mesh/generators.h) placed with seed 002 §2 node transforms, lit by seed 002 light nodes.
//
// Built in code, no files. World +y is up and the ground is the plane y = 0. Nodes (by name):
//   root ─ "ground"                       200 × 200 light-grey grid, 40 × 40 cells, normal +y
//        ├ "platonic solids" (group) ─ "tetrahedron", "cube", "octahedron", "dodecahedron",
//        │                             "icosahedron"      (back row, each resting on a face)
//        ├ "quadrics" (group)        ─ "sphere", "cylinder", "cone", "torus", "box"
//        │                             (front row, resting on the ground; the torus stands)
//        ├ "key light"   directional, warm white, from above left of the default view
//        └ "fill light"  point, cool white, above right of the default view
// Both lights are attached at the root, so they light everything.
//
// Shading normals are per vertex, which is what the rasterizer interpolates: the Platonic
// solids and the box have their vertices split per face, each carrying the face normal (flat
// faces); the sphere and torus keep their shared analytic normals (smooth), and the cylinder
// and cone are split only where the generator marks a crease (corner normals): smooth sides,
// flat caps, and a sharp apex.
//
// Layout. The two rows run across the default view: along a = R_y(30°)(1, 0, 0), the row
// direction seen square-on from the default yaw (framing.h: +Z turned 30° about Y). The back
// row is 1.8 behind the origin and the front row 1.8 in front, along b = R_y(30°)(0, 0, 1);
// front positions along a step by 2.5, the back row is staggered by half a step and spread by
// 1.25 (about the ratio of the rows' depths from the default view), so that in the picture
// every back object appears between two front ones and none hides another.
#pragma once

#include "tessera/core/error.h"
#include "tessera/scene/camera.h"
#include "tessera/scene/scene.h"

namespace tessera {

// The scene above, updated (world transforms and bounds valid). O(a few 10⁴ vertices).
Scene makeDefaultScene();

// The view `tessera render` uses for the default scene, fitted to the objects rather than to
// the bounding sphere of the whole scene (which the large ground would make tiny): 40° vertical
// field of view, the default framing yaw (30° about Y) but from 28° up (steeper than the
// automatic 20°: the rows separate, and the top of the view looks below the horizon, so the
// ground fills the picture), at the distance and target that put every vertex of the objects
// inside 88% of the image width and 80% of its height, centred. near/far from the bounds of the
// whole scene (framing.h).
// Turntable (frame_count > 1): the eye orbits the vertical line through the centre of the
// objects' box, counter-clockwise seen from above, at the 28° pitch and one distance, the
// largest fitted over every direction, so the objects stay in view all the way round; frame
// `frame` looks from yaw 30° + 360°·frame/frame_count. (turntableCamera of framing.h would frame
// the whole scene's sphere, ground included.)
// Errors: an image side < 1, frame_count < 1, frame outside [0, frame_count).
Expected<Camera> defaultSceneCamera(int width, int height, int frame = 0, int frame_count = 1);

}  // namespace tessera
